"""Measure REAL operations of the ieee32 runtime on the instruction-level 68000.

Each operation runs as the statement compiled code has for it (``call_<op>`` in
emulator/iss/sfcalls.s: load the operands from memory, push, ``JSR``, clean up,
store the result), so one run gives both parts of its cost:

- ``routine``: the clocks of the runtime routine, first instruction through its
  ``RTS`` (zero for the inline NEG and ABS);
- ``wrapper``: the clocks of the statement around it (loads, pushes, the ``JSR``,
  ``ADDQ``, the store), the statement's own final ``RTS`` excluded.

Both are by the project's exact timing model (emulator.iss.timing); ``musashi`` is
Musashi's count of the whole statement (final ``RTS`` excluded likewise).
"""
from __future__ import annotations

import dataclasses
import re

import numpy as np

from smc68k.emulator import ops

from .harness import STUB_RTS

__all__ = ["STUBS", "ROUTINES", "Measurement", "Bench"]

STUBS = {ops.ADD: "call_add", ops.SUB: "call_sub", ops.MUL: "call_mul", ops.DIV: "call_div",
         ops.NEG: "call_neg", ops.ABS: "call_abs", ops.CMP: "call_cmp", ops.I2F: "call_i2f",
         ops.F2I: "call_f2i"}
ROUTINES = {ops.ADD: "__addsf3", ops.SUB: "__subsf3", ops.MUL: "__mulsf3", ops.DIV: "__divsf3",
            ops.NEG: None, ops.ABS: None, ops.CMP: "__cmpsf2", ops.I2F: "__floatsisf",
            ops.F2I: "__fixsfsi"}


@dataclasses.dataclass(frozen=True)
class Measurement:
    """Arrays over the measured operand pairs (see the module docstring)."""

    a: np.ndarray
    b: np.ndarray
    result: np.ndarray
    routine: np.ndarray
    wrapper: np.ndarray
    musashi: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.routine + self.wrapper


class Bench:
    """The rewritten lb1sf68 image on a Board, ready to measure."""

    def __init__(self):
        from smc68k.emulator.iss import lb1sf68, target
        self.image = lb1sf68.image()
        self.board = target.Board(self.image)
        self._ranges = {}
        for op, stub in STUBS.items():
            start = self.image.address(stub)
            self._ranges[op] = (start, start + self.image.sizes[stub])
        self._a = self.image.address("sf_a")
        self._b = self.image.address("sf_b")
        self._r = self.image.address("sf_r")

    def wrapper_text(self, opcode: int) -> str:
        """The statement's instructions as linked (objdump), for the cost table."""
        start, end = self._ranges[opcode]
        lines = []
        for line in self.image.disassembly.splitlines():
            parts = line.split("\t")
            if len(parts) >= 3 and parts[0].strip().endswith(":"):
                addr = int(parts[0].strip()[:-1], 16)
                if start <= addr < end - 2:
                    text = re.sub(r"\b[0-9a-f]+ <([^>+]+)>", r"\1", " ".join(parts[2].split()))
                    lines.append(text)
        return "; ".join(lines)

    def one(self, opcode: int, a: int, b: int = 0) -> tuple[int, int, int, int]:
        """(result, routine clocks, wrapper clocks, Musashi clocks) of one statement."""
        start, end = self._ranges[opcode]
        r = self.board.call(STUBS[opcode], memory={self._a: int(a), self._b: int(b)}, trace=True)
        wrapper = 0
        for pc, c in r.trace:
            if start <= pc < end:
                wrapper += c
        rts = STUB_RTS.clocks + self.board.wait_states * sum(STUB_RTS.bus)
        wrapper -= rts
        routine = r.cycles - rts - wrapper
        return self.board.r32(self._r), routine, wrapper, r.musashi_cycles - STUB_RTS.clocks

    def run(self, opcode: int, a, b=None) -> Measurement:
        """Measure ``opcode`` on every pair of the arrays ``a``, ``b``."""
        a = np.asarray(a, np.int64)
        b = np.zeros_like(a) if b is None else np.asarray(b, np.int64)
        out = np.zeros((4, len(a)), np.int64)
        for i in range(len(a)):
            out[:, i] = self.one(opcode, int(a[i]), int(b[i]))
        return Measurement(a, b, out[0], out[1], out[2], out[3])
