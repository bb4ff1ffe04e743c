"""The float64 format as a unit: host floats, no 68000 time, sine and cosine from libm.

Exception events follow IEEE 754 on the host (an infinity from finite operands is
an overflow, x / 0 a division by zero, a NaN from non-NaN operands invalid); they
are counted, not raised, so the reference run always completes.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from emulator import ops as O
from emulator.formats.unit import DIVZERO, INVALID, OVERFLOW, NumberFormat

from . import cmp, decode, encode, to_int

__all__ = ["Float64", "UNIT", "real_op", "value"]


@njit(cache=True)
def _events(x, y, r, op):
    """IEEE 754 events of ``r = x op y`` on the host."""
    finite_in = math.isfinite(x) and math.isfinite(y)
    if op == O.DIV and y == 0.0 and finite_in:
        return DIVZERO if x != 0.0 else INVALID
    if math.isnan(r) and not (math.isnan(x) or math.isnan(y)):
        return INVALID
    if math.isinf(r) and finite_in:
        return OVERFLOW
    return 0


@njit(cache=True, error_model="numpy")
def real_op(table, k, op, x, y, n):
    """One REAL operation on host floats (the interface of emulator.formats.unit)."""
    z = np.int64(0)
    if op == O.ADD:
        r = x + y
    elif op == O.SUB:
        r = x - y
    elif op == O.MUL:
        r = x * y
    elif op == O.DIV:
        r = x / y
    elif op == O.NEG:
        return -x, z, 0.0, z, z
    elif op == O.ABS:
        return abs(x), z, 0.0, z, z
    elif op == O.CMP:
        return 0.0, np.int64(cmp(x, y)), 0.0, z, z
    elif op == O.I2F:
        return float(n), z, 0.0, z, z
    elif op == O.F2I:
        bad = not (-2147483648.0 <= x <= 2147483647.0)
        return 0.0, np.int64(to_int(x)), 0.0, z, np.int64(INVALID if bad else 0)
    else:                                   # SINCOS
        return math.sin(x), z, math.cos(x), z, z
    return r, z, 0.0, z, np.int64(_events(x, y, r, op))


@njit(cache=True)
def value(w):
    return w


class Float64(NumberFormat):
    name = "float64"
    description = "the host's IEEE binary64: the ideal reference, no 68000 time"
    word_dtype = np.float64
    word_bits = 64
    capabilities = frozenset({"sincos"})
    exceptions = ("overflow", "invalid", "divzero")
    timed = False
    real_op = real_op
    value = value

    def encode(self, x):
        return np.asarray(encode(np.asarray(x, dtype=np.float64)), dtype=np.float64)

    def decode(self, w):
        return np.asarray(decode(np.asarray(w, dtype=np.float64)), dtype=np.float64)


UNIT = Float64()
