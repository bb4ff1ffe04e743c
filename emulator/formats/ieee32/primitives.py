"""Integer primitives on non-negative int64 values: the bottom layer of the format.

Nothing here knows about binary32; these are the shifts and counts the
operations build on (``bit_length`` is the formats' shared one, :mod:`emulator.formats.bits`).
"""
from numba import njit

from smc68k.emulator.formats.bits import bit_length

__all__ = ["shift_right_jam", "bit_length"]


@njit(cache=True)
def shift_right_jam(x, n):
    """``x >> n`` for ``x >= 0``, with the OR of every bit shifted out kept in bit 0.

    The kept ("sticky") bit is what lets a value carry "something non-zero was
    below here" into rounding, so that a truncated tail never looks like a tie.
    ``n >= 63`` leaves only the sticky bit (shifts of 64 or more are undefined
    in the machine, so they are not attempted).
    """
    if n <= 0:
        return x
    if n >= 63:
        return 1 if x != 0 else 0
    lost = x & ((1 << n) - 1)
    return (x >> n) | (1 if lost != 0 else 0)
