"""Conversions and sign operations: host floats, integers, negation, magnitude."""
import math

from numba import njit

from .rounding import round_fit
from .specialize import INT32_BITS, SATURATE, ZERO

__all__ = ["quantize", "to_float", "from_int", "to_int", "neg", "abs_"]

_BIG_FLOAT = 2.0 ** 60


@njit(cache=True)
def quantize(x, wo, fo, so, rnd, ovf):
    """Finite float64 ``x`` into the format: ``(word, overflowed)``.

    ``x · 2^fo`` is exact in float64 (a power-of-two scaling; beyond the float
    range it is infinite, and then a multiple of 2^wo); its four-fold floor and
    whether anything is left give the funnel two bits below the point and a
    sticky bit.  From 2^60 on the value is an integer beyond every word, carried
    modulo 2^60 (exact: the float remainder is).
    """
    y = math.ldexp(x, fo)
    ay = abs(y)
    if ay >= _BIG_FLOAT:
        mag = 0 if math.isinf(ay) else int(ay % _BIG_FLOAT) << 2
        return round_fit(y < 0, mag, -2, False, True, wo, so, rnd, ovf)
    t = ay * 4.0
    m = math.floor(t)
    # a scaling below the float range (x subnormal, fo < 0) leaves 0: the value is still
    # non-zero, below every lsb, and has x's sign
    return round_fit(x < 0, int(m), -2, t != m or (y == 0.0 and x != 0.0), False, wo, so, rnd,
                     ovf)


@njit(cache=True)
def to_float(w, f):
    """The value ``w · 2^-f`` of a word, exact in float64."""
    return math.ldexp(float(w), -f)


@njit(cache=True)
def from_int(i, wo, fo, so, rnd, ovf):
    """Integer ``i`` (int32) into the format (REAL opcode I2F)."""
    return round_fit(i < 0, abs(i), fo, False, False, wo, so, rnd, ovf)


@njit(cache=True)
def to_int(a, fa):
    """``(integer, overflowed)``: a·2^-fa truncated toward zero, saturated to int32 (F2I)."""
    return round_fit(a < 0, abs(a), -fa, False, False, INT32_BITS, 1, ZERO, SATURATE)


@njit(cache=True)
def neg(a, fa, wo, fo, so, rnd, ovf):
    """-(a·2^-fa) into the output format (the most negative word overflows in its own)."""
    return round_fit(a > 0, abs(a), fo - fa, False, False, wo, so, rnd, ovf)


@njit(cache=True)
def abs_(a, fa, wo, fo, so, rnd, ovf):
    """|a·2^-fa| into the output format (the most negative word overflows in its own)."""
    return round_fit(False, abs(a), fo - fa, False, False, wo, so, rnd, ovf)
