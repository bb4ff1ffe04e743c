"""The host's float64: ideal arithmetic, the reference every target format is compared with.

Its words are the floats themselves; it has no 68000 runtime, so every operation
costs 0 cycles and the D/A write lands at the sample instant.  Division follows
IEEE 754 (x / 0 is an infinity or NaN, no exception raised on the host).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["NAME", "encode", "decode", "cmp", "to_int"]

NAME = "float64"


def encode(x):
    return np.asarray(x, dtype=np.float64) if np.ndim(x) else float(x)


def decode(w):
    return np.asarray(w, dtype=np.float64) if np.ndim(w) else float(w)


@njit(cache=True)
def cmp(a, b):
    """-1, 0, 1 as a <, =, > b; 2 when unordered (a NaN)."""
    if a < b:
        return -1
    if a > b:
        return 1
    if a == b:
        return 0
    return 2


@njit(cache=True)
def to_int(a):
    """Truncate toward zero, saturate to int32, NaN -> 0 (the firmware's REAL->integer)."""
    if a != a:
        return 0
    if a >= 2147483647.0:
        return 2147483647
    if a <= -2147483648.0:
        return -2147483648
    return int(math.trunc(a))
