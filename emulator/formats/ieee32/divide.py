"""Division (IEEE 754-2008 §5.4.1): div(a, b)."""
from numba import njit

from .fields import is_inf, is_nan, is_zero, pack, round_pack, sign_of, unpack_normal, EXP_MAX
from .specialize import DEFAULT_NAN, DIV_STICKY_ALWAYS, FLUSH_ZERO

__all__ = ["div"]


@njit(cache=True)
def div(a, b):
    """a / b, rounded to nearest (exact ties per specialize.DIV_STICKY_ALWAYS).

    x / 0 is a signed infinity for x != 0; 0 / 0, inf / inf and any NaN
    operand give DEFAULT_NAN; 0 / x is a signed zero, x / inf for finite
    x != 0 is specialize.FLUSH_ZERO.  One integer division of the dividend's
    significand, shifted up by 30 or 31 bits, gives a quotient with its
    leading 1 at bit 30; a non-zero remainder becomes the sticky bit (with
    DIV_STICKY_ALWAYS, lb1sf68's, the sticky bit is set even without one).
    """
    if is_nan(a) or is_nan(b):
        return DEFAULT_NAN
    sign = sign_of(a) ^ sign_of(b)
    if is_inf(a):
        if is_inf(b):
            return DEFAULT_NAN
        return pack(sign, EXP_MAX, 0)
    if is_zero(a):
        if is_zero(b):
            return DEFAULT_NAN
        return pack(sign, 0, 0)
    if is_zero(b):
        return pack(sign, EXP_MAX, 0)
    if is_inf(b):
        return FLUSH_ZERO
    ea, ma = unpack_normal(a)
    eb, mb = unpack_normal(b)
    if ma >= mb:
        num = ma << 30
        e = ea - eb + 126
    else:
        num = ma << 31
        e = ea - eb + 125
    q = num // mb
    if DIV_STICKY_ALWAYS or q * mb != num:
        q |= 1
    return round_pack(sign, e, q)
