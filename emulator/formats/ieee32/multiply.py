"""Multiplication (IEEE 754-2008 §5.4.1): mul(a, b)."""
from numba import njit

from .fields import WORK_TOP, is_inf, is_nan, is_zero, pack, round_pack, sign_of, unpack_normal, EXP_MAX
from .primitives import shift_right_jam
from .specialize import DEFAULT_NAN, mul_extra_sticky

__all__ = ["mul"]


@njit(cache=True)
def mul(a, b):
    """a · b, rounded to nearest even.  0 · inf and any NaN operand give DEFAULT_NAN.

    The 24 × 24-bit product of the normalised significands is exact in int64
    (< 2^48); 17 bits are folded into the sticky bit, leaving the leading 1 at
    bit 29 or 30, and so is lb1sf68's extra sticky bit (specialize.mul_extra_sticky).
    """
    if is_nan(a) or is_nan(b):
        return DEFAULT_NAN
    sign = sign_of(a) ^ sign_of(b)
    if is_inf(a) or is_inf(b):
        if is_zero(a) or is_zero(b):
            return DEFAULT_NAN
        return pack(sign, EXP_MAX, 0)
    if is_zero(a) or is_zero(b):
        return pack(sign, 0, 0)
    ea, ma = unpack_normal(a)
    eb, mb = unpack_normal(b)
    p = ma * mb
    sig = shift_right_jam(p, 17) | mul_extra_sticky(p)
    e = ea + eb - 127
    if sig < WORK_TOP:
        sig <<= 1
        e -= 1
    return round_pack(sign, e, sig)
