"""Implementation-defined choices and libgcc's departures from IEEE 754, in one place.

The format computes binary32 as GCC's 68000 soft-float runtime does (libgcc 12's
lb1sf68 from Debian's gcc-m68k-linux-gnu), bit for bit.  Every choice below was
found by running its routines on the instruction-level 68000 (emulator.iss.lb1sf68)
on directed and seeded random operands, and is explained by its disassembly.
Where lb1sf68 departs from IEEE 754 (and so from numpy's float32) the operations
follow lb1sf68; each departure is one item here, used at one place:

  1. ``cancellation_sign``: x + (-x) and x - x for x != 0 give the zero signed
     like x, the first operand (IEEE: +0).  Used by ``addsub.sub_mags``.
  2. ``ADD_INF_EXP``: a sum that carries out of the top binade is packed with
     biased exponent 255 and its rounded fraction, a NaN pattern unless that
     fraction is 0 (IEEE: infinity).  Used by ``addsub.add_mags``.
  3. ``FLUSH_BELOW_EXP``, ``FLUSH_ZERO``: a product or quotient below 2^-152 in
     magnitude, and x / inf, is +0 whatever its sign (IEEE: the sign of the
     exact result).  Used by ``fields.round_pack`` and ``divide.div``.
  4. ``DIV_STICKY_ALWAYS``: the quotient's sticky bit is always set, so an exact
     tie rounds away from zero (IEEE: to even).  Only subnormal quotients can be
     exact ties.  Used by ``divide.div``.
  5. ``mul_extra_sticky``: bit 30 of the 48-bit significand product also goes
     into the sticky bit, so a tie with that bit set rounds away from zero
     (IEEE: to even).  Used by ``multiply.mul``.

Two interface choices are not lb1sf68's: ``cmp`` answers 2 for unordered
operands where ``__cmpsf2`` answers 1 (the caller maps it), and ``neg`` is the
sign-bit flip GCC compiles ``-x`` to (``__negsf2``, which GCC does not call,
gives +0 for both zeros).
"""
from numba import njit

__all__ = ["DEFAULT_NAN", "INT32_MIN", "INT32_MAX", "ADD_INF_EXP", "FLUSH_BELOW_EXP",
           "FLUSH_ZERO", "DIV_STICKY_ALWAYS", "cancellation_sign", "mul_extra_sticky",
           "nan_to_int"]

#: The one NaN every operation returns.  libgcc's lb1sf68 (``__addsf3``,
#: ``__subsf3``, ``__mulsf3``, ``__divsf3``) returns ``-1`` in d0 (0xFFFFFFFF:
#: sign set, all exponent and fraction bits set) for every invalid operation
#: (inf - inf, 0 * inf, 0 / 0, inf / inf) and for every NaN operand, quiet or
#: signalling: it never propagates a payload.  The operations here do the same.
#: (The overflow patterns of item 2 are NaNs too, but not this one.)
DEFAULT_NAN = 0xFFFFFFFF

INT32_MIN = -(1 << 31)
INT32_MAX = (1 << 31) - 1

#: Item 2.  The biased exponent, after rounding, from which an addition's result
#: is infinity.  ``__addsf3`` tests for overflow only once it has rounded, and
#: only for an exponent above 255, so an exact sum in [2^128, 2^129) is rounded
#: in that binade and packed as ``sign | 255 << 23 | fraction``: a NaN pattern,
#: or infinity when the fraction is 0 (0x7F7FFFFF + 0x7F7FFFFF = 0x7FFFFFFF,
#: 0x7F000000 + 0x7F000000 = 0x7F800000).  The rounding cannot carry out of that
#: binade (the largest sum, 2^129 - 2^105, is exact).  A sum below 2^128 that
#: rounds up to it lands on exponent 255 with fraction 0: infinity, as in IEEE.
#: A difference of like signs cannot overflow (a difference of unlike signs adds the
#: magnitudes and meets the same corner, e.g. MAX - (-MAX)); multiply and divide test ``>= 255`` after
#: rounding (IEEE), the default of ``round_pack``.
ADD_INF_EXP = 256

#: Item 3.  ``__mulsf3`` and ``__divsf3`` return +0 (``moveq #0,d0``, no sign)
#: when the biased exponent of the exact result, normalised, is below -25, that
#: is, when its magnitude is below 2^-152.  From 2^-152 up the result is rounded
#: (to a signed zero or a subnormal) as usual.  ``__divsf3`` takes the same exit
#: for a finite non-zero x divided by an infinity (0 / inf keeps its sign).
#: Sums, differences and conversions are never that small unless exactly zero
#: (they are multiples of 2^-149), so the rule sits in the shared funnel.
FLUSH_BELOW_EXP = -25
FLUSH_ZERO = 0x00000000

#: Item 4.  ``__divsf3`` develops 26 quotient bits and then passes a non-zero
#: sticky word whether or not the remainder is zero (on an exact quotient it is
#: left holding the divisor).  So the round bit alone decides: a quotient
#: exactly halfway rounds away from zero (0x00400000 / 0x4B000000 = 2^-150 gives
#: 0x00000001; IEEE: 0).  Normal quotients are never exact ties (a 25-bit odd
#: significand cannot be a quotient of two 24-bit ones), so only subnormal
#: results differ from IEEE.
DIV_STICKY_ALWAYS = True


@njit(cache=True)
def cancellation_sign(sign_a):
    """Sign of the exact zero x + (-x), x != 0, with ``sign_a`` the first operand's sign.

    ``__addsf3`` returns the zero with the sign it had chosen for the result,
    the first operand's; IEEE 754 §6.3 asks for +0 in round to nearest.  Sums of
    two zeros are not cancellations: they follow IEEE (-0 only for -0 + -0).
    """
    return sign_a


@njit(cache=True)
def mul_extra_sticky(p):
    """The bit ``__mulsf3`` wrongly ORs into the sticky bit, from the 48-bit product ``p``.

    Repacking the product, it keeps bit 30 of ``p`` among the bits below the
    round bit (a mask of 0xFD00 where 0xFC00 would drop it), besides using it as
    the significant bit it is.  It matters only at an exact tie (round bit set,
    every bit below it clear), which then rounds away from zero:
    0x3F800080 · 0x3F808000 gives 0x3F808081 (IEEE: 0x3F808080).
    """
    return (p >> 30) & 1


@njit(cache=True)
def nan_to_int(sign):
    """Integer result of converting a NaN whose sign bit is ``sign``.

    libgcc's ``__fixsfsi`` treats NaN like any value of exponent too large for
    int32 and saturates by the sign bit: a NaN with the sign clear gives
    2^31 - 1, with the sign set -2^31 (so DEFAULT_NAN converts to -2^31).
    (That routine itself needs a 68881 to run; the rule is read off its
    disassembly and checked on a 68040 model.)
    """
    return INT32_MIN if sign else INT32_MAX
