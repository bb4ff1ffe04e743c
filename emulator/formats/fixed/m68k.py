"""The MC68000 integer instructions fixed-point code is made of, as scalar kernels.

Definitions from Motorola's *M68000 Family Programmer's Reference Manual*
(M68000PM/AD, rev. 1, 1992), section 4: MULS/MULU (16 x 16 -> 32),
DIVS/DIVU (32 / 16 -> 16-bit quotient and remainder, V on quotient overflow
with the destination unchanged, a trap on a zero divisor), ASL/ASR/LSR (count
1..8 as an immediate, or a register's count modulo 64).  Register contents are
given as in the manual's operation lines: signed instructions take and return
the signed value of the operand, unsigned ones its unsigned value.

The 68000 has no 32 x 32 multiply and no 32 / 32 divide; :func:`mulu_l64` and
:func:`divu_l_w` are the compositions 68000 code uses instead (four ``MULU.W``;
two ``DIVU.W``), which the format's exact operations rely on.
"""
from numba import njit

__all__ = ["sext", "lsl_long", "shift_long", "muls_w", "mulu_w", "mulu_l64", "divs_w", "divu_w", "divu_l_w",
           "shift_count", "asl", "asr", "lsr"]

M16 = 0xFFFF
M32 = 0xFFFFFFFF


@njit(cache=True, inline="always")
def sext(x, bits):
    """The signed value of the low ``bits`` bits of ``x`` (``EXT``; what ``MOVE.W`` of a
    register leaves in a word variable)."""
    x &= (1 << bits) - 1
    return x - (1 << bits) if x >> (bits - 1) else x


@njit(cache=True, inline="always")
def lsl_long(x, k):
    """LSL.L of the signed long ``x`` by ``k`` (0 from 32 on: the code's ``MOVEQ #0``), as
    the signed long it leaves."""
    if k >= 32:
        return 0
    return sext(x << k, 32)


@njit(cache=True, inline="always")
def shift_long(x, k):
    """The signed long ``x`` shifted left by ``k`` > 0 (LSL.L, wrapped) or arithmetically
    right by ``-k`` (ASR.L: floor, at most 31 bits)."""
    if k > 0:
        return lsl_long(x, k)
    return x >> min(-k, 31)


@njit(cache=True)
def muls_w(a, b):
    """MULS.W: signed 16 x 16 -> signed 32-bit product (PRM 4-139; never overflows)."""
    return sext(a, 16) * sext(b, 16)


@njit(cache=True)
def mulu_w(a, b):
    """MULU.W: unsigned 16 x 16 -> unsigned 32-bit product (PRM 4-148)."""
    return (a & M16) * (b & M16)


@njit(cache=True)
def mulu_l64(a, b):
    """``(high, low)`` 32-bit halves of the unsigned 64-bit product of 32-bit ``a``, ``b``.

    The 68000 way: four ``MULU.W`` partial products of the 16-bit halves
    (``SWAP`` gives the high halves), the two middle ones added with the carry
    kept (``ADD.L``/``ADDX.L``), shifted by 16 and added into the 64-bit sum.
    """
    ah, al = (a >> 16) & M16, a & M16
    bh, bl = (b >> 16) & M16, b & M16
    mid = mulu_w(ah, bl) + mulu_w(al, bh)          # < 2^33: the carry of the ADD.L
    low = mulu_w(al, bl) + ((mid & M16) << 16)     # < 2^33: the carry into the high long
    high = mulu_w(ah, bh) + (mid >> 16) + (low >> 32)
    return high, low & M32


@njit(cache=True)
def divs_w(dividend, divisor):
    """DIVS.W: ``(quotient, remainder, v_flag, destination_after)`` (PRM 4-86).

    ``dividend`` is the signed 32-bit destination, ``divisor`` the signed 16-bit
    source.  The quotient is truncated toward zero and the remainder has the
    dividend's sign.  When the quotient does not fit 16 signed bits (outside
    -32768 .. 32767) V is set and the destination is left unchanged; the
    quotient and remainder returned are then what its low and high words hold
    (the dividend's halves), as code reading the register would find them.
    Otherwise the destination is remainder:quotient (high:low words), returned
    as its signed 32-bit value.  A zero divisor traps (vector 5): raised here.
    """
    dividend = sext(dividend, 32)
    divisor = sext(divisor, 16)
    if divisor == 0:
        raise ZeroDivisionError("DIVS.W: zero divide trap (vector 5)")
    q = abs(dividend) // abs(divisor)
    if (dividend < 0) != (divisor < 0):
        q = -q
    r = dividend - q * divisor
    if q < -32768 or q > 32767:
        return sext(dividend, 16), sext(dividend >> 16, 16), 1, dividend
    return q, r, 0, sext(((r & M16) << 16) | (q & M16), 32)


@njit(cache=True)
def divu_w(dividend, divisor):
    """DIVU.W: ``(quotient, remainder, v_flag, destination_after)`` (PRM 4-93).

    Unsigned 32-bit destination / unsigned 16-bit source; V and an unchanged
    destination when the quotient exceeds 65535 (that is, when the high word of
    the dividend is at least the divisor); a zero divisor traps.
    """
    dividend &= M32
    divisor &= M16
    if divisor == 0:
        raise ZeroDivisionError("DIVU.W: zero divide trap (vector 5)")
    q, r = dividend // divisor, dividend % divisor
    if q > M16:
        return dividend & M16, dividend >> 16, 1, dividend
    return q, r, 0, (r << 16) | q


@njit(cache=True)
def divu_l_w(dividend, divisor):
    """``(quotient, remainder)`` of unsigned 32-bit / 16-bit with a 32-bit quotient.

    Two ``DIVU.W`` that can never overflow: the high word over the divisor
    gives the quotient's high word and a remainder ``r < divisor``; then
    ``r:low word`` over the divisor (its high word ``r`` is below the divisor,
    so V stays clear) gives the low word.  ``divisor`` != 0.
    """
    qh, r, _, _ = divu_w((dividend >> 16) & M16, divisor)
    ql, r, _, _ = divu_w((r << 16) | (dividend & M16), divisor)
    return (qh << 16) | ql, r


@njit(cache=True)
def shift_count(field, immediate):
    """The shift count a register-shift instruction uses (PRM 4-22, 4-113).

    An immediate count field 1..7 is the count and 0 means 8; a count in a data
    register is taken modulo 64.
    """
    if immediate:
        field &= 7
        return 8 if field == 0 else field
    return field & 63


@njit(cache=True)
def asr(value, count, size):
    """ASR: ``(result, c_flag, v_flag)``, arithmetic shift right by ``count`` (already decoded).

    The sign bit is replicated; C (and X) is the last bit shifted out, 0 for a
    zero count; V is always 0.  ``value`` is the operand's low ``size`` bits;
    the result is returned as the unsigned ``size``-bit pattern.
    """
    mask = (1 << size) - 1
    s = sext(value, size)
    if count == 0:
        return s & mask, 0, 0
    if count >= size:
        return (-1 if s < 0 else 0) & mask, 1 if s < 0 else 0, 0
    return (s >> count) & mask, (s >> (count - 1)) & 1, 0


@njit(cache=True)
def lsr(value, count, size):
    """LSR: ``(result, c_flag, v_flag)``, zeros shifted in; C the last bit out; V = 0."""
    u = value & ((1 << size) - 1)
    if count == 0:
        return u, 0, 0
    if count > size:
        return 0, 0, 0
    return u >> count, (u >> (count - 1)) & 1, 0


@njit(cache=True)
def asl(value, count, size):
    """ASL: ``(result, c_flag, v_flag)``, zeros shifted in on the right.

    C (and X) is the last bit shifted out of the top; V is set if the most
    significant bit changes at any time during the shift, that is, if the top
    ``count + 1`` bits of the operand (all of them once ``count >= size``) are
    not all equal.
    """
    mask = (1 << size) - 1
    u = value & mask
    if count == 0:
        return u, 0, 0
    if count >= size:
        c = u & 1 if count == size else 0
        return 0, c, 1 if u != 0 else 0
    top = u >> (size - 1 - count)                  # the top count + 1 bits
    v = 0 if top == 0 or top == (1 << (count + 1)) - 1 else 1
    return (u << count) & mask, (u >> (size - count)) & 1, v
