"""Integer primitives on int64: the bottom layer of the format.

Nothing here knows about fraction lengths.  Every shift guards its count:
shifts of 64 or more are undefined in the machine, so they are not attempted.
"""
from numba import njit

from smc68k.emulator.formats.bits import bit_length

__all__ = ["bit_length", "MOD_BITS", "MOD_MASK", "low_bits", "floor_shift", "sign_mag"]

#: Values too large to hold exactly are carried modulo 2^MOD_BITS: enough for
#: the low word_bits (<= 32) of a result after a right shift of up to 30 bits.
MOD_BITS = 62
MOD_MASK = (1 << MOD_BITS) - 1


@njit(cache=True)
def low_bits(x, n):
    """``x mod 2^n`` for ``0 <= n``; ``x`` itself for ``x >= 0`` and ``n >= 63``."""
    if n >= 63:
        return x
    return x & ((1 << n) - 1)


@njit(cache=True)
def floor_shift(x, k):
    """``(floor(x / 2^k), remainder != 0)`` for any int64 ``x`` and ``k >= 0``."""
    if k <= 0:
        return x, False
    if k >= 63:
        return (-1 if x < 0 else 0), x != 0
    return x >> k, (x & ((1 << k) - 1)) != 0


@njit(cache=True)
def sign_mag(v, sticky):
    """``(negative, magnitude, sticky)`` of the value ``v + d``, ``d`` in [0, 1).

    ``sticky`` says ``d > 0``; a floor shift leaves its remainder as such a
    non-negative fraction.  For ``v < 0`` the magnitude is ``|v| - d``, that is
    ``(|v| - 1) + (1 - d)``: the integer part drops by one when ``d > 0``.
    """
    if v >= 0:
        return False, v, sticky
    if sticky:
        return True, -v - 1, True
    return True, -v, False
