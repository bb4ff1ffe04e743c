"""Addition and subtraction (IEEE 754-2008 §5.4.1): add(a, b), sub(a, b)."""
from numba import njit

from .fields import (SIGN_BIT, WORK_TOP, exp_of, is_inf, is_nan, norm_round_pack, pack,
                     round_pack, sign_of, unpack_aligned, EXP_MAX)
from .primitives import shift_right_jam
from .specialize import ADD_INF_EXP, DEFAULT_NAN, cancellation_sign

__all__ = ["add_mags", "sub_mags", "add", "sub"]


@njit(cache=True)
def add_mags(sign, a, b):
    """``(-1)^sign · (|a| + |b|)`` for finite words.

    Significands go to bit 29 (one bit of headroom for the carry) and the
    smaller is aligned with a sticky shift; the sum then needs at most one
    bit of normalisation, left or none.  A sum that carries out of the top
    binade is packed as lb1sf68 does it (specialize.ADD_INF_EXP).
    """
    ea, ma = unpack_aligned(a)
    eb, mb = unpack_aligned(b)
    if ea < eb:
        ea, eb = eb, ea
        ma, mb = mb, ma
    s = (ma << 6) + shift_right_jam(mb << 6, ea - eb)
    if s < WORK_TOP:
        return round_pack(sign, ea - 1, s << 1, ADD_INF_EXP)
    return round_pack(sign, ea, s, ADD_INF_EXP)


@njit(cache=True)
def sub_mags(sign, a, b):
    """``(-1)^sign · (|a| - |b|)`` for finite words.

    Significands go to bit 30.  With exponents two or more apart the aligned
    subtrahend is below 2^29, so the difference loses at most one leading bit
    and the sticky bit still decides the rounding; with exponents at most one
    apart the alignment is exact and any cancellation is exact too.  An exact
    zero is signed per specialize.cancellation_sign when the operands are not
    zero, and +0 when they are ((+0) + (-0) and (-0) + (+0)).
    """
    ea, ma = unpack_aligned(a)
    eb, mb = unpack_aligned(b)
    ma <<= 7
    mb <<= 7
    if ea > eb:
        d = ma - shift_right_jam(mb, ea - eb)
    elif ea < eb:
        d = mb - shift_right_jam(ma, eb - ea)
        ea = eb
        sign ^= 1
    else:
        d = ma - mb
        if d == 0:
            return pack(cancellation_sign(sign) if ma != 0 else 0, 0, 0)
        if d < 0:
            d = -d
            sign ^= 1
    return norm_round_pack(sign, ea - 1, d)


@njit(cache=True)
def add(a, b):
    """a + b, rounded to nearest even.  inf + -inf and any NaN operand give DEFAULT_NAN."""
    if is_nan(a) or is_nan(b):
        return DEFAULT_NAN
    sa = sign_of(a)
    sb = sign_of(b)
    if exp_of(a) == EXP_MAX:
        if is_inf(b) and sa != sb:
            return DEFAULT_NAN
        return a
    if exp_of(b) == EXP_MAX:
        return b
    if sa == sb:
        return add_mags(sa, a, b)
    return sub_mags(sa, a, b)


@njit(cache=True)
def sub(a, b):
    """a - b = a + (-b) (flipping a NaN's sign leaves it a NaN)."""
    return add(a, b ^ SIGN_BIT)
