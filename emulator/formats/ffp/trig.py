"""FFP sine and cosine together: bit- and cycle-exact model of firmware/runtime/ffp/sincos.s.

``sincos_core(x)`` returns ``(sin x, cos x, cycles)``; the method is described at
the top of sincos.s.  The constants the routine holds are generated here from
their definitions (``two_over_pi_bits``, ``reduction_windows``, ``COEFFICIENTS``);
a test checks that the assembly source carries the same numbers.
"""
import numpy as np
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

from .m68k import BCC_S_NOT, BCC_S_TAKEN, MOVEQ, MULU_MAX, mulu
from .pack import M32, round_half, word

__all__ = ["M32", "M64", "two_over_pi_bits", "W0", "reduction_windows", "WORDS", "COEFFICIENTS",
           "TINY", "GEN", "W0_SELECT", "TABLE_SELECT", "PRODUCT", "OCT_HEAD", "SMALL",
           "SMALL_NORMED", "SMALL_TO_NORM", "SHIFT_HEAD", "SHIFT", "FRAC_LOW", "FRAC_HIGH",
           "NORM_COMMON", "NORM_TO16", "N16", "N16_NORMED", "N16_TO_LOOP", "NLOOP_TURN",
           "NORMED", "ZSQ", "Z_SHIFT", "Z_ZERO", "ZOK", "MULHI", "SIN1", "HORNER", "UM", "COS1",
           "PACK_SIN", "PACK_COS", "PACK_MSB", "PACK_SHIFT", "PACK_NO_CARRY", "PACK_CARRY",
           "OCTANT", "KEEP", "SWAP", "sincos_core", "sincos", "cycles_sincos", "WCET_SINCOS",
           "wcet_sincos", "worst_path_sincos"]

M64 = (1 << 64) - 1


def _pi_scaled(bits: int) -> int:
    """floor(pi * 2^bits) (+-1), by Machin's formula in integers."""
    guard = bits + 16

    def atan_inv(n):
        one = 1 << guard
        total, term, k, sign = 0, one // n, 1, 1
        while term:
            total += sign * (term // k)
            term //= n * n
            k += 2
            sign = -sign
        return total
    return (4 * (4 * atan_inv(5) - atan_inv(239))) >> 16


def two_over_pi_bits(k: int) -> int:
    """floor(2/pi * 2^k) for k <= 200 (exact: pi is held to 2^-260)."""
    p = _pi_scaled(260)
    return (1 << (k + 261)) // p


W0 = two_over_pi_bits(64)          # e <= 72


def reduction_windows():
    """64-bit windows of 2/pi for e = 73 .. 127: floor(2/pi * 2^(e-26)) mod 2^64.

    With x = m * 2^(e-88), x * 2/pi mod 4 = floor(Mw * W / 2^32) * 2^-38 mod 4 up to
    the truncation: the dropped leading bits of 2/pi contribute multiples of 4.
    """
    return [two_over_pi_bits(e - 26) & M64 for e in range(73, 128)]


def _words(w):
    return [(w >> s) & 0xFFFF for s in (48, 32, 16, 0)]


# 2/pi words, row 0 for e <= 72, row e - 72 for e >= 73
WORDS = np.array([_words(W0)] + [_words(w) for w in reduction_windows()], dtype=np.int64)

# S(z) ~ sin(pi u/2)/u and C(z) ~ cos(pi u/2), z = u^2 <= 1/4, least-squares fits on
# Chebyshev nodes of u in (0, 1/2], in fixed point (scales in sincos.s).
COEFFICIENTS = {"A0": 0xC90FDA9D, "A1": 346799058, "A2": 10694623, "A3": 38625,
                "B0": 0x80000000, "B1": 662337935, "B2": 34046908, "B3": 699954, "B4": 7583}
A0, A1, A2, A3 = (COEFFICIENTS[k] for k in ("A0", "A1", "A2", "A3"))
B0, B1, B2, B3, B4 = (COEFFICIENTS[k] for k in ("B0", "B1", "B2", "B3", "B4"))

# --- block costs (68000 clocks; MULU.W 38 + 2n by its source, #imm source + 4) -------
TINY = 4 + 4 + 8 + 8 + 12 + 16      # moveq, and.b, cmp.b #52, bhi.s not, move.l #1.0, rts
GEN = 4 + 4 + 8 + 10 + 56 + 4 + 4 + 4 + 8   # ..., bhi.s taken, movem 6 regs, move.w, move.b,
#                                             clr.b, cmp.b #72
W0_SELECT = 12 + 8                  # bhi.w not, lea .LW0(pc)
TABLE_SELECT = 10 + 8 + 8 + 12 + 8 + 10   # bhi.w taken, lea, sub.b, lsl.w #3, adda.w, bra.w
PRODUCT = (8 + 4) + (4 + 4) \
    + (8 + 4) + (8 + 4 + 4 + 4 + 4 + 4 + 4 + 8) + (4 + 4) \
    + (8 + 4 + 4) + (8 + 4 + 8 + 8 + 8) \
    + 8 + 4 + (8 + 4 + 4 + 4 + 8 + 8)
# .Lprod without its 7 MULU: w3: move.w (a0)+, move.w | swap, move.w;
# w2: move.w (a0)+, move.w | add.l, moveq, addx.w, swap, swap, move.w, clr.w, add.l | swap, move.w;
# w1: move.w (a0)+, swap, move.w | add.l, moveq, addx.l, add.l, addx.l;
# w0: move.w (a0) | swap | add.l, clr.w, addx.w, swap, add.l, addx.l
OCT_HEAD = 4 + 8                    # move.b, sub.b #64 (then bcs.w)
SMALL = 10 + 4 + 4 + 4 + 4 + 4      # bcs.w taken, moveq, moveq, sub.w, move.w, tst.l
SMALL_NORMED = 10                   # bmi.w taken
SMALL_TO_NORM = 12 + 10             # bmi.w not, bra.w .Lnorm
SHIFT_HEAD = 12 + 8                 # bcs.w not, cmp.b #8 (then bls.s 10, or 8 + moveq 4)
SHIFT = 90                          # move.l, rol, lsl, move.l, rol, lsl, moveq, lsl, not.l,
#                                     and.l, or.l, and.l, add.b, tst.l  (+ 2s for each of 5 shifts)
FRAC_LOW = 10 + 4                   # bpl.s taken, moveq #0,d7
FRAC_HIGH = 8 + 4 + 6 + 6 + 4       # bpl.s not, addq.b, not.l, not.l, moveq #0,d7
# .Lnorm has no 32-bit step: the top long is never zero (tools.checks.ffp_paths.least_reduced_top_long)
NORM_COMMON = 14 + 12               # cmp.l #0xffff, bls.w not
NORM_TO16 = 14 + 10                 # cmp.l, bls.w taken
N16 = 4 + 4 + 4 + 4 + 8 + 4         # swap, swap, move.w, clr.w, add.w #16, tst.l
N16_NORMED = 10                     # bmi.w taken
N16_TO_LOOP = 12 + 10               # bmi.w not, bra.w
NLOOP_TURN = 4 + 8 + 8 + 10         # addq.w, add.l, addx.l, bpl.s taken (last turn 8)
NORMED = 8 + 8 + 4 + 4 + 4          # and.b #7, and.b #0x80, or.b, move.w d7,a1, move.l d1,a0
ZSQ = 52                            # move.l, swap, move.w, (mulu ul), (mulu uh), clr.w, swap,
#                                     add.l, add.l, add.w, subq.w, cmp.w #31
Z_SHIFT = 12 + 8                    # bhi.w not, lsr.l (+ 2(2n - 2))
Z_ZERO = 10 + 4 + 10                # bhi.w taken, moveq, bra.w
ZOK = 4 + 4 + 4                     # move.l, move.l, swap
MULHI = 44                          # the fixed part of the MULHI macro (+ 3 MULU)
SIN1 = 4 + 4 + 4 + 12 + 12 + 8      # move.w, (mulu #A3: +4 for #imm), clr.w, swap, lsl.l #2,
#                                     move.l #A2, sub.l
HORNER = 12 + 8                     # move.l #coefficient, sub.l
UM = 4 + 4 + 4                      # move.l a0,d4, move.l, swap
COS1 = 4 + 4 + 4 + 12 + 8           # move.w, (mulu #B4 +4), clr.w, swap, move.l #B3, sub.l
PACK_SIN = 4 + 4 + 4 + 4 + 16 + 4   # move.w a1, moveq, sub.w, tst.l, add.l #0x80, move.b
PACK_COS = 4 + 4 + 16 + 4           # moveq, tst.l, add.l #0x80, move.b
PACK_MSB = 10                       # bmi.s taken
PACK_SHIFT = 8 + 8 + 4              # bmi.s not, add.l, subq.w
PACK_NO_CARRY = 10                  # bcc.s taken
PACK_CARRY = 8 + 10 + 4             # bcc.s not, roxr.l, addq.w
OCTANT = 174                        # move.b, addq.b, btst #1, ..., movem 6 regs, rts (beq apart)
KEEP = 10                           # beq.s taken
SWAP = 8 + 6                        # beq.s not, exg


@njit(cache=True)
def _mulhi(a, b):
    """hi32(a * b) as the MULHI macro forms it, and its MULU clocks."""
    ah, al, bh, bl = a >> 16, a & 0xFFFF, b >> 16, b & 0xFFFF
    r = ah * bh + ((ah * bl) >> 16) + ((al * bh) >> 16)
    return r, MULHI + mulu(bl) + mulu(bh) + mulu(ah)


@njit(cache=True)
def _pack(h, e, c):
    """Normalise a 32-bit h (bit 31 or 30 set) by at most one bit, round, attach e.

    No range check: sine and cosine are at most 1, and n <= 63 keeps e above 0; the
    sign is the octant's, attached after."""
    if h & 0x80000000:
        c += PACK_MSB
    else:
        h <<= 1
        e -= 1
        c += PACK_SHIFT
    h, e, c = round_half(h, e, c, PACK_NO_CARRY, PACK_CARRY)
    return word(h, e), c


@njit(cache=True)
def _norm_steps(f1, f0, n, c):
    """.Lnorm up to the bit loop: the 16-bit step (f1 is never 0, see sincos.s).

    Returns (f1, f0, n, clocks, normalised already)."""
    if f1 > 0xFFFF:
        return f1, f0, n, c + NORM_COMMON, False
    c += NORM_TO16
    f1, f0 = ((f1 << 16) | (f0 >> 16)) & M32, (f0 << 16) & M32
    n += 16
    c += N16
    if f1 & 0x80000000:
        return f1, f0, n, c + N16_NORMED, True
    return f1, f0, n, c + N16_TO_LOOP, False


@njit(cache=True)
def sincos_core(x):
    """ffp_sincos on word x: (sin x, cos x, clocks through RTS)."""
    e = x & 0x7F
    if e <= 52:
        return x, 0x80000041, TINY
    c = GEN
    row = 0
    if e > 72:
        row = e - 72
        c += TABLE_SELECT
    else:
        c += W0_SELECT
    w3, w2, w1, w0 = WORDS[row, 0], WORDS[row, 1], WORDS[row, 2], WORDS[row, 3]
    mh, ml = x >> 16, x & 0xFF00
    c += PRODUCT + 3 * mulu(ml) + 4 * mulu(mh)
    m = ml * w3 + mh * w2
    q1 = mh * w3 + (m >> 16)
    q0 = ml * w2 + mh * w1
    q1 += q0 >> 32
    q0 = (q0 & M32) + ((m & 0xFFFF) << 16)
    q1 += q0 >> 32
    q0 = (q0 & M32) + ((ml * w1 + mh * w0) >> 16)
    q1 = (q1 + (q0 >> 32)) & M32
    q0 &= M32
    c += OCT_HEAD
    normed = False
    if e < 64:                                  # t < 1/2: o = 0, |u| = t
        o = 0
        n = 64 - e
        f1, f0 = q1, q0
        c += SMALL
        if f1 & 0x80000000:
            c += SMALL_NORMED
            normed = True
        else:
            c += SMALL_TO_NORM
    else:
        s = e - 64
        c += SHIFT_HEAD
        if s <= 8:
            c += BCC_S_TAKEN
        else:
            s = 26
            c += BCC_S_NOT + MOVEQ
        c += SHIFT + 10 * s
        whole = (q1 >> (32 - s)) if s else 0    # floor(t) mod 2^s
        f1 = ((q1 << s) | (q0 >> (32 - s))) & M32
        f0 = (q0 << s) & M32
        o = 2 * whole
        if f1 & 0x80000000:                     # frac >= 1/2: round t up, |u| = 1 - frac
            o += 1
            f1 ^= M32
            f0 ^= M32
            c += FRAC_HIGH
        else:
            c += FRAC_LOW
        n = 0
    if not normed:
        f1, f0, n, c, normed = _norm_steps(f1, f0, n, c)
    if not normed:
        while True:
            n += 1
            f1 = ((f1 << 1) | (f0 >> 31)) & M32
            f0 = (f0 << 1) & M32
            c += NLOOP_TURN
            if f1 & 0x80000000:
                c -= 2
                break
    um = f1
    c += NORMED
    # Z = u^2 * 2^34
    uh, ul = um >> 16, um & 0xFFFF
    c += ZSQ + mulu(ul) + mulu(uh)
    h = uh * uh + 2 * ((uh * ul) >> 16)
    sh = 2 * n - 2
    if sh > 31:
        z = 0
        c += Z_ZERO
    else:
        z = h >> sh
        c += Z_SHIFT + 2 * sh
    c += ZOK
    zh = z >> 16
    # S(z)
    c += SIN1 + mulu(A3) + 4
    p = A2 - (((zh * A3) >> 16) << 2)
    t, ct = _mulhi(z, p)
    p = A1 - t
    c += ct + HORNER
    t, ct = _mulhi(z, p)
    sv = A0 - t
    c += ct + HORNER + UM
    hs, ct = _mulhi(um, sv)
    c += ct
    # C(z)
    c += COS1 + mulu(B4) + 4
    p = B3 - ((zh * B4) >> 16)
    t, ct = _mulhi(z, p)
    p = B2 - t
    c += ct + HORNER
    t, ct = _mulhi(z, p)
    p = B1 - t
    c += ct + HORNER
    t, ct = _mulhi(z, p)
    cv = B0 - t
    c += ct + HORNER
    # pack both, choose by octant
    c += PACK_SIN
    sw, c = _pack(hs, 65 - n, c)
    c += PACK_COS
    cw, c = _pack(cv, 65, c)
    c += OCTANT
    if ((o + 1) >> 1) & 1:
        sw, cw = cw, sw
        c += SWAP
    else:
        c += KEEP
    sw ^= (((o >> 2) & 1) << 7) ^ (x & 0x80)
    cw ^= (((o + 2) >> 2) & 1) << 7
    return sw, cw, c


@njit(cache=True)
def sincos(x):
    """(sin x, cos x) of the FFP word x."""
    r = sincos_core(x)
    return r[0], r[1]


@njit(cache=True)
def cycles_sincos(x):
    return (sincos_core(x)[2]) & CLOCK_MASK


def _mulu_const(src):
    return 38 + 2 * bin(src & 0xFFFF).count("1")


def worst_path_sincos(pick=max):
    """Longest path: table window (e >= 73, s = 26), every MULU at its bound, the
    normalisation through the 16-bit step and then at most 15 bit turns
    (after them the top half is nonzero, so at most 15 more), n <= 63 so the Z shift is
    either skipped or at most 31, both packs through the one-bit shift and the carry.
    ``pick`` chooses among alternatives (``max``: by clocks; ffp/worst.py: clocks + N x bus)."""
    mul8 = 38 + 2 * 8                       # ml' has at most 8 ones
    prod = PRODUCT + 3 * mul8 + 4 * MULU_MAX
    reduce_ = OCT_HEAD + SHIFT_HEAD + BCC_S_NOT + MOVEQ + SHIFT + 10 * 26 + FRAC_HIGH
    norm = NORM_TO16 + N16 + N16_TO_LOOP + 15 * NLOOP_TURN - 2
    zsq = ZSQ + 2 * MULU_MAX + pick(Z_ZERO, Z_SHIFT + 2 * 30) + ZOK   # 2n - 2 is even
    mulhi = MULHI + 3 * MULU_MAX
    sin_ = SIN1 + _mulu_const(A3) + 4 + 2 * (mulhi + HORNER) + UM + mulhi
    cos_ = COS1 + _mulu_const(B4) + 4 + 3 * (mulhi + HORNER)
    pack = PACK_SIN + PACK_COS + 2 * (PACK_SHIFT + PACK_CARRY)
    return GEN + TABLE_SELECT + prod + reduce_ + norm + NORMED + zsq + sin_ + cos_ + pack \
        + OCTANT + SWAP


WCET_SINCOS = worst_path_sincos()


@njit(cache=True)
def wcet_sincos():
    return WCET_SINCOS


_pack_bus(globals(), 'trig')   # block constants carry their bus cycles (ffp/bus.py)
