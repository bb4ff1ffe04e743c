"""FFP compare, negate, absolute value: models of firmware/runtime/ffp/cmp.s and sign.s.

``cmp_core`` returns ``(result, cycles)`` with result -1, 0, 1 (ffp_cmp also sets
the CCR from it: N for a < b, Z for a = b).
"""
from numba import njit

from .bus import CLOCK_MASK, pack as _pack_bus

__all__ = ["RET", "BYTE_BELOW", "BYTE_ABOVE", "MANT_BELOW", "MANT_EQUAL", "MANT_ABOVE",
           "ABOVE_GT", "ABOVE_LT", "BELOW_GT", "BELOW_LT", "cmp_core", "cmp", "cycles_cmp",
           "WCET_CMP", "wcet_cmp", "worst_path_cmp", "NEG_ZERO", "NEG_NONZERO", "ABS", "neg",
           "abs_", "cost_neg", "cost_abs", "cycles_neg", "cycles_abs", "wcet_neg",
           "worst_path_neg", "wcet_abs", "worst_path_abs"]

RET = 4 + 16                    # moveq, rts
BYTE_BELOW = 4 + 10             # cmp.b, blt.s taken
BYTE_ABOVE = 4 + 8 + 10         # cmp.b, blt.s not, bgt.s taken
MANT_BELOW = 4 + 8 + 8 + 6 + 10      # cmp.b, blt/bgt not, cmp.l, bcs.s taken
MANT_EQUAL = 4 + 8 + 8 + 6 + 8 + 10  # ..., bcs.s not, beq.s taken
MANT_ABOVE = 4 + 8 + 8 + 6 + 8 + 8   # ..., bcs.s not, beq.s not (fall into .Labove)
ABOVE_GT = 4 + 8                # tst.b d0, bmi.s not
ABOVE_LT = 4 + 10               # tst.b d0, bmi.s taken
BELOW_GT = 4 + 10               # tst.b d1, bmi.s taken
BELOW_LT = 4 + 8                # tst.b d1, bmi.s not


@njit(cache=True)
def _signed_byte(x):
    x &= 0xFF
    return x - 256 if x & 0x80 else x


@njit(cache=True)
def cmp_core(a, b):
    """ffp_cmp: (-1 | 0 | 1, clocks)."""
    sa, sb = _signed_byte(a), _signed_byte(b)
    if sa < sb:
        c = BYTE_BELOW
        below = True
    elif sa > sb:
        c = BYTE_ABOVE
        below = False
    elif a < b:
        c = MANT_BELOW
        below = True
    elif a == b:
        return 0, MANT_EQUAL + RET
    else:
        c = MANT_ABOVE
        below = False
    if below:
        if b & 0x80:
            return 1, c + BELOW_GT + RET
        return -1, c + BELOW_LT + RET
    if a & 0x80:
        return -1, c + ABOVE_LT + RET
    return 1, c + ABOVE_GT + RET


@njit(cache=True)
def cmp(a, b):
    """-1 if a < b, 0 if a = b, 1 if a > b (a total order on valid FFP words)."""
    return cmp_core(a, b)[0]


@njit(cache=True)
def cycles_cmp(a, b):
    return (cmp_core(a, b)[1]) & CLOCK_MASK


def worst_path_cmp(pick=max):
    """Longest path of ffp_cmp; ``pick`` chooses among alternatives (``max``: by clocks;
    ffp/worst.py: by clocks + N x bus cycles)."""
    return pick(BYTE_BELOW + pick(BELOW_GT, BELOW_LT), BYTE_ABOVE + pick(ABOVE_GT, ABOVE_LT),
                MANT_BELOW + pick(BELOW_GT, BELOW_LT), MANT_ABOVE + pick(ABOVE_GT, ABOVE_LT),
                MANT_EQUAL) + RET


WCET_CMP = worst_path_cmp()


@njit(cache=True)
def wcet_cmp():
    return WCET_CMP


NEG_ZERO = 4 + 10 + 16          # tst.l, beq.s taken, rts
NEG_NONZERO = 4 + 8 + 8 + 16    # tst.l, beq.s not, eori.b, rts
ABS = 8 + 16                    # andi.b #0x7f, rts


@njit(cache=True)
def neg(a):
    """-a; zero stays +0."""
    return a ^ 0x80 if a != 0 else 0


@njit(cache=True)
def abs_(a):
    """|a| (sign bit cleared)."""
    return a & 0xFFFFFF7F


@njit(cache=True)
def cost_neg(a):
    """ffp_neg's clocks and bus cycles, packed (emulator.formats.ffp.bus)."""
    return NEG_NONZERO if a != 0 else NEG_ZERO


@njit(cache=True)
def cost_abs(a):
    return ABS


@njit(cache=True)
def cycles_neg(a):
    return cost_neg(a) & CLOCK_MASK


@njit(cache=True)
def cycles_abs(a):
    return cost_abs(a) & CLOCK_MASK


def worst_path_neg(pick=max):
    return pick(NEG_NONZERO, NEG_ZERO)


def worst_path_abs(pick=max):
    return ABS


@njit(cache=True)
def wcet_neg():
    return NEG_NONZERO & CLOCK_MASK


@njit(cache=True)
def wcet_abs():
    return ABS & CLOCK_MASK


_pack_bus(globals(), 'compare')   # block constants carry their bus cycles (ffp/bus.py)
