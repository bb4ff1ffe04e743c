"""Comparison (IEEE 754-2008 §5.11): cmp(a, b)."""
from numba import njit

from .fields import MAG_MASK, is_nan

__all__ = ["UNORDERED", "ordered_key", "cmp"]

UNORDERED = 2


@njit(cache=True)
def ordered_key(w):
    """An integer that orders non-NaN words as their values: +0 and -0 both map to 0."""
    if w >> 31:
        return -(w & MAG_MASK)
    return w


@njit(cache=True)
def cmp(a, b):
    """-1 if a < b, 0 if a == b (+0 == -0), 1 if a > b, 2 (UNORDERED) if either is NaN."""
    if is_nan(a) or is_nan(b):
        return UNORDERED
    ka = ordered_key(a)
    kb = ordered_key(b)
    if ka < kb:
        return -1
    if ka > kb:
        return 1
    return 0
