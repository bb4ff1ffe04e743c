"""Products: the exact 64-bit product of the magnitudes, from four MULU.W."""
from numba import njit

from .m68k import mulu_l64
from .primitives import MOD_MASK
from .rounding import round_fit

__all__ = ["product_terms", "mul"]


@njit(cache=True)
def product_terms(a, b, e):
    """``a · b · 2^e`` (``|a|, |b| < 2^32``) in the funnel's form (see rounding).

    The magnitude product may reach 2^64 (unsigned 32-bit operands): from 2^62 on
    it is shifted right two bits into the sticky bit when that stays below the
    rounding point (``e <= -3``), and is otherwise beyond every word (at least
    2^60 lsbs), carried modulo 2^62.
    """
    neg = (a < 0) != (b < 0)
    high, low = mulu_l64(abs(a), abs(b))
    if high < 1 << 30:
        return neg, (high << 32) | low, e, False, False
    if e <= -3:
        return neg, (high << 30) | (low >> 2), e + 2, (low & 3) != 0, False
    return neg, (((high & 0x3FFFFFFF) << 32) | low) & MOD_MASK, e, False, True


@njit(cache=True)
def mul(a, fa, b, fb, wo, fo, so, rnd, ovf):
    """a·2^-fa · b·2^-fb into the output format: ``(word, overflowed)``."""
    neg, mag, e, st, big = product_terms(a, b, fo - fa - fb)
    return round_fit(neg, mag, e, st, big, wo, so, rnd, ovf)
