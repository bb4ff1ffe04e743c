"""FFP add and subtract: bit- and cycle-exact model of firmware/runtime/ffp/add.s.

``add_core(a, b, c)`` follows ``ffp_add`` block by block and returns
``(result, v, cycles)``; ``c`` is the clocks already spent (``ffp_sub`` is one
EORI.B in front of ``ffp_add``).  Words are int64 in 0 .. 2^32 - 1.

Block costs (68000 clocks, Motorola M68000UM section 8; Bcc.S 10 taken / 8 not,
Bcc.W 10 / 12, DBcc 12 cc true / 10 loop / 14 expired) are the named constants
below; each lists its instructions.  ``wcet_add`` combines the same constants.
"""
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

from .m68k import BCC_S_NOT, DB_EXPIRED, DB_LOOP, DB_TRUE
from .pack import HALF_ULP, M32, MANT, UNREACHABLE, range_pack, round_half, word

__all__ = ["M32", "MANT", "SUB_ENTRY", "ENTRY", "EXIT", "GT", "LT", "EQ", "EQ_LIKE",
           "EQ_UNLIKE", "EQ_ORDER_KEEP", "EQ_ORDER_SWAP", "EQ_SUB", "ORDERED", "LIKE",
           "FAR_AWAY", "LIKE_ADD", "NO_CARRY", "CARRY", "CARRY_OK", "OVERFLOW", "UNLIKE",
           "NEAR1", "FAR", "FAR_SUB", "ROUND_IN", "ROUND", "FAR1", "FAR1_OK", "FAR1_CARRY",
           "FAR_TO_NORM", "EQ_TO_NORM", "EQ_ZERO", "NORM", "NORM_E0", "NORM_GO", "NORM_STEP",
           "NORM_TEST", "NORM_UNDER", "NORM_PACK", "add_core", "add", "sub", "add_v", "sub_v",
           "cycles_add", "cycles_sub", "WCET_ADD", "worst_path_add", "WCET_SUB", "wcet_add",
           "wcet_sub"]

SUB_ENTRY = 8                   # eori.b #0x80,d1
ENTRY = 4 + 4 + 4 + 4 + 4 + 4 + 4   # move.l d2,a0; move.l d3,a1; moveq; and.b; moveq; and.b; sub.b
EXIT = 4 + 4 + 16               # move.l a0,d2; move.l a1,d3; rts
GT = 10                         # bgt.s taken
LT = 8 + 10 + 6 + 4             # bgt.s not, blt.s taken, exg, neg.b
EQ = 8 + 8 + 4 + 4              # bgt.s not, blt.s not, move.b d0,d3, eor.b d1,d3
EQ_LIKE = 8 + 4 + 8 + 4 + 8     # bmi.s not, move.b d0,d3, move.b #0x80,d0, clr.b d1, add.l
EQ_UNLIKE = 10 + 6              # bmi.s taken, cmp.l d1,d0
EQ_ORDER_KEEP = 10              # bcc.s taken
EQ_ORDER_SWAP = 8 + 6           # bcc.s not, exg
EQ_SUB = 4 + 4 + 4 + 8          # move.b d0,d3, clr.b, clr.b, sub.l
ORDERED = 4 + 4                 # move.b d0,d3, eor.b d0,d1
LIKE = 8 + 8                    # bmi.s not, cmp.b #25
FAR_AWAY = 10 + EXIT            # bhi.s taken to .Lexit
LIKE_ADD = 8 + 8 + 4 + 8 + 8    # bhi.s not, move.b #0x80, clr.b, lsr.l (8 + 2d), add.l
NO_CARRY = 8 + 4 + EXIT         # bcs.s not, move.b d3,d0
CARRY = 10 + 10 + 4 + 8 + 4 + 4 + 4   # bcs.s taken, roxr.l, moveq, add.l, addq.b, moveq, and.b
CARRY_OK = 8 + 4 + EXIT         # beq.s not, move.b
OVERFLOW = 10 + 4 + 4 + 4 + 4 + 4 + 20 + 16   # beq.s taken, not.b, moveq, move.b, 2 moves, ori, rts
UNLIKE = 10 + 4                 # bmi.s taken, subq.b #1
NEAR1 = 10 + 4 + 4 + 10 + 8     # beq.s taken, clr.b, clr.b, lsr.l #1, sub.l
FAR = 8 + 8                     # beq.s not, cmp.b #24
FAR_SUB = 8 + 4 + 4 + 6 + 10 + 8 + 8  # bhi.s not, clr.b x2, neg.l, roxr.l, asr.l (+2(d-1)), add.l
ROUND_IN = 10                   # bmi/bpl/bmi branch into .Lround (taken)
ROUND = 16 + 4 + EXIT           # add.l #0x80, move.b
FAR1 = 10 + 8 + 16              # bpl.s taken, add.l d0,d0, add.l #0x80
FAR1_OK = 8 + 4 + 4 + EXIT      # bcs.s not, subq.b, move.b
FAR1_CARRY = 10 + 10 + 4 + EXIT  # bcs.s taken, roxr.l, move.b
FAR_TO_NORM = 8                 # bmi.s not (near1): fall into .Lnorm
EQ_TO_NORM = 8 + 10             # bmi.s not, bne.w taken
EQ_ZERO = 8 + 12 + 4 + EXIT     # bmi.s not, bne.w not, moveq
NORM = 4 + 4 + 4                # moveq, and.b, subq.w
NORM_E0 = 10 + 4 + EXIT         # bmi.s taken to .Lzero, moveq
NORM_GO = 8                     # bmi.s not
NORM_STEP = 8                   # add.l d0,d0 (then DBMI 12 / 10 / 14)
NORM_TEST = 4                   # tst.w d2
NORM_UNDER = 10 + 4 + EXIT      # bmi.s taken, moveq
NORM_PACK = 8 + 8 + 4 + 4 + EXIT  # bmi.s not, and.b, or.b, move.b


@njit(cache=True)
def _round(r, low, c):
    """.Lround: r >= 2^31 with its guard at bit 7 (no carry possible)."""
    return word(r + HALF_ULP, low), 0, c + ROUND


@njit(cache=True)
def _carry(s, low, c):
    """.Lcarry: s = a + half an ulp + b' reached 2^32; renormalise by one bit (the half
    ulp moves from bit 7 to bit 6: 64 more) and raise the exponent, which may overflow."""
    return range_pack((s >> 1) + 64, low & 0x80, (low & 0x7F) + 1, c + CARRY, CARRY_OK,
                      UNREACHABLE, OVERFLOW)


@njit(cache=True)
def _norm(r, low, c):
    """.Lnorm: exact 0 < r < 2^31, shifted left by a DBMI loop that counts the exponent."""
    c += NORM
    e = low & 0x7F
    if e == 0:
        return 0, 0, c + NORM_E0
    c += NORM_GO
    cnt = e - 1
    while True:
        r = (r << 1) & M32
        c += NORM_STEP
        if r & 0x80000000:
            c += DB_TRUE
            break
        if cnt == 0:
            c += DB_EXPIRED
            cnt = -1
            break
        c += DB_LOOP
        cnt -= 1
    # an expired count (-1) is the underflow; the count never exceeds the exponent
    return range_pack(r, low & 0x80, cnt, c + NORM_TEST, NORM_PACK, NORM_UNDER, UNREACHABLE)


@njit(cache=True)
def _ordered(a, b, d, c):
    """.Lorder: |a| > |b|, d = ea - eb >= 1."""
    c += ORDERED
    low = a & 0xFF
    if (a ^ b) & 0x80:
        c += UNLIKE
        if d == 1:
            c += NEAR1
            r = (a & MANT) - ((b & MANT) >> 1)
            if r & 0x80000000:
                return _round(r, low, c + ROUND_IN)
            return _norm(r, low, c + FAR_TO_NORM)
        c += FAR
        if d > 25:
            return a, 0, c + FAR_AWAY
        c += FAR_SUB + 2 * (d - 1)
        bm = b & MANT
        r = (a & MANT) - ((bm + (1 << d) - 1) >> d)     # a - ceil(b / 2^d)
        if r & 0x80000000:
            return _round(r, low, c + BCC_S_NOT)                # bpl.s not taken
        # one bit of normalisation (2r, exponent - 1), then the round, whose carry undoes it
        m, low, c = round_half(2 * r, low - 1, c + FAR1, FAR1_OK, FAR1_CARRY)
        return word(m, low), 0, c
    c += LIKE
    if d > 25:
        return a, 0, c + FAR_AWAY
    c += LIKE_ADD + 2 * d
    s = (a & MANT) + HALF_ULP + ((b & MANT) >> d)
    if s > M32:
        return _carry(s, low, c)
    return word(s, low), 0, c + NO_CARRY


@njit(cache=True)
def add_core(a, b, c):
    """ffp_add on words a, b after ``c`` clocks: (a + b, V, clocks through RTS)."""
    c += ENTRY
    d = (a & 0x7F) - (b & 0x7F)
    if d > 0:
        return _ordered(a, b, d, c + GT)
    if d < 0:
        return _ordered(b, a, -d, c + LT)
    c += EQ
    if (a ^ b) & 0x80:
        c += EQ_UNLIKE
        if a >= b:
            c += EQ_ORDER_KEEP
        else:
            c += EQ_ORDER_SWAP
            a, b = b, a
        low = a & 0xFF
        c += EQ_SUB
        r = (a & MANT) - (b & MANT)
        if r & 0x80000000:
            return _round(r, low, c + ROUND_IN)
        if r != 0:
            return _norm(r, low, c + EQ_TO_NORM)
        return 0, 0, c + EQ_ZERO
    c += EQ_LIKE
    low = a & 0xFF
    s = (a & MANT) + HALF_ULP + (b & MANT)
    if s > M32:
        return _carry(s, low, c)
    return word(s, low), 0, c + NO_CARRY


@njit(cache=True)
def add(a, b):
    """a + b (FFP, round to nearest, halfway away from zero)."""
    return add_core(a, b, 0)[0]


@njit(cache=True)
def sub(a, b):
    """a - b."""
    return add_core(a, b ^ 0x80, SUB_ENTRY)[0]


@njit(cache=True)
def add_v(a, b):
    """V flag of ffp_add (1 on overflow)."""
    return add_core(a, b, 0)[1]


@njit(cache=True)
def sub_v(a, b):
    return add_core(a, b ^ 0x80, SUB_ENTRY)[1]


@njit(cache=True)
def cycles_add(a, b):
    """Clocks of ffp_add(a, b), first instruction through RTS."""
    return (add_core(a, b, 0)[2]) & CLOCK_MASK


@njit(cache=True)
def cycles_sub(a, b):
    return (add_core(a, b ^ 0x80, SUB_ENTRY)[2]) & CLOCK_MASK


def worst_path_add(pick=max):
    """Longest path of ffp_add, from the block costs and loop bounds; ``pick`` chooses
    among alternatives (``max``: by clocks; ffp/worst.py: by clocks + N x bus cycles).

    Candidates: a like-sign sum with d = 25 that carries (LSR by 25) and overflows;
    the far unlike path with d = 25; and the near-unlike normalisation, at most 24
    loop steps (d = 1: r >= 2^7, so k <= 24; d = 0 reaches it only with k <= 23).
    The loop's exit pairs DBMI's expiry with the pack, which no operand does (2 clocks
    over the longest path taken; ffp/worst.py).
    """
    order = pick(GT, LT)
    like = ENTRY + order + ORDERED + LIKE + LIKE_ADD + 2 * 25 + CARRY + pick(OVERFLOW, CARRY_OK)
    like_eq = ENTRY + EQ + EQ_LIKE + CARRY + pick(OVERFLOW, CARRY_OK)
    far = ENTRY + order + ORDERED + UNLIKE + FAR + FAR_SUB + 2 * 24 + FAR1 \
        + pick(FAR1_OK, FAR1_CARRY)
    k = 24
    loop = k * NORM_STEP + (k - 1) * DB_LOOP + pick(DB_TRUE, DB_EXPIRED)
    near1 = ENTRY + order + ORDERED + UNLIKE + NEAR1 + FAR_TO_NORM + NORM + NORM_GO + loop \
        + NORM_TEST + pick(NORM_PACK, NORM_UNDER)
    near0 = ENTRY + EQ + EQ_UNLIKE + pick(EQ_ORDER_SWAP, EQ_ORDER_KEEP) + EQ_SUB + EQ_TO_NORM \
        + NORM + NORM_GO + (23 * NORM_STEP + 22 * DB_LOOP + DB_EXPIRED) + NORM_TEST \
        + pick(NORM_PACK, NORM_UNDER)
    return pick(like, like_eq, far, near1, near0)


WCET_ADD = worst_path_add()
WCET_SUB = SUB_ENTRY + WCET_ADD


@njit(cache=True)
def wcet_add():
    """Worst-case clocks of ffp_add over all operands (derived from the block costs)."""
    return WCET_ADD


@njit(cache=True)
def wcet_sub():
    return WCET_SUB


_pack_bus(globals(), 'addsub')   # block constants carry their bus cycles (ffp/bus.py)
