"""Quotients: exact long division, any number of quotient bits."""
from numba import njit

from .primitives import MOD_MASK, bit_length, low_bits, MOD_BITS
from .rounding import HUGE_BITS, round_fit, word_range
from .specialize import ZERO_BY_ZERO

__all__ = ["quotient_terms", "div"]

#: Quotient bits developed per step: the remainder (< 2^32) shifted by this stays < 2^62.
STEP_BITS = 30


@njit(cache=True)
def quotient_terms(a, b, e):
    """``a / b · 2^e`` (``b != 0``, ``|a|, |b| <= 2^32``) in the funnel's form.

    For ``e < 0`` the integer quotient and the remainder suffice.  Otherwise
    ``floor(|a| · 2^(e+1) / |b|)`` is developed 30 bits at a time (one bit
    beyond the point, the remainder sticky below it), as 68000 code develops
    a long quotient word by word from ``DIVU.W`` (m68k.divu_l_w).  A quotient
    that must reach 2^42 is beyond every word; it is carried modulo 2^62.
    """
    neg = (a < 0) != (b < 0)
    n, d = abs(a), abs(b)
    q, r = n // d, n % d
    if e < 0:
        return neg, q, e, r != 0, False
    left = e + 1
    big = False
    while left > 0:
        # once q · 2^left must reach 2^42 the quotient is beyond every word
        big = big or (q != 0 and bit_length(q) + left > HUGE_BITS + 2)
        k = min(left, STEP_BITS)
        r <<= k
        q = ((low_bits(q, MOD_BITS - k) << k) if big else (q << k)) + r // d
        r %= d
        left -= k
    big = big or bit_length(q) > HUGE_BITS + 1
    return neg, q & MOD_MASK, -1, r != 0, big


@njit(cache=True)
def div(a, fa, b, fb, wo, fo, so, rnd, ovf):
    """a·2^-fa / b·2^-fb into the output format: ``(word, overflowed)``.

    ``b == 0``: the extreme of ``a``'s sign, or 0 for ``0 / 0``, flagged
    (specialize, item 3).
    """
    if b == 0:
        lo, hi = word_range(wo, so)
        if a == 0:
            return ZERO_BY_ZERO, True
        return (lo if a < 0 else hi), True
    neg, mag, e, st, big = quotient_terms(a, b, fo - fa + fb)
    return round_fit(neg, mag, e, st, big, wo, so, rnd, ovf)
