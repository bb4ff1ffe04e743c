"""Motorola Fast Floating Point (FFP), as the project's own 68000 runtime computes it.

Word: bits 31..8 a 24-bit mantissa with its top bit set (0.5 <= m < 1) except for
zero, bit 7 the sign, bits 6..0 the exponent in excess 64; value
(-1)^s * (m / 2^24) * 2^(e - 64); zero is all bits 0 (always +0); no infinities,
NaNs or denormals.  Words are held in int64 (0 .. 2^32 - 1).

Behaviour (the runtime in firmware/runtime/ffp, one 68000 routine per operation):
rounding to nearest with halfway cases away from zero, so add, sub, mul and div
are correctly rounded; underflow gives +0 without indication; overflow gives the
largest magnitude (0xFFFFFF7F, sign kept) and sets V; a / 0 likewise (sign of a);
REAL -> integer truncates toward zero and saturates with V; sin and cos of one
argument come together (sincos), within 0.6 ulp for |x| < 256.

Layers:
  m68k       the data-dependent 68000 clock rules (MULU, DIVU)
  pack       the tail every routine that makes a word ends in: round, exponent range
             (underflow +0, overflow the largest magnitude and V), the packed word
  addsub, multiply, divide, compare, convert, trig
             one module per routine: a ``*_core`` kernel that follows the routine's
             blocks and returns the result, the V flag and the exact clocks
  kernels    the scalar @njit kernels (``add`` ... ``sincos``, ``*_v``, ``cycles_*``,
             ``wcet_*``, ``cycles_op``): call these from numba
  (the element-wise API: numba ufuncs of the kernels, emulator.formats.words)
This module is the checked Python API (emulator.formats.words): scalars give ints, arrays give int64 arrays.
"""
import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError, require

from smc68k.emulator.formats.words import INT32, INT32_WHAT, WordAPI, checked
from . import codec as _codec
from . import kernels


NAME = "ffp"
WORD_BITS = 32
LARGEST = _codec.LARGEST
ONE = _codec.ONE
# Motorola's documented averages at 8 MHz (us), for comparison with the cycle model.
MOTOROLA_US = {"add": 20.6, "sub": 20.6, "mul": 52.9, "div": 76.7, "sincos": 420.0,
               "i2f": 31.75, "f2i": 15.0}

__all__ = ["NAME", "WORD_BITS", "LARGEST", "ONE", "kernels", "encode", "decode", "add", "sub",
           "mul", "div", "neg", "abs_", "cmp", "from_int", "to_int", "sincos", "cycles",
           "routine_cycles",
           "wcet", "motorola_cycles", "OP_NAMES", "MOTOROLA_US"]

_api = WordAPI(kernels, "FFP words: integers 0 .. 2**32 - 1")
# op names accepted by cycles()/wcet(): emulator.ops.RUNTIME_NAMES and the kernel names
OP_NAMES = dict(zip(O.RUNTIME_NAMES, O.RUNTIME_OPS))
OP_NAMES.update({"abs_": O.ABS, "from_int": O.I2F, "to_int": O.F2I})



def add(a, b):
    """a + b (correctly rounded; V-overflow saturates)."""
    return _api.binary("add", a, b)


def sub(a, b):
    """a - b."""
    return _api.binary("sub", a, b)


def mul(a, b):
    """a * b (correctly rounded: error at most half an ulp)."""
    return _api.binary("mul", a, b)


def div(a, b):
    """a / b (correctly rounded; a / 0 = largest magnitude with a's sign)."""
    return _api.binary("div", a, b)


def cmp(a, b):
    """-1 if a < b, 0 if a == b, 1 if a > b."""
    return _api.binary("cmp", a, b)


def neg(a):
    """-a (+0 stays +0)."""
    return _api.unary("neg", a)


def abs_(a):
    """|a|."""
    return _api.unary("abs_", a)


def to_int(a):
    """a truncated toward zero, saturated to int32 (0x7FFFFFFF / -2^31)."""
    return _api.unary("to_int", a)


def from_int(i):
    """int32 ``i`` to FFP, rounded to nearest (halfway away from zero) beyond 24 bits."""
    return _api.from_int(i)


def sincos(a):
    """(sin a, cos a) as the runtime's ffp_sincos gives them (arrays: a pair of arrays)."""
    wa = _api.words(a, "a")
    if wa.ndim == 0:
        s, c = kernels.sincos(int(wa))
        return int(s), int(c)
    return _api.ufunc("sin_", 1)(wa), _api.ufunc("cos_", 1)(wa)


def encode(x):
    """float(s) -> nearest FFP word(s); beyond the range the largest magnitude, tiny -> +0."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.size and np.isnan(arr).any():
        raise ConfigError("x", "a number (FFP has no NaN)", float("nan"))
    return _codec.encode(arr if arr.ndim else float(arr))


def decode(words):
    """FFP word(s) -> float value(s), exactly."""
    return _codec.decode(_api.words(words, "words"))


def _opcode(op):
    if isinstance(op, str):
        if op not in OP_NAMES:
            raise ConfigError("op", f"one of {sorted(OP_NAMES)}", op)
        return OP_NAMES[op]
    require(op in O.RUNTIME_OPS, "op", f"a REAL opcode {O.RUNTIME_OPS}", op)
    return int(op)


def cycles(op, a, b=0):
    """68000 clocks of REAL op on a, b as the executor charges them: the call statement
    (operand loads, ``JSR abs.L``, result stores; measured, ffp_calls.json beside this file)
    plus the routine (:func:`routine_cycles`).  The same call shape as ieee32.cycles.
    """
    from . import costs
    return routine_cycles(op, a, b) + int(costs.load_table()[_opcode(op)])


def routine_cycles(op, a, b=0):
    """Exact 68000 clocks of the runtime routine for REAL op (name or opcode) on a, b.

    ``a``, ``b``: FFP words (for ``i2f`` ``a`` is the int32 value); arrays broadcast.
    Entry through RTS; the caller's JSR (20 clocks for ``jsr abs.L``) is not included.
    """
    code = _opcode(op)
    if code == O.I2F:
        wa = checked(a, "a", INT32[0], INT32[1], INT32_WHAT)
    else:
        wa = _api.words(a, "a")
    wb = _api.words(b, "b")
    if wa.ndim == 0 and wb.ndim == 0:
        return int(kernels.cycles_op(code, int(wa), int(wb)))
    return _api.ufunc("cycles_op", 3)(np.int64(code), wa, wb)


def wcet(op):
    """Worst-case clocks of the routine for REAL op over all operands (derived; the call
    statement not included)."""
    return int(kernels.wcet_op(_opcode(op)))


def motorola_cycles(op):
    """Motorola's documented average for op at 8 MHz, in clocks (None if not documented)."""
    name = op if isinstance(op, str) else O.RUNTIME_NAMES[O.RUNTIME_OPS.index(op)]
    name = {"abs_": "abs", "from_int": "i2f", "to_int": "f2i"}.get(name, name)
    us = MOTOROLA_US.get(name)
    return None if us is None else int(round(us * 8))

