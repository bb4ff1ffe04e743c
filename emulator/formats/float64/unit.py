"""The float64 format as a unit: host floats, no 68000 time, sine and cosine from libm.

The ideal reference reports no exception events: its IEEE 754 results (infinities,
NaNs) pass through, and its kernel is kept to the arithmetic alone, since it sets
the speed every other format is measured against (a classifying branch per
operation cost it 60 %).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.formats.unit import NumberFormat

from . import cmp, decode, encode, to_int

__all__ = ["Float64", "UNIT", "real_op", "value"]


@njit(cache=True, error_model="numpy", inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation on host floats (the interface of emulator.formats.unit)."""
    z = np.int64(0)
    if op == O.ADD:
        return x + y, z, 0.0, z, z
    if op == O.SUB:
        return x - y, z, 0.0, z, z
    if op == O.MUL:
        return x * y, z, 0.0, z, z
    if op == O.DIV:
        return x / y, z, 0.0, z, z
    if op == O.NEG:
        return -x, z, 0.0, z, z
    if op == O.ABS:
        return abs(x), z, 0.0, z, z
    if op == O.CMP:
        return 0.0, np.int64(cmp(x, y)), 0.0, z, z
    if op == O.I2F:
        return float(n), z, 0.0, z, z
    if op == O.F2I:
        return 0.0, np.int64(to_int(x)), 0.0, z, z
    return math.sin(x), z, math.cos(x), z, z       # SINCOS


@njit(cache=True)
def value(w):
    return w


class Float64(NumberFormat):
    name = "float64"
    description = "the host's IEEE binary64: the ideal reference, no 68000 time"
    word_dtype = np.float64
    word_bits = 64
    capabilities = frozenset({"sincos"})
    exceptions = ()
    timed = False
    real_op = real_op
    value = value

    def encode(self, x):
        return np.asarray(encode(np.asarray(x, dtype=np.float64)), dtype=np.float64)

    def decode(self, w):
        return np.asarray(decode(np.asarray(w, dtype=np.float64)), dtype=np.float64)


UNIT = Float64()
