"""FFP multiply: bit- and cycle-exact model of firmware/runtime/ffp/mul.s.

``mul_core(a, b)`` returns ``(result, v, cycles)``.  The four MULU.W are timed by
their source words (38 + 2 * ones): mlb' (twice), mla' and mhb.
"""
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

from .m68k import MULU_MAX, mulu
from .pack import M32, range_pack, round_half

__all__ = ["M32", "HEAD", "PRODUCTS", "NORMALISED", "SHIFTED", "ZERO", "ROUND", "NO_RCARRY",
           "RCARRY", "PACK", "RANGE", "UNDER", "OVER", "mul_core", "mul", "mul_v", "cycles_mul",
           "WCET_MUL", "worst_path_mul", "wcet_mul"]

HEAD = 4 + 4 + 12 + 4 + 4 + 4 + 8 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4
#      move.l d2,a0; move.l d3,a1; move.l d4,-(sp); move.b; eor.b; swap; move.w #-64;
#      moveq; and.b; add.w; moveq; and.b; add.w; clr.b d0; clr.b d1
PRODUCTS = 4 + 4 + 4 + 4 + 8 + 4 + 4 + 4 + 8 + 4 + 4 + 4 + 4 + 8
#      move.w; swap d1; move.w; swap d2; add.l; swap d0; move.w; swap d1; add.l d3,d0;
#      moveq; clr.w; addx.w; swap; add.l d2,d0     (+ the four MULU)
NORMALISED = 10                 # bmi.s taken
SHIFTED = 8 + 8 + 8 + 4         # bmi.s not, add.l d0,d0, bpl.s not, subq.w
ZERO = 8 + 8 + 10 + 4 + 12 + 4 + 4 + 16   # bmi.s not, add.l, bpl.s taken, moveq, restore, rts
ROUND = 16                      # add.l #0x80
NO_RCARRY = 8                   # bcs.s not
RCARRY = 10 + 10 + 4 + 10       # bcs.s taken, roxr.l, addq.w, bra.s
PACK = 8 + 8 + 4 + 4 + 8 + 4 + 12 + 4 + 4 + 16
#      cmp.w #127; bhi.s not; move.b; swap; and.b; or.b; move.l (sp)+,d4; 2 moves; rts
RANGE = 8 + 10 + 4              # cmp.w, bhi.s taken, tst.w
UNDER = 10 + 4 + 12 + 4 + 4 + 16   # bmi.s taken, .Lzero
OVER = 8 + 4 + 4 + 8 + 4 + 12 + 4 + 4 + 20 + 16
#      bmi.s not, moveq, swap, or.b, and.b, restore, ori, rts


@njit(cache=True)
def mul_core(a, b):
    """ffp_mul on words a, b: (a * b, V, clocks through RTS)."""
    c = HEAD + PRODUCTS
    sign = (a ^ b) & 0x80
    e = (a & 0x7F) + (b & 0x7F) - 64
    ha, la = a >> 16, a & 0xFF00      # mha, mla' = mla * 2^8
    hb, lb = b >> 16, b & 0xFF00
    c += mulu(lb) + mulu(la) + mulu(hb) + mulu(lb)
    mid = ha * lb + hb * la + ((la * lb) >> 16)          # < 2^33
    r = ha * hb + (mid >> 16)                            # floor(P / 2^16)
    if r & 0x80000000:
        c += NORMALISED
    else:
        r = (r << 1) & M32
        if not r & 0x80000000:
            return 0, 0, c + ZERO
        c += SHIFTED
        e -= 1
    r, e, c = round_half(r, e, c + ROUND, NO_RCARRY, RCARRY)
    return range_pack(r, sign, e, c, PACK, RANGE + UNDER, RANGE + OVER)


@njit(cache=True)
def mul(a, b):
    """a * b, correctly rounded (to nearest, halfway away from zero)."""
    return mul_core(a, b)[0]


@njit(cache=True)
def mul_v(a, b):
    return mul_core(a, b)[1]


@njit(cache=True)
def cycles_mul(a, b):
    return (mul_core(a, b)[2]) & CLOCK_MASK


def worst_path_mul(pick=max):
    """Longest path: every MULU at its bound for its source (mlb', mla' have at most 8
    ones; mhb 16), one bit of normalisation, the rounding carry, then overflow; ``pick``
    chooses among alternatives (``max``: by clocks; ffp/worst.py: clocks + N x bus)."""
    return HEAD + PRODUCTS + 3 * (38 + 2 * 8) + MULU_MAX + pick(SHIFTED, NORMALISED) + ROUND \
        + pick(RCARRY, NO_RCARRY) + pick(PACK, RANGE + UNDER, RANGE + OVER)


WCET_MUL = worst_path_mul()


@njit(cache=True)
def wcet_mul():
    return WCET_MUL


_pack_bus(globals(), 'multiply')   # block constants carry their bus cycles (ffp/bus.py)
