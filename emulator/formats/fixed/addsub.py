"""Sums, differences and comparisons: the exact sum of two scaled words."""
from numba import njit

from .primitives import MOD_BITS, MOD_MASK, bit_length, floor_shift, low_bits, sign_mag
from .rounding import round_fit

__all__ = ["sum_terms", "add", "sub", "cmp"]

#: Largest bit length of an aligned operand that stays exact in int64 with room for the sum.
EXACT_BITS = 61


@njit(cache=True)
def sum_terms(x, ex, y, ey):
    """``x · 2^ex + y · 2^ey`` (``|x|, |y| <= 2^32``) in the funnel's form (see rounding).

    The coarser term (larger exponent) is kept exact.  The finer one is kept
    exact down to 2^-1 and floor-shifted below that, its remainder kept apart
    as the sticky bit: the sum's remainder is then that one term's, a fraction
    in [0, 1) of 2^-1, all below the rounding point (and below one half).  When
    the coarse term aligned to the fine one would exceed 2^61 the sum is beyond
    every word (at least 2^61 - 2^33 units of 2^-1) and is carried modulo 2^62
    with the coarse term's sign.
    """
    if ex < ey:
        x, ex, y, ey = y, ey, x, ex
    ew = min(ex, -1)
    if ey < ew:
        y, sticky = floor_shift(y, ew - ey)
        e = ew
    else:
        sticky = False
        e = ey
    d = ex - e
    ax = abs(x)
    if ax == 0:
        neg, mag, sticky = sign_mag(y, sticky)
        return neg, mag, e, sticky, False
    if bit_length(ax) + d <= EXACT_BITS:
        neg, mag, sticky = sign_mag((x << d) + y, sticky)
        return neg, mag, e, sticky, False
    neg = x < 0
    m = (0 if d >= MOD_BITS else low_bits(ax, MOD_BITS - d) << d) + (-y if neg else y)
    if neg and sticky:
        m -= 1
    return neg, m & MOD_MASK, e, sticky, True


@njit(cache=True)
def add(a, fa, b, fb, wo, fo, so, rnd, ovf):
    """a·2^-fa + b·2^-fb into the output format: ``(word, overflowed)``."""
    neg, mag, e, st, big = sum_terms(a, fo - fa, b, fo - fb)
    return round_fit(neg, mag, e, st, big, wo, so, rnd, ovf)


@njit(cache=True)
def sub(a, fa, b, fb, wo, fo, so, rnd, ovf):
    """a·2^-fa - b·2^-fb into the output format."""
    neg, mag, e, st, big = sum_terms(a, fo - fa, -b, fo - fb)
    return round_fit(neg, mag, e, st, big, wo, so, rnd, ovf)


@njit(cache=True)
def cmp(a, fa, b, fb):
    """-1, 0, 1 as a·2^-fa is below, equal to, above b·2^-fb (exactly)."""
    neg, mag, _, st, big = sum_terms(a, -fa, -b, -fb)
    if mag == 0 and not st and not big:
        return 0
    return -1 if neg else 1
