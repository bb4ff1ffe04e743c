"""Integer conversions (IEEE 754-2008 §5.4.1, §5.8): from_int(i), to_int(a)."""
from numba import njit

from .fields import HIDDEN_BIT, exp_of, frac_of, is_nan, norm_round_pack, sign_of
from .specialize import INT32_MAX, INT32_MIN, nan_to_int

__all__ = ["from_int", "to_int"]

# Scale of norm_round_pack's working form: sig · 2^(e - 156), so e = 156 means sig itself.
_UNIT_E = 156
_BIAS = 127


@njit(cache=True)
def from_int(i):
    """The int32 in the low 32 bits of ``i`` (two's complement), rounded to nearest even.

    Magnitudes above 2^24 lose bits; -2^31 converts exactly.
    """
    x = ((i & 0xFFFFFFFF) ^ 0x80000000) - 0x80000000
    if x < 0:
        return norm_round_pack(1, _UNIT_E, -x)
    return norm_round_pack(0, _UNIT_E, x)


@njit(cache=True)
def to_int(a):
    """a truncated toward zero, saturated to [-2^31, 2^31 - 1]; NaN per specialize.nan_to_int."""
    sign = sign_of(a)
    if is_nan(a):
        return nan_to_int(sign)
    e = exp_of(a)
    if e >= _BIAS + 31:      # |a| >= 2^31, infinities included
        return INT32_MIN if sign else INT32_MAX
    if e < _BIAS:            # |a| < 1
        return 0
    m = frac_of(a) | HIDDEN_BIT
    shift = e - _BIAS - 23
    if shift >= 0:
        m <<= shift
    else:
        m >>= -shift
    return -m if sign else m
