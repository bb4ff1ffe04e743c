"""FFP divide: bit- and cycle-exact model of firmware/runtime/ffp/div.s.

``div_core(a, b)`` returns ``(result, v, cycles)``.  The two DIVU.W are timed by
Cwik's rule on their actual dividend and divisor, the MULU.W by the ones of vl,
and the correction loops (at most two turns each, Knuth's theorem B) by their count.
"""
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

from .codec import LARGEST
from .m68k import BCC_S_NOT, BCC_S_TAKEN, DIVU_MAX, MOVEQ, divu, mulu
from .pack import HALF_ULP, M32, range_pack

__all__ = ["M32", "HEAD", "TEST_B", "TEST_A", "SETUP", "SMALLER", "LARGER", "HALVE", "STEP1",
           "NO_FIX", "FIX_TURN", "FIX_LAST", "FIX_ENTER", "STEP2", "OVF2", "QUOT", "PACK",
           "RANGE", "UNDER", "BIG", "OVER", "ZERO_A", "DIV0", "DIV0_A", "DIV0_Z", "div_core",
           "div", "div_v", "cycles_div", "WCET_DIV", "worst_path_div", "wcet_div"]

HEAD = 4 + 4 + 12 + 4 + 4 + 4 + 8 + 4 + 4 + 4 + 4 + 4 + 4
#      move.l d2,a0; move.l d3,a1; move.l d4,-(sp); move.b; eor.b; swap; move.w #64;
#      moveq; and.b; add.w; moveq; and.b; sub.w
TEST_B = 4                      # tst.l d1 (then beq.w: 10 taken / 12 not)
TEST_A = 4                      # tst.l d0
SETUP = 12 + 12 + 4 + 4 + 6     # beq.w not (b), beq.w not (a), clr.b, clr.b, cmp.l
SMALLER = 10                    # bcs.s taken (ma < mb)
LARGER = 8 + 10 + 4             # bcs.s not, lsr.l #1, addq.w
HALVE = 10                      # lsr.l #1
STEP1 = 4 + 4 + 4 + 4 + 4 + 4 + 8
#      swap d1; move.l; (divu); swap d1; move.w; (mulu); move.w; clr.w; sub.l
NO_FIX = 10                     # bcc.s taken
FIX_TURN = 4 + 8 + 10           # subq.w, add.l, bcc.s taken (still negative: again)
FIX_LAST = 4 + 8 + 8            # subq.w, add.l, bcc.s not (the carry: done)
FIX_ENTER = 8                   # bcc.s not taken into the loop
STEP2 = 4 + 4 + 8 + 4 + 4 + 4 + 4 + 4 + 8
#      swap d1; move.l; (divu); bvs.s not; swap d1; swap d0; move.w; move.w; (mulu);
#      clr.w; sub.l
OVF2 = 4 + 4 + 10 + 10 + 4 + 4 + 8 + 4 + 8 + 4 + 6
#      swap d1; move.l; (divu 10); bvs.s taken; swap d1; swap d0; move.w #-1; move.l;
#      sub.l; swap; cmp.l   (then bcc.s 10 -> .Lquot, or 8 + subq.w 4 + bra.s 10)
QUOT = 8 + 16                   # add.l d0,d0; add.l #0x80
PACK = 8 + 8 + 4 + 4 + 8 + 4 + 12 + 4 + 4 + 16
RANGE = 8 + 10 + 4              # cmp.w, bhi.s taken, tst.w
UNDER = 10 + 4 + 12 + 4 + 4 + 16
BIG = 4 + 4 + 8 + 4 + 12 + 4 + 4 + 20 + 16   # moveq, swap, or.b, and.b, restore, ori, rts
OVER = 8 + BIG                  # bmi.s not, .Lbig
ZERO_A = 12 + 4 + 10 + 4 + 12 + 4 + 4 + 16   # beq.w not (b), tst.l, beq.w taken, .Lzero
DIV0 = 10 + 4                   # beq.w taken, tst.l d0
DIV0_A = 10                     # bne.s taken (a != 0) -> .Lbig
DIV0_Z = 8 + 4 + 4 + 4 + 10     # bne.s not, swap, clr.b, swap, bra.s


@njit(cache=True)
def _fix(r, q, v, c):
    """Add V back while the remainder r (33-bit signed, here an int) is negative."""
    if r >= 0:
        return q, c + NO_FIX
    c += FIX_ENTER
    while True:
        q -= 1
        r += v
        if r >= 0:
            return q, c + FIX_LAST
        c += FIX_TURN


@njit(cache=True)
def div_core(a, b):
    """ffp_div on words a, b: (a / b, V, clocks through RTS)."""
    c = HEAD + TEST_B
    sign = (a ^ b) & 0x80
    e = (a & 0x7F) - (b & 0x7F) + 64
    if b == 0:
        c += DIV0
        if a != 0:
            return LARGEST | (a & 0x80), 1, c + DIV0_A + BIG
        return LARGEST, 1, c + DIV0_Z + BIG
    if a == 0:
        return 0, 0, c + ZERO_A
    c += TEST_A + SETUP
    num = a & 0xFFFFFF00
    v = b & 0xFFFFFF00
    if num >= v:
        num >>= 2
        e += 1
        c += LARGER + HALVE
    else:
        num >>= 1
        c += SMALLER + HALVE
    vh, vl = v >> 16, v & 0xFFFF
    # first digit
    c += STEP1 + divu(num, vh) + mulu(vl)
    q = num // vh
    rem = num - q * vh
    q1, c = _fix((rem << 16) - q * vl, q, v, c)
    r1 = (num << 16) - q1 * v                     # exact remainder, 0 <= r1 < v
    # second digit
    if (r1 >> 16) >= vh:
        c += OVF2
        q0 = 0xFFFF
        if v >= ((v - r1) << 16):
            c += BCC_S_TAKEN
        else:
            c += BCC_S_NOT + MOVEQ + BCC_S_TAKEN
            q0 = 0xFFFE
    else:
        c += STEP2 + divu(r1, vh) + mulu(vl)
        q = r1 // vh
        rem = r1 - q * vh
        q0, c = _fix((rem << 16) - q * vl, q, v, c)
    r = (((q1 << 16) | q0) << 1) + HALF_ULP     # 2^31 <= r < 2^32: no rounding carry
    return range_pack(r, sign, e, c + QUOT, PACK, RANGE + UNDER, RANGE + OVER)


@njit(cache=True)
def div(a, b):
    """a / b, correctly rounded; a / 0 is the largest magnitude of a's sign (V)."""
    return div_core(a, b)[0]


@njit(cache=True)
def div_v(a, b):
    return div_core(a, b)[1]


@njit(cache=True)
def cycles_div(a, b):
    return (div_core(a, b)[2]) & CLOCK_MASK


def worst_path_div(pick=max):
    """Both DIVU at 136, both MULU (source vl, at most 8 ones) at 54, both corrections
    two turns (Knuth: q^ - q <= 2); the second step's DIVU overflow path is shorter.
    ``pick`` chooses among alternatives (``max``: by clocks; ffp/worst.py: clocks + N x bus)."""
    fix2 = FIX_ENTER + FIX_TURN + FIX_LAST
    step2 = pick(STEP2 + DIVU_MAX + 54 + fix2,
                 OVF2 + pick(BCC_S_NOT + MOVEQ + BCC_S_TAKEN, BCC_S_TAKEN))
    body = HEAD + TEST_B + TEST_A + SETUP + pick(LARGER, SMALLER) + HALVE + STEP1 + DIVU_MAX \
        + 54 + fix2 + step2 + QUOT + pick(PACK, RANGE + UNDER, RANGE + OVER)
    return pick(body, HEAD + TEST_B + DIV0 + pick(DIV0_Z, DIV0_A) + BIG,
                HEAD + TEST_B + ZERO_A)


WCET_DIV = worst_path_div()


@njit(cache=True)
def wcet_div():
    return WCET_DIV


_pack_bus(globals(), 'divide')   # block constants carry their bus cycles (ffp/bus.py)
