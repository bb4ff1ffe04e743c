"""int32 <-> FFP: models of firmware/runtime/ffp/from_int.s and to_int.s.

``from_int_core(i)`` -> (word, cycles); ``to_int_core(a)`` -> (int32 value, v, cycles).
"""
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

from .m68k import BCC_S_NOT, BCC_S_TAKEN
from .pack import M32, round_half, word

__all__ = ["M32", "FI_HEAD", "FI_ZERO", "FI_POS", "FI_NEG", "FI_16_SKIP", "FI_16", "FI_8_SKIP",
           "FI_8", "FI_TEST_DONE", "FI_TEST_GO", "FI_BIT", "FI_ROUND", "FI_NO_CARRY",
           "FI_CARRY", "FI_PACK", "from_int_core", "from_int", "cycles_from_int",
           "WCET_FROM_INT", "wcet_from_int", "worst_path_from_int", "TI_HEAD", "TI_SMALL",
           "TI_ZERO", "TI_POS", "TI_NEG", "TI_BIG", "TI_OVF_ENTRY", "TI_E96", "TI_E96_POS",
           "TI_E96_NEG", "TI_MIN", "TI_MIN_OVF", "TI_SAT", "to_int_core", "to_int", "to_int_v",
           "cycles_to_int", "WCET_TO_INT", "wcet_to_int", "worst_path_to_int"]

FI_HEAD = 4 + 4                 # moveq #96, tst.l
FI_ZERO = 8 + 10 + 16           # bgt.s not, beq.s taken, rts
FI_POS = 10                     # bgt.s taken
FI_NEG = 8 + 8 + 4 + 6          # bgt.s not, beq.s not, moveq #-32, neg.l
FI_16_SKIP = 14 + 10            # cmp.l #0xffff, bhi.s taken
FI_16 = 14 + 8 + 4 + 8          # cmp.l, bhi.s not, swap, sub.b #16
FI_8_SKIP = 14 + 10             # cmp.l #0xffffff, bhi.s taken
FI_8 = 14 + 8 + 24 + 4          # cmp.l, bhi.s not, lsl.l #8, subq.b #8
FI_TEST_DONE = 4 + 10           # tst.l, bmi.s taken
FI_TEST_GO = 4 + 8              # tst.l, bmi.s not
FI_BIT = 4 + 8 + 10             # subq.b, add.l, bpl.s taken (the last turn: 8, not 10)
FI_ROUND = 16                   # add.l #0x80
FI_NO_CARRY = 10                # bcc.s taken
FI_CARRY = 8 + 10 + 4           # bcc.s not, roxr.l, addq.b
FI_PACK = 4 + 16                # move.b, rts


@njit(cache=True)
def from_int_core(i):
    """ffp_from_int on the int32 value i: (word, clocks)."""
    c = FI_HEAD
    if i == 0:
        return 0, c + FI_ZERO
    if i > 0:
        low = 96
        m = i
        c += FI_POS
    else:
        low = 0xE0
        m = -i
        c += FI_NEG
    if m <= 0xFFFF:
        m <<= 16
        low -= 16
        c += FI_16
    else:
        c += FI_16_SKIP
    if m <= 0xFFFFFF:
        m <<= 8
        low -= 8
        c += FI_8
    else:
        c += FI_8_SKIP
    if m & 0x80000000:
        c += FI_TEST_DONE
    else:
        c += FI_TEST_GO
        while True:
            low -= 1
            m <<= 1
            c += FI_BIT
            if m & 0x80000000:
                c -= 2
                break
    m, low, c = round_half(m, low, c + FI_ROUND, FI_NO_CARRY, FI_CARRY)
    return word(m, low), c + FI_PACK      # an int32 is in range: no exponent check


@njit(cache=True)
def from_int(i):
    """int32 i as FFP, rounded to nearest (halfway away from zero) beyond 24 bits."""
    return from_int_core(i)[0]


@njit(cache=True)
def cycles_from_int(i):
    return (from_int_core(i)[1]) & CLOCK_MASK


# 16- and 8-bit steps and seven single bits (i = 1) and no rounding carry, or the
# carry path; the longest is taken from each alternative.
def worst_path_from_int(pick=max):
    """``pick`` chooses among alternatives (``max``: by clocks; ffp/worst.py: clocks + N x bus)."""
    return FI_HEAD + pick(FI_NEG, FI_POS) + pick(FI_16, FI_16_SKIP) + pick(FI_8, FI_8_SKIP) \
        + pick(FI_TEST_GO + 7 * FI_BIT - 2, FI_TEST_DONE) + FI_ROUND \
        + pick(FI_CARRY, FI_NO_CARRY) + FI_PACK


WCET_FROM_INT = worst_path_from_int()


@njit(cache=True)
def wcet_from_int():
    return WCET_FROM_INT


TI_HEAD = 4 + 4 + 8             # moveq, and.b, sub.b #96
TI_SMALL = 8 + 4 + 8            # bge.s not, neg.b, cmp.b #31
TI_ZERO = 10 + 4 + 16           # bhi.s taken, moveq, rts
TI_POS = 8 + 4 + 8 + 4 + 8 + 16  # bhi.s not, tst.b, bmi.s not, clr.b, lsr.l (8 + 2s), rts
TI_NEG = 8 + 4 + 10 + 4 + 8 + 6 + 16   # bhi.s not, tst.b, bmi.s taken, clr.b, lsr.l, neg.l, rts
TI_BIG = 10                     # bge.s taken
TI_OVF_ENTRY = 10 + 4           # bne.s taken, tst.b
TI_E96 = 8 + 4                  # bne.s not, tst.b
TI_E96_POS = 10                 # bpl.s taken to .Lovfp
TI_E96_NEG = 8 + 4 + 14         # bpl.s not, clr.b, cmp.l
TI_MIN = 8 + 16                 # bne.s not, rts
TI_MIN_OVF = 10                 # bne.s taken to .Lovfn
TI_SAT = 12 + 20 + 16           # move.l #, ori.b #2,ccr, rts


@njit(cache=True)
def to_int_core(a):
    """ffp_to_int: (a truncated toward zero as a signed int, V, clocks)."""
    e = a & 0x7F
    c = TI_HEAD
    neg = a & 0x80
    if e >= 96:
        c += TI_BIG
        if e > 96:
            c += TI_OVF_ENTRY
            if neg:
                return -0x80000000, 1, c + BCC_S_TAKEN + TI_SAT
            return 0x7FFFFFFF, 1, c + BCC_S_NOT + TI_SAT
        c += TI_E96
        if not neg:
            return 0x7FFFFFFF, 1, c + TI_E96_POS + TI_SAT
        c += TI_E96_NEG
        if a & 0xFFFFFF00 == 0x80000000:
            return -0x80000000, 0, c + TI_MIN
        return -0x80000000, 1, c + TI_MIN_OVF + TI_SAT
    c += TI_SMALL
    s = 96 - e
    if s > 31:
        return 0, 0, c + TI_ZERO
    n = (a & 0xFFFFFF00) >> s
    if neg:
        return -n, 0, c + TI_NEG + 2 * s
    return n, 0, c + TI_POS + 2 * s


@njit(cache=True)
def to_int(a):
    """a truncated toward zero; overflow saturates to the int32 of a's sign."""
    return to_int_core(a)[0]


@njit(cache=True)
def to_int_v(a):
    return to_int_core(a)[1]


@njit(cache=True)
def cycles_to_int(a):
    return (to_int_core(a)[2]) & CLOCK_MASK


def worst_path_to_int(pick=max):
    """``pick`` chooses among alternatives (``max``: by clocks; ffp/worst.py: clocks + N x bus)."""
    return TI_HEAD + pick(TI_SMALL + pick(TI_ZERO, TI_NEG + 2 * 31, TI_POS + 2 * 31),
                          TI_BIG + TI_OVF_ENTRY + pick(BCC_S_TAKEN, BCC_S_NOT) + TI_SAT,
                          TI_BIG + TI_E96 + TI_E96_POS + TI_SAT,
                          TI_BIG + TI_E96 + TI_E96_NEG + pick(TI_MIN, TI_MIN_OVF + TI_SAT))


WCET_TO_INT = worst_path_to_int()


@njit(cache=True)
def wcet_to_int():
    return WCET_TO_INT


_pack_bus(globals(), 'convert')   # block constants carry their bus cycles (ffp/bus.py)
