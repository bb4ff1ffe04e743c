"""A machine state for the timing model's pure tests (``emulator.iss.timing.State``).

``d``/``a``: D0.. and A0.. (the rest 0); ``sr``: the status register; memory words from
``mem`` (address -> word), ``word`` wherever ``mem`` has none.  ``C, V, Z, N``: the
condition-code bits.
"""

C, V, Z, N = 1, 2, 4, 8


class State:
    """timing.State for pure-model tests."""

    def __init__(self, d=(), a=(), sr=0, mem=None, word=0):
        self.regs = [0] * 16
        for i, v in enumerate(d):
            self.regs[i] = v & 0xFFFFFFFF
        for i, v in enumerate(a):
            self.regs[8 + i] = v & 0xFFFFFFFF
        self._sr = sr
        self.mem = mem or {}
        self.word = word

    def reg(self, n):
        return self.regs[n]

    def sr(self):
        return self._sr

    def r16(self, addr):
        return self.mem.get(addr, self.word)
