"""Each instruction's worst clocks, from emulator.iss.timing and what the analysis knows.

The timing model gives every instruction's ``n(r/w)`` and, for a data-dependent one, the
rule as a function of the machine state; this module asks that rule for the worst state
the analysis allows, so no figure of the manual is written twice:

- a branch is priced on its edges: ``Bcc`` taken or not, ``DBcc`` looping or leaving
  (the slower of its condition true and its counter expired);
- ``MULU``/``MULS`` from a data register: the source word with the most ones (the most
  01/10 pairs for MULS) that its known bits allow; from memory, the worst word;
- a shift or rotate by a register: the largest count the known bits and a ``count``
  fact allow (else 63, the count is mod 64);
- anything else data-dependent (``DIVU``/``DIVS``, ``BCHG Dn,Dn``, ``Scc``): its slowest
  execution, or the divide-by-zero trap's entry if that is slower with the wait states.

Every figure is clocks with ``wait_states`` added per bus cycle.
"""
from __future__ import annotations

from smc68k.emulator.iss import timing

from . import instructions as I
from . import values as V

__all__ = ["instruction", "edge", "shift_count"]


class _Worst:
    """A machine state for the timing rules: chosen registers, CCR and memory words."""

    def __init__(self, regs=(), sr=0):
        self._regs = dict(regs)
        self._sr = sr

    def reg(self, n):
        return self._regs.get(n, 0)

    def sr(self):
        return self._sr

    def r16(self, addr):
        return 0


def _ccr_where(cc: int, holds: bool):
    """A CCR value under which condition ``cc`` is ``holds`` (None if there is none: the
    edge of an always-true or never-true condition is priced as if it could happen)."""
    for sr in range(16):
        if timing.condition(cc, sr) == holds:
            return sr
    return None


def _any_ccr(cc: int, holds: bool) -> int:
    sr = _ccr_where(cc, holds)
    return 0 if sr is None else sr


def edge(insn, taken: bool, wait_states: int) -> int:
    """Clocks of the branch ``insn`` on its taken edge or its fall-through edge."""
    cc = (insn.op >> 8) & 15
    t = insn.timed
    if insn.kind == I.BRANCH:
        return t.clocks(_Worst(sr=_any_ccr(cc, taken)), wait_states)
    reg = insn.op & 7
    if taken:                                   # condition false, counter not expiring
        return t.clocks(_Worst({reg: 1}, _any_ccr(cc, False)), wait_states)
    outs = [t.clocks(_Worst({reg: 0}, sr), wait_states)
            for sr in (_ccr_where(cc, True), _ccr_where(cc, False)) if sr is not None]
    return max(outs)


def _muls_worst(known) -> int:
    """The source word with the most 01/10 pairs (a 0 below bit 0) the known bits allow."""
    m, v = known
    best = {0: (0, 0), 1: None}                 # value of the bit below -> (pairs, word)
    for i in range(16):
        nxt = {0: None, 1: None}
        for bit in (0, 1):
            if m >> i & 1 and (v >> i & 1) != bit:
                continue
            for below, got in best.items():
                if got is None:
                    continue
                cand = (got[0] + (bit != below), got[1] | bit << i)
                if nxt[bit] is None or cand[0] > nxt[bit][0]:
                    nxt[bit] = cand
        best = nxt
    return max(c for c in best.values() if c is not None)[1]


def shift_count(insn, state, facts) -> int:
    """The largest count a shift or rotate by register ``insn`` may take."""
    reg = (insn.op >> 9) & 7
    n = V.max_value(state[reg], 6)
    fact = facts.get(insn.addr, {}).get("count")
    return n if fact is None else min(n, fact)


def _is_register_shift(op: int) -> bool:
    return op >> 12 == 0xE and (op >> 6) & 3 < 3 and op & 0x20


def _is_multiply_from_register(op: int) -> bool:
    """MULU/MULS with a data or address register source."""
    return op >> 12 == 0xC and (op >> 6) & 7 in (3, 7) and (op >> 3) & 7 in (0, 1)


def instruction(insn, state, facts, wait_states: int) -> int:
    """Worst clocks of ``insn`` (not a branch's: see :func:`edge`) with the known bits
    ``state`` before it."""
    t = insn.timed
    if t.dynamic is None and t.bus_dynamic is None:
        return t.clocks(None, wait_states)
    op = insn.op
    if _is_register_shift(op):
        return t.clocks(_Worst({(op >> 9) & 7: shift_count(insn, state, facts)}), wait_states)
    if _is_multiply_from_register(op):
        src = (op & 7) + (8 if (op >> 3) & 7 == 1 else 0)
        known = state[src] if src < 8 else V.UNKNOWN
        word = (V.max_value(known, 16) if t.name.startswith("MULU") else _muls_worst(known))
        return t.clocks(_Worst({src: word}), wait_states)
    slowest = t.cycles + wait_states * (t.reads + t.writes)
    return max(slowest, t.clocks(_Worst(), wait_states))
