"""Binary32 fields, unpacking, and the one round-and-pack funnel.

A word is held in an int64 with value 0 .. 2^32 - 1:
bit 31 the sign s, bits 30-23 the biased exponent E, bits 22-0 the fraction f.
Value (IEEE 754-2008 §3.4): E = 255 is infinity (f = 0) or NaN (f != 0);
1 <= E <= 254 is (-1)^s · (1 + f/2^23) · 2^(E - 127);
E = 0 is (-1)^s · (f/2^23) · 2^-126 (zero and the subnormals).

Every arithmetic result is produced by :func:`round_pack`, which takes an
exact-or-sticky significand in the working form described there.
"""
from numba import njit

from .primitives import bit_length, shift_right_jam
from .specialize import FLUSH_BELOW_EXP, FLUSH_ZERO

__all__ = ["SIGN_BIT", "MAG_MASK", "FRAC_BITS", "FRAC_MASK", "HIDDEN_BIT", "EXP_MAX",
           "POS_INF", "ROUND_BITS", "ROUND_MASK", "HALF", "WORK_TOP", "sign_of", "exp_of",
           "frac_of", "is_nan", "is_inf", "is_zero", "pack", "unpack_aligned", "unpack_normal",
           "round_pack", "norm_round_pack"]

SIGN_BIT = 1 << 31
MAG_MASK = SIGN_BIT - 1            # everything but the sign
FRAC_BITS = 23
FRAC_MASK = (1 << FRAC_BITS) - 1
HIDDEN_BIT = 1 << FRAC_BITS        # the implicit leading 1 of a normal number
EXP_MAX = 0xFF                     # infinity / NaN
POS_INF = EXP_MAX << FRAC_BITS     # 0x7F800000

# Working form of round_pack: the leading 1 of a normalised significand sits
# at bit 30, giving 7 bits below the 23-bit fraction (round bit + 6 sticky).
ROUND_BITS = 7
ROUND_MASK = (1 << ROUND_BITS) - 1
HALF = 1 << (ROUND_BITS - 1)       # exactly half a unit in the last place
WORK_TOP = 1 << 30


@njit(cache=True)
def sign_of(w):
    return w >> 31


@njit(cache=True)
def exp_of(w):
    return (w >> FRAC_BITS) & EXP_MAX


@njit(cache=True)
def frac_of(w):
    return w & FRAC_MASK


@njit(cache=True)
def is_nan(w):
    return (w & MAG_MASK) > POS_INF


@njit(cache=True)
def is_inf(w):
    return (w & MAG_MASK) == POS_INF


@njit(cache=True)
def is_zero(w):
    return (w & MAG_MASK) == 0


@njit(cache=True)
def pack(sign, e, sig):
    """Assemble a word.  Adding (not OR-ing) lets a carry out of ``sig`` bump ``e``."""
    return (sign << 31) + (e << FRAC_BITS) + sig


@njit(cache=True)
def unpack_aligned(w):
    """Exponent and significand of a finite word, ready for aligning (not normalised).

    Returns ``(e, m)`` with value ``m · 2^(e - 150)``: normal numbers get their
    hidden bit, subnormals and zero get ``e = 1`` and no hidden bit (they share
    the scale of the smallest normal).
    """
    e = exp_of(w)
    f = frac_of(w)
    if e == 0:
        return 1, f
    return e, f | HIDDEN_BIT


@njit(cache=True)
def unpack_normal(w):
    """Exponent and normalised significand of a finite non-zero word.

    Returns ``(e, m)`` with ``2^23 <= m < 2^24`` and value ``m · 2^(e - 150)``;
    a subnormal is shifted up to put its leading 1 at bit 23, so its ``e`` is
    0 or negative.
    """
    e = exp_of(w)
    f = frac_of(w)
    if e == 0:
        shift = FRAC_BITS + 1 - bit_length(f)
        return 1 - shift, f << shift
    return e, f | HIDDEN_BIT


@njit(cache=True)
def round_pack(sign, e, sig, inf_exp=EXP_MAX):
    """Round ``(-1)^sign · sig · 2^(e - 156)`` to nearest even and pack it.

    ``sig`` is normally in [2^30, 2^31) (leading 1 at bit 30, see WORK_TOP), and
    then ``e`` is the biased exponent minus one, so that the leading 1 carried
    into the exponent field by :func:`pack` completes it.  Bit 0 of ``sig`` may
    be a sticky bit.  ``e < 0`` is an underflow: the significand is shifted
    right into subnormal position first, so subnormals round once, correctly;
    below 2^-152 (biased exponent under specialize.FLUSH_BELOW_EXP) the result
    is specialize.FLUSH_ZERO, as lb1sf68 has it.  ``sig < 2^30`` is allowed
    with ``e == 0`` (already subnormal, or zero).

    The result is infinity once its biased exponent after rounding reaches
    ``inf_exp``.  The default, 255, is IEEE 754's overflow in round to nearest
    (the exact value reaches the largest finite number plus half an ulp);
    addition passes specialize.ADD_INF_EXP.
    """
    if e + 1 < FLUSH_BELOW_EXP:
        return FLUSH_ZERO
    if e < 0:
        sig = shift_right_jam(sig, -e)
        e = 0
    elif e + 1 >= inf_exp:
        return pack(sign, EXP_MAX, 0)
    rest = sig & ROUND_MASK
    sig = (sig + HALF) >> ROUND_BITS
    if rest == HALF:
        sig &= ~1  # a tie: to even
    if e + (sig >> FRAC_BITS) >= inf_exp:  # the rounding carried into that exponent
        return pack(sign, EXP_MAX, 0)
    return pack(sign, e, sig)


@njit(cache=True)
def norm_round_pack(sign, e, sig):
    """:func:`round_pack` for any ``0 <= sig < 2^63``: first move its leading 1 to bit 30.

    The value ``sig · 2^(e - 156)`` is kept while normalising; bits shifted
    out on the right go into the sticky bit.
    """
    if sig == 0:
        return pack(sign, 0, 0)
    excess = bit_length(sig) - 31
    if excess > 0:
        sig = shift_right_jam(sig, excess)
    else:
        sig <<= -excess
    return round_pack(sign, e + excess, sig)
