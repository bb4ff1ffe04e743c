"""The opcode table of the traced firmware program: one row per opcode, everything derived from it.

An opcode is a small integer.  Its row (:class:`OpSpec`) says what the tracer,
the executor, the budget, the listing, the code generator and verify-step need
to know: its name, the kind of each operand (``a``, ``b``, ``c``), what it
writes, and its class:

- ``RUNTIME``: one call into the REAL runtime of the active number format (its
  cost comes from that format's cost model);
- ``INLINE``: a short 68000 sequence over integers or a move of REAL words (its
  cost is the same in every format, from the inline table).

Operand kinds: ``REAL`` (a real slot), ``INT`` (an integer slot), ``TABLE`` (the
first real slot of a ROM table), ``COUNT`` (a constant: a table's length, a port's width), or
``None`` (no operand).  A result is ``REAL`` or ``INT``; ``second`` names the
operand field that receives a second REAL result (SINCOS: the cosine in ``c``).

The module-level numpy arrays (``IS_RUNTIME``, ``WRITES_INT``, ...) are the
same facts for numba kernels (global arrays are frozen into compiled code).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["OpSpec", "TABLE", "SPECS", "NAMES", "BY_NAME", "N_OPCODES", "RUNTIME", "INLINE",
           "REAL", "INT", "COUNT", "RUNTIME_OPS", "RUNTIME_NAMES", "INLINE_OPS", "IS_RUNTIME", "WRITES_INT",
           "is_runtime", "spec", "real_operands", "int_operands", "RUNTIME_MASK", "WRITES_INT_MASK",
           "READS_REAL_A_MASK", "READS_REAL_B_MASK", "SECOND_C_MASK"]

RUNTIME, INLINE = "runtime", "inline"
REAL, INT, TABLE_BASE, COUNT = "real", "int", "table", "count"


@dataclass(frozen=True)
class OpSpec:
    """One opcode: ``operands`` are the kinds of (a, b, c); ``writes`` the kind of ``dst``."""
    code: int
    name: str
    operands: tuple
    writes: str
    cls: str
    second: str | None = None      # operand field holding a second REAL result
    doc: str = ""

    @property
    def runtime(self) -> bool:
        return self.cls == RUNTIME


_R, _I = REAL, INT
TABLE = (
    # --- REAL operations: one call into the number format's runtime each
    OpSpec(0, "add", (_R, _R, None), _R, RUNTIME, doc="a + b"),
    OpSpec(1, "sub", (_R, _R, None), _R, RUNTIME, doc="a - b"),
    OpSpec(2, "mul", (_R, _R, None), _R, RUNTIME, doc="a * b"),
    OpSpec(3, "div", (_R, _R, None), _R, RUNTIME, doc="a / b"),
    OpSpec(4, "neg", (_R, None, None), _R, RUNTIME, doc="-a"),
    OpSpec(5, "abs", (_R, None, None), _R, RUNTIME, doc="|a|"),
    OpSpec(6, "cmp", (_R, _R, None), _I, RUNTIME, doc="-1, 0, 1 as a <, =, > b (2: unordered)"),
    OpSpec(7, "i2f", (_I, None, None), _R, RUNTIME, doc="integer -> real"),
    OpSpec(8, "f2i", (_R, None, None), _I, RUNTIME,
           doc="real -> integer, truncated toward zero, saturated to int32"),
    OpSpec(9, "sincos", (_R, None, None), _R, RUNTIME, second="c",
           doc="sine of a into dst, cosine into c (formats whose runtime has the routine)"),
    # --- inline 68000 code: integers, and moves of REAL words
    OpSpec(16, "iadd", (_I, _I, None), _I, INLINE, doc="a + b (32-bit, wrapping)"),
    OpSpec(17, "isub", (_I, _I, None), _I, INLINE, doc="a - b (32-bit, wrapping)"),
    OpSpec(18, "idiff", (_I, _I, COUNT), _I, INLINE,
           doc="(a - b) mod 2^c, sign-extended from c bits: the wrap-safe difference of a "
               "c-bit encoder port (c: the port width, 8 to 32, a constant)"),
    OpSpec(19, "iand", (_I, _I, None), _I, INLINE, doc="a & b"),
    OpSpec(20, "ixor", (_I, _I, None), _I, INLINE, doc="a ^ b"),
    OpSpec(21, "iclamp", (_I, _I, _I), _I, INLINE, doc="min(max(a, b), c)"),
    OpSpec(22, "imov", (_I, None, None), _I, INLINE, doc="integer copy (state update)"),
    OpSpec(23, "rsel", (_I, _R, _R), _R, INLINE, doc="b if the integer a != 0 else c"),
    OpSpec(24, "rmov", (_R, None, None), _R, INLINE, doc="real copy (state update)"),
    OpSpec(25, "ilt", (_I, None, None), _I, INLINE, doc="1 if the integer a < 0 else 0"),
    OpSpec(26, "ieq0", (_I, None, None), _I, INLINE, doc="1 if the integer a == 0 else 0"),
    OpSpec(27, "rload", (TABLE_BASE, _I, COUNT), _R, INLINE,
           doc="ROM table entry a + clamp(b, 0, c - 1) (an indexed MOVE.L)"),
)

SPECS = {s.code: s for s in TABLE}
NAMES = {s.code: s.name for s in TABLE}
BY_NAME = {s.name: s.code for s in TABLE}
N_OPCODES = 32
RUNTIME_OPS = tuple(s.code for s in TABLE if s.runtime)
INLINE_OPS = tuple(s.code for s in TABLE if not s.runtime)
RUNTIME_NAMES = tuple(NAMES[o] for o in RUNTIME_OPS)

# the same facts as arrays indexed by opcode, for jitted code
IS_RUNTIME = np.zeros(N_OPCODES, np.bool_)
IS_RUNTIME[list(RUNTIME_OPS)] = True
WRITES_INT = np.zeros(N_OPCODES, np.bool_)
WRITES_INT[[s.code for s in TABLE if s.writes == INT]] = True

# the same facts as bit masks (bit ``op``): a jitted test ``MASK >> op & 1`` is one shift,
# no memory load, and lets the compiler see which opcodes each branch can hold
def _mask(pred) -> int:
    return sum(1 << s.code for s in TABLE if pred(s))


RUNTIME_MASK = _mask(lambda s: s.runtime)
WRITES_INT_MASK = _mask(lambda s: s.writes == INT)
READS_REAL_A_MASK = _mask(lambda s: s.operands[0] == REAL)
READS_REAL_B_MASK = _mask(lambda s: s.operands[1] == REAL)
SECOND_C_MASK = _mask(lambda s: s.second == "c")

# opcode constants, named as in the table (ADD, SUB, ..., RLOAD)
globals().update({s.name.upper(): s.code for s in TABLE})
ADD: int; SUB: int; MUL: int; DIV: int; NEG: int; ABS: int; CMP: int; I2F: int; F2I: int
SINCOS: int; IADD: int; ISUB: int; IDIFF: int; IAND: int; IXOR: int; ICLAMP: int; IMOV: int
RSEL: int; RMOV: int; ILT: int; IEQ0: int; RLOAD: int
__all__ += [s.name.upper() for s in TABLE]

assert max(SPECS) < N_OPCODES and len(SPECS) == len(TABLE)


def spec(op) -> OpSpec:
    """The row of opcode ``op`` (an int or a name); KeyError for an unknown one."""
    return SPECS[BY_NAME[op] if isinstance(op, str) else int(op)]


def is_runtime(op) -> bool:
    """True for a REAL runtime call, False for inline code."""
    return spec(op).runtime


def real_operands(op) -> tuple:
    """The operand fields (``"a"``, ``"b"``, ``"c"``) of ``op`` that read real slots."""
    return tuple(f for f, k in zip("abc", spec(op).operands) if k == REAL)


def int_operands(op) -> tuple:
    """The operand fields of ``op`` that read integer slots."""
    return tuple(f for f, k in zip("abc", spec(op).operands) if k == INT)
