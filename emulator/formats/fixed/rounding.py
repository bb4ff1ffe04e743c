"""The one round-and-fit funnel every operation ends in.

An operation delivers its exact result, in units of the output word's lsb, as
``(neg, mag, exp, sticky, big)``: the value is ``±(mag + d) · 2^exp`` with
``0 <= mag < 2^62`` and ``d`` in (0, 1) when ``sticky`` (some non-zero
remainder was dropped below ``mag``), else 0.  ``sticky`` is only set with
``exp <= -1``, so the dropped remainder lies below the rounding point and
cannot turn a case below one half into a tie.  ``big`` says the exact result
is known to be at least 2^40 in magnitude, beyond every word; ``mag`` then holds
it modulo 2^62 (with ``exp >= -30``), which is all a wrapped word needs.
"""
from numba import njit

from .primitives import MOD_BITS, bit_length, low_bits
from .specialize import EVEN, FLOOR, NEAREST, SATURATE

__all__ = ["round_fit", "round_q", "fit", "word_range", "wrap", "HUGE_BITS"]

#: Integers of more bits than this are beyond every word (<= 32 bits): no need to hold them.
HUGE_BITS = 40


@njit(cache=True)
def word_range(wo, so):
    """``(min word, max word)`` of a ``wo``-bit word, signed when ``so``."""
    if so:
        return -(1 << (wo - 1)), (1 << (wo - 1)) - 1
    return 0, (1 << wo) - 1


@njit(cache=True)
def wrap(r, wo, so):
    """``r`` modulo 2^wo, as the signed (two's complement) or unsigned word value."""
    u = r & ((1 << wo) - 1)
    if so and u >> (wo - 1):
        u -= 1 << wo
    return u


@njit(cache=True)
def _round_up(neg, qm, half_cmp, inexact, rnd):
    """1 if the magnitude ``qm`` (floor of the exact magnitude) must be incremented.

    ``half_cmp`` is -1, 0, 1 as the dropped fraction is below, at, above one half.
    """
    if rnd == FLOOR:
        return 1 if neg and inexact else 0
    if rnd == NEAREST:
        return 1 if half_cmp >= 0 else 0
    if rnd == EVEN:
        return 1 if half_cmp > 0 or (half_cmp == 0 and (qm & 1)) else 0
    return 0   # ZERO


@njit(cache=True)
def round_q(neg, mag, exp, sticky, big, rnd):
    """``(q, huge)``: the rounded magnitude of ``±(mag + d) · 2^exp`` (see the module), and
    whether it is beyond every word (then ``q`` holds its low bits, for a wrapped word)."""
    huge = big
    if exp >= 0:                       # an integer: no rounding
        if mag != 0 and (big or bit_length(mag) + exp > HUGE_BITS):
            huge = True
            q = 0 if exp >= MOD_BITS else low_bits(mag, MOD_BITS - exp) << exp
        else:
            q = mag << exp
    else:
        k = -exp
        if k >= 63:                    # everything is below the point, and below one half
            qm, low, half_cmp = 0, mag, -1
        else:
            qm = mag >> k
            low = mag & ((1 << k) - 1)
            half = 1 << (k - 1)
            if low > half or (low == half and sticky):
                half_cmp = 1
            elif low == half:
                half_cmp = 0
            else:
                half_cmp = -1
        q = qm + _round_up(neg, qm, half_cmp, low != 0 or sticky, rnd)
    return q, huge


@njit(cache=True)
def fit(neg, q, huge, wo, so, ovf):
    """``(word, overflowed)``: the rounded magnitude ``q`` (:func:`round_q`) signed and fitted."""
    r = -q if neg else q
    lo, hi = word_range(wo, so)
    if not huge and lo <= r <= hi:
        return r, False
    if ovf == SATURATE:
        return (lo if neg else hi), True
    return wrap(r, wo, so), True


@njit(cache=True)
def round_fit(neg, mag, exp, sticky, big, wo, so, rnd, ovf):
    """``(word, overflowed)``: ``±(mag + d) · 2^exp`` rounded per ``rnd``, fitted per ``ovf``.

    ``wo`` bits, signed when ``so`` (1) or unsigned (0); see the module for the
    input's form.
    """
    q, huge = round_q(neg, mag, exp, sticky, big, rnd)
    return fit(neg, q, huge, wo, so, ovf)
