"""Integer bit counts shared by the formats' primitives.

A format's bottom layer is its own (``ieee32/primitives.py``, ``fixed/primitives.py``);
what several of them need and none of them owns lives here, so that no format imports
another's internals.
"""
from numba import njit

__all__ = ["bit_length"]


@njit(cache=True)
def bit_length(x):
    """Number of significant bits of ``0 <= x < 2**63`` (0 for 0), by binary search."""
    n = 0
    if x >= 1 << 32:
        x >>= 32
        n += 32
    if x >= 1 << 16:
        x >>= 16
        n += 16
    if x >= 1 << 8:
        x >>= 8
        n += 8
    if x >= 1 << 4:
        x >>= 4
        n += 4
    if x >= 1 << 2:
        x >>= 2
        n += 2
    if x >= 1 << 1:
        x >>= 1
        n += 1
    return n + x
