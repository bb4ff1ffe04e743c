"""The FFP routines' common tail: round a mantissa, check the exponent's range, pack the word.

Every routine that makes an FFP word ends the same way: a 32-bit mantissa with its
top bit set (its low byte the guard bits) gets half an ulp added, a carry out of
bit 31 shifts it back by one bit and raises the exponent (:func:`round_half`); an
exponent below 0 gives +0 without indication, one above 127 the largest magnitude
with the result's sign and V (:func:`range_pack`); otherwise the mantissa's top 24
bits and the sign-and-exponent byte are the word (:func:`word`).

The 68000 code of each routine spells these steps out itself, with its own
instructions and clocks, so the clocks of each exit are arguments: the calling model
passes its own block constants (they carry that routine's bus cycles, ffp/bus.py).
The clocks of the round's ``ADD.L #$80`` stay in the caller's block before the call.
"""
from numba import njit

from .codec import LARGEST
from .m68k import M32

__all__ = ["M32", "MANT", "HALF_ULP", "EXP_MAX", "UNREACHABLE", "word", "round_half",
           "range_pack"]

MANT = 0xFFFFFF00               # the 24 mantissa bits of a word (and of a 32-bit mantissa)
HALF_ULP = 0x80                 # half an ulp of the 24-bit mantissa held in 32 bits
EXP_MAX = 127                   # the largest exponent (excess 64)
UNREACHABLE = 0                 # the clocks of an exit the caller's exponent cannot take


@njit(cache=True)
def word(m, low):
    """The FFP word of a mantissa and a sign-and-exponent byte (``MOVE.B`` into the low byte).

    Parameters
    ----------
    m : int
        The mantissa in 32 bits; bits 31..8 are kept.
    low : int
        Bit 7 the sign, bits 6..0 the exponent; only bits 7..0 count.

    Returns
    -------
    int
        The word, 0 .. 2^32 - 1.
    """
    return (m & MANT) | (low & 0xFF)


@njit(cache=True)
def round_half(m, e, c, no_carry, carry):
    """Round a mantissa to nearest, halfway cases away from zero (``ADD.L #$80``).

    On a carry out of bit 31 the mantissa is shifted back by one bit (``ROXR.L #1``)
    and the exponent raised by one.

    Parameters
    ----------
    m : int
        The mantissa, at most 32 bits, its guard bit at bit 7.
    e : int
        The exponent, or the sign-and-exponent byte.
    c : int
        The clocks so far, the ``ADD.L`` included.
    no_carry, carry : int
        The clocks of the caller's code to its two exits.

    Returns
    -------
    tuple of int
        ``(m, e, clocks)`` after the round.
    """
    m += HALF_ULP
    if m > M32:
        return (m >> 1) | 0x80000000, e + 1, c + carry
    return m, e, c + no_carry


@njit(cache=True)
def range_pack(m, sign, e, c, packed, under, over):
    """The word of a rounded mantissa, a sign and an exponent, after the range check.

    An exponent below 0 gives +0 with V clear (underflow is not indicated), one above
    127 the largest magnitude with ``sign`` and V set.

    Parameters
    ----------
    m : int
        The rounded mantissa, bit 31 set.
    sign : int
        0 or 0x80.
    e : int
        The exponent (excess 64), before the check.
    c : int
        The clocks so far.
    packed, under, over : int
        The clocks of the caller's code to its three exits: the packed word, underflow,
        overflow (:data:`UNREACHABLE` for an exit its exponent cannot reach).

    Returns
    -------
    tuple of int
        ``(word, V, clocks)``.
    """
    if e < 0:
        return 0, 0, c + under
    if e > EXP_MAX:
        return LARGEST | sign, 1, c + over
    return word(m, sign | e), 0, c + packed
