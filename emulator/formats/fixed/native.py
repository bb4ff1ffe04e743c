"""Fixed-point statements as a 68000 programmer writes them: word variables, MULS.W, shifts.

Each operation of the traced program becomes the code an assembly programmer of
the paper's board would write for the word lengths and fraction lengths of its
operands and result (16-bit values in word variables, 32-bit ones in longs).
:func:`shape` chooses that code once per operation and returns it twice, from one
decision: the instructions (text, the form measured in :mod:`.forms`, and the
path each one is on) and the parameters :mod:`.native_ops` computes the same
words from, so text, words and clocks cannot drift apart.

What the code does, and so what the format computes (bit for bit):

- **Two's-complement pipeline** (sums, differences, comparisons, negation, abs,
  conversions, 16 x 16 products): operands are loaded sign-extended into 32-bit
  registers (``MOVE.W`` + ``EXT.L`` for a word; a fully aligned 16-bit sum stays
  in ``ADD.W``), aligned by shifts to a common fraction (the finer operand's,
  unless that would push an operand out of its long: then the coarser one's, the
  finer one floor-shifted), combined (``ADD.L``, ``MULS.W``), rescaled to the
  result's fraction and fitted to its word.
- **Sign-magnitude pipeline** (products with a 32-bit operand, quotients): the
  magnitudes from a branch-free sign mask (``ADD.L``/``SUBX.L``), ``MULU.W``
  partial products (32 x 16: both, the product floored to 2^-16 of it; 32 x 32:
  three, the low x low product dropped, so the product's top long is short of its
  floor by at most one unit), or ``DIVU.W`` (one of the pre-shifted dividend for a
  16-bit dividend and result, whose V flag is the overflow; else a long division:
  two that cannot overflow for the dividend's integer quotient, one more for up to
  16 fraction bits of the remainder); the mask's sign applied at the end.
- **Rounding** is the code around the right shift: ``floor`` is the bare shift
  (toward -inf in two's complement, toward 0 on a magnitude), ``nearest`` adds
  half an lsb first (ties toward +inf in two's complement, away from 0 on a
  magnitude; a quotient adds half the divisor to the dividend), ``zero`` tests the
  sign and adds ``2^s - 1`` to a negative value (free on a magnitude), ``even``
  adds ``2^(s-1) - 1`` plus the bit that stays lowest (a quotient rounds as
  ``nearest``).  A left shift drops no bits.
- **Overflow**: ``wrap`` emits no check (the word keeps the low bits, as
  ``MOVE.W`` stores them); ``saturate`` emits the check only where the operands'
  word ranges (and the value's own flag, ``Scaling.saturates``) leave overflow
  possible: after ``ADD.L`` its V flag, after a right shift the test that the
  long fits the word, before a left shift the test that the value fits the
  narrower field, on a magnitude one unsigned compare; a saturated result is the
  extreme of its sign (symmetric, ``±(2^(w-1) - 1)``, on the magnitude path).
- **Division by zero**: the code tests the divisor and stores the extreme of the
  dividend's sign (0 for 0 / 0) under either overflow mode, as the exact model
  does (specialize, item 3).  A 32-bit divisor is used by its high word.
- **sin/cos**: the angle's word (a long's high word) times ``SIN_K`` by
  ``MULS.W`` gives a 16-bit binary angle (one turn 2^16), then the quarter-wave
  ROM table with a ``MULS.W`` interpolation of the bits below the index,
  floor-shifted: a 14-fraction-bit result rescaled to the output.

Register use: D0 the value, D1 the second operand, D2 shift counts, D3 D5-D7
scratch, D4 the sign mask, A0 the sine table.  Operands are the slot variables
(``in_a``, ``in_b``, results ``in_r``, ``in_s``; ``+2`` is a long's low word).

Paths: an instruction carries ``(mask, value)``: it runs when the operation's
condition bits (up to :data:`N_COND`, chosen by the kernel from the operands)
match.  A condition's meaning is per kind (:data:`CONDITIONS`).
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError

from smc68k.emulator.formats.clocks68k import changes16, ones16

from .costs import clocks, clocks_of
from .m68k import shift_long
from .specialize import EVEN, FLOOR, NEAREST, ZERO

__all__ = ["path_clocks", "worst_clocks", "shifted_word", "KINDS", "PARAMS", "N_PARAMS", "N_COND", "N_PATHS", "CONDITIONS", "SIN_K",
           "ALWAYS", "shape", "text", "interval_of", "common_fraction"]

#: Condition bits a statement may branch on; its clocks are tabulated per combination.
N_COND = 6
N_PATHS = 1 << N_COND
_COMBOS = np.arange(N_PATHS)
ALWAYS = (0, 0)

#: 2^17 / (2 pi): MULS.W of an angle's word by this, shifted, is the binary angle (2^16 a turn).
SIN_K = round(2 ** 17 / (2 * math.pi))

#: The kinds of statement (the kernel's dispatch).
KINDS = ("sum-word", "sum-long", "sum", "cmp", "negabs", "i2f", "f2i", "mul16", "mulmag",
         "div", "sincos")
(K_SUMW, K_SUML, K_SUM, K_CMP, K_NEGABS, K_I2F, K_F2I, K_MUL16, K_MULM, K_DIV,
 K_SINCOS) = range(1, len(KINDS) + 1)

#: Parameters of a statement (columns of the prepared table), the same for every kind.
PARAMS = ("kind", "op", "wa", "wb", "wo", "ka", "kb", "s", "rnd", "sat", "vcheck", "check",
          "swap", "k", "jb", "s2", "const", "long")
(P_KIND, P_OP, P_WA, P_WB, P_WO, P_KA, P_KB, P_S, P_RND, P_SAT, P_V, P_CHECK, P_SWAP, P_K,
 P_JB, P_S2, P_CONST, P_LONG) = range(len(PARAMS))
N_PARAMS = len(PARAMS)

# condition bits, by kind
C_V, C_NEG, C_SAT, C_HI, C_ABSNEG = 0, 1, 2, 3, 4          # the two's-complement pipeline
C_LT, C_GT = 0, 1                                           # cmp
C_MSAT = 0                                                  # mulmag
C_BZ, C_DV, C_DSAT, C_AZ = 0, 1, 2, 3                       # div
C_ODD_S, C_NEG_S, C_ODD_C, C_NEG_C, C_RND_S, C_RND_C = range(6)   # sincos
CONDITIONS = {
    "two's complement": ("V set (the 32-bit sum overflowed)", "negative before a zero-rounding "
                         "shift", "saturated", "saturated high", "abs of a negative value"),
    "cmp": ("a < b", "a > b"),
    "mulmag": ("saturated",),
    "div": ("divisor 0", "DIVU.W overflow (V)", "quotient saturated", "dividend 0"),
    "sincos": ("sin: odd quadrant", "sin: negative half", "cos: odd quadrant",
               "cos: negative half", "sin: negative before rounding",
               "cos: negative before rounding"),
}

#: Check kinds (P_CHECK): none, the long fits the word after the shift, the value fits
#: before a left shift.
CHECK_NONE, CHECK_AFTER, CHECK_BEFORE = 0, 1, 2
INT32 = (-(1 << 31), (1 << 31) - 1)


def _on(cond, instrs):
    return _when(instrs, 1 << cond, 1 << cond)


def _off(cond, instrs):
    return _when(instrs, 1 << cond, 0)


def _when(instrs, mask, value):
    return [(t, f, n, (m | mask, v | value), x) for t, f, n, (m, v), x in instrs]


def path_clocks(instrs, value_of) -> np.ndarray:
    """``value_of(instruction)`` summed over the instructions on each path (int64, one per
    combination of the condition bits)."""
    out = np.zeros(N_PATHS, np.int64)
    for entry in instrs:
        v = value_of(entry)
        if v:
            mask, want = entry[3]
            out[(_COMBOS & mask) == want] += v
    return out


def worst_clocks(instrs) -> int:
    """The clocks of the slowest path of ``instrs`` (the data-dependent parts left out)."""
    c = clocks()
    return int(path_clocks(instrs, lambda e: clocks_of(e, c)).max())


def _i(text, form, count=0, times=1):
    """One instruction on every path (``form`` None: a label)."""
    return (text, form, count, ALWAYS, times)


def _branch(text, cond, taken_when_set):
    """A short conditional branch on condition bit ``cond``: taken when the bit is
    ``taken_when_set``; its two timings on the two paths."""
    taken, fall = (_on, _off) if taken_when_set else (_off, _on)
    return (taken(cond, [_i(text, "bcc taken")])
            + fall(cond, [_i("", "bcc not taken")]))


def _scc(text, cond, true_when_set):
    """``Scc Dn`` (6 clocks when true, 4 when false) on condition bit ``cond``."""
    t, f = (_on, _off) if true_when_set else (_off, _on)
    return t(cond, [_i(text, "scc true")]) + f(cond, [_i("", "scc false")])


def interval_of(w):
    """The range of a signed ``w``-bit word."""
    return (-(1 << (w - 1)), (1 << (w - 1)) - 1)


def _fits(lo, hi, w):
    a, b = interval_of(w)
    return a <= lo and hi <= b


# -- shifts ---------------------------------------------------------------------------------
def _lsl(reg, k):
    """``reg`` << k (0 .. 31), the cheapest way: LSL #k up to 8, SWAP/CLR.W for 16."""
    out = []
    if k >= 32:
        return [_i(f"moveq #0,{reg}", "moveq")]
    if k >= 16:
        out = [_i(f"swap {reg}", "swap"), _i(f"clr.w {reg}", "clr.w dn")]
        k -= 16
    return out + _count_shift("lsl", k, reg)


def _asr(reg, k):
    """``reg`` >> k arithmetically (floor), k 0 .. 31; SWAP/EXT.L for 16."""
    k = min(k, 31)
    out = []
    if k >= 16:
        out = [_i(f"swap {reg}", "swap"), _i(f"ext.l {reg}", "ext.l")]
        k -= 16
    return out + _count_shift("asr", k, reg)


def _lsr(reg, k):
    """``reg`` >> k logically (a magnitude), k >= 0; CLR.W/SWAP for 16."""
    if k >= 32:
        return [_i(f"moveq #0,{reg}", "moveq")]
    out = []
    if k >= 16:
        out = [_i(f"clr.w {reg}", "clr.w dn"), _i(f"swap {reg}", "swap")]
        k -= 16
    return out + _count_shift("lsr", k, reg)


def _count_shift(op, k, reg, size="l"):
    if k == 0:
        return []
    if k <= 8:
        return [_i(f"{op}.{size} #{k},{reg}", f"shift.{size} #{k}")]
    return [_i(f"moveq #{k},d2", "moveq"), _i(f"{op}.{size} d2,{reg}", f"shift.{size} dn", k)]


def _shift(reg, k):
    """``reg`` shifted left by ``k`` (k > 0) or arithmetically right by ``-k``."""
    return _lsl(reg, k) if k > 0 else _asr(reg, -k)


def _addi(c, reg):
    """``reg`` += the constant ``c`` (> 0): ADDQ up to 8, else ADDI.L."""
    if c <= 0:
        return []
    if c <= 8:
        return [_i(f"addq.l #{c},{reg}", "addq.l")]
    return [_i(f"addi.l #{c:#x},{reg}", "addi.l #,dn")]


def _load(var, w, reg):
    """The variable ``var`` of a ``w``-bit value, sign-extended into the long ``reg``."""
    if w == 16:
        return [_i(f"move.w {var}+2,{reg}", "move.w abs,dn"), _i(f"ext.l {reg}", "ext.l")]
    return [_i(f"move.l {var},{reg}", "move.l abs,dn")]


def _store(reg, var, w):
    if w == 16:
        return [_i(f"move.w {reg},{var}+2", "move.w dn,abs")]
    return [_i(f"move.l {reg},{var}", "move.l dn,abs")]


# -- the two's-complement tail: round, shift, fit ---------------------------------------------
def _round_signed(s, rnd, neg_cond):
    """The rounding code before an arithmetic right shift by ``s`` >= 1 of D0."""
    if rnd == NEAREST:
        return _addi(1 << (s - 1), "d0")
    if rnd == ZERO:
        return ([_i("tst.l d0", "tst.l dn")] + _branch("bpl.s 1f", neg_cond, False)
                + _on(neg_cond, _addi((1 << s) - 1, "d0")) + [_i("1:", None)])
    if rnd == EVEN:
        return _even(s)
    return []


def _even(s):
    """D0 += 2^(s-1) - 1 + bit s of D0 (ties to even on the shift that follows)."""
    return ([_i("move.l d0,d3", "move.l dn,dn")] + _lsr("d3", s)
            + [_i("moveq #1,d1", "moveq"), _i("and.l d1,d3", "and.l dn,dn"),
               _i("add.l d3,d0", "add.l dn,dn")] + _addi((1 << (s - 1)) - 1, "d0"))


def _round_interval(lo, hi, s, rnd):
    """The range after rounding and shifting right by ``s`` (the exact bounds of the code)."""
    add = {FLOOR: (0, 0), NEAREST: (1 << (s - 1), 1 << (s - 1)), ZERO: (0, (1 << s) - 1),
           EVEN: ((1 << (s - 1)) - 1, 1 << (s - 1))}[rnd]
    return (lo + add[0]) >> s, (hi + add[1]) >> s


def _saturate(wo, hi_cond, true_when_pos=True):
    """D0 = the extreme of D0's sign (N from the instruction before): Scc, EXT, flip the top."""
    out = _scc("spl d0" if true_when_pos else "smi d0", hi_cond, True)
    out += [_i("ext.w d0", "ext.w")]
    if wo == 16:
        return out + [_i("eori.w #0x8000,d0", "eori.w #,dn")]
    return out + [_i("ext.l d0", "ext.l"), _i("bchg #31,d0", "bchg #,dn")]


def _check_fits(k):
    """Branch to ``9f`` when the long D0 fits ``k`` signed bits (condition SAT off)."""
    if k == 16:
        test = [_i("move.w d0,d1", "move.w dn,dn"), _i("ext.l d1", "ext.l"),
                _i("cmp.l d0,d1", "cmp.l dn,dn")]
        return test + _branch("beq.s 9f", C_SAT, False)
    test = [_i("move.l d0,d1", "move.l dn,dn")] + _asr("d1", k - 1) + [
        _i("addq.l #1,d1", "addq.l"), _i("moveq #1,d3", "moveq"),
        _i("cmp.l d3,d1", "cmp.l dn,dn")]
    return test + _branch("bls.s 9f", C_SAT, False)


def _tail(lo, hi, s, wo, rnd, sat):
    """Rescale D0 (range ``lo .. hi``) by ``s`` (right > 0, left < 0) and fit it into a
    ``wo``-bit word: ``(instructions, check kind, the shift done)`` (a shift beyond the
    long is done as 31 bits: the code and the kernel both use the returned one)."""
    out, check = [], CHECK_NONE
    if s > 0:
        s = min(s, 31)
        rounding = _round_signed(s, rnd, C_NEG)
        if hi + (1 << (s - 1)) > INT32[1] and rnd in (NEAREST, EVEN):
            lo, hi = INT32[0] >> s, INT32[1] >> s       # the rounding add may wrap the long
        else:
            lo, hi = _round_interval(lo, hi, s, rnd)
        needs = sat and not _fits(lo, hi, wo)
        check = CHECK_AFTER if needs else CHECK_NONE
        shifted = _asr("d0", s)
        if needs:
            shifted += (_check_fits(wo) + _on(C_SAT, [_i("tst.l d0", "tst.l dn")])
                        + _on(C_SAT, _saturate(wo, C_HI)) + [_i("9:", None)])
        if wo == 16:                     # or the word in the high half: ASL (V) and SWAP
            high = _high_word(s, needs)
            if worst_clocks(high) < worst_clocks(shifted):
                shifted = high
        out += rounding + shifted
    else:
        n = min(-s, 31)
        if sat and n == 0 and not _fits(lo, hi, wo):     # no shift to skip
            check = CHECK_AFTER
            out += (_check_fits(wo) + _on(C_SAT, [_i("tst.l d0", "tst.l dn")] + _saturate(wo, C_HI))
                    + [_i("9:", None)])
        elif sat and not _fits(lo << n, hi << n, wo):
            check = CHECK_BEFORE
            out += (_check_fits(max(wo - n, 1))
                    + _on(C_SAT, [_i("tst.l d0", "tst.l dn")] + _saturate(wo, C_HI)
                          + [_i("bra.s 8f", "bra")]) + [_i("9:", None)])
        out += _off(C_SAT, _lsl("d0", n)) + [_i("8:", None)]
    return out, check, (s if s > 0 else -n)


def _high_word(s, needs):
    """D0 >> s into the low word by shifting the result into the high word (``ASL`` by
    16 - s, whose V says the result does not fit the word) and ``SWAP``; from s = 16 on the
    high word fits and is shifted down within the word."""
    if s >= 16:
        return [_i("swap d0", "swap")] + _count_shift("asr", s - 16, "d0", "w")
    n = 16 - s
    out = [_i("move.l d0,d1", "move.l dn,dn")] if needs else []
    out += _count_shift("asl", n, "d0")
    if not needs:
        return out + [_i("swap d0", "swap")]
    return (out + _branch("bvc.s 1f", C_SAT, False)
            + _on(C_SAT, [_i("tst.l d1", "tst.l dn")] + _saturate(16, C_HI)
                  + [_i("bra.s 9f", "bra")])
            + [_i("1:", None)] + _off(C_SAT, [_i("swap d0", "swap")]) + [_i("9:", None)])


# -- operations ----------------------------------------------------------------------------------
def common_fraction(fa, wa, fb, wb):
    """The common fraction of two operands: the finer one's unless an operand would leave its
    long, and each operand's shift to it (a sum is computed there, in 32 bits)."""
    g = min(max(fa, fb), fa + 32 - wa, fb + 32 - wb)
    return g, g - fa, g - fb


def shifted_word(x, k):
    """A constant word ``x`` aligned by ``k`` as the code would (left wraps the long, right
    floors): the assembler's immediate."""
    return int(shift_long(x, k))


def _imm_long(x, reg):
    """``reg`` = the constant ``x`` (MOVEQ when it fits a signed byte)."""
    if -128 <= x <= 127:
        return [_i(f"moveq #{x},{reg}", "moveq")]
    return [_i(f"move.l #{x & 0xFFFFFFFF:#x},{reg}", "move.l #,dn")]


def _add_imm(mnem, x, reg):
    """``reg`` +/-= the constant ``x`` (ADDQ/SUBQ for 1..8; V as ADD.L sets it)."""
    if 1 <= x <= 8:
        return [_i(f"{mnem}q.l #{x},{reg}", "addq.l" if mnem == "add" else "subq.l")]
    return [_i(f"{mnem}i.l #{x & 0xFFFFFFFF:#x},{reg}", f"{mnem}i.l #,dn")]


def _operand(var, w, f, g, const, reg):
    """An operand aligned from fraction ``f`` to ``g`` in ``reg``: its code and range (a
    constant ``const`` is aligned by the assembler)."""
    if const is not None:
        x = shifted_word(const, g - f)
        return _imm_long(x, reg), (x, x)
    return _load(var, w, reg) + _shift(reg, g - f), _shifted_interval(w, g - f)


def _shifted_interval(w, k):
    lo, hi = interval_of(w)
    return (lo << k, hi << k) if k >= 0 else (lo >> -k, hi >> -k)


def _sum(op, wa, fa, wb, fb, wo, fo, rnd, sat, ca, cb):
    mnem = "add" if op == O.ADD else "sub"
    p = _params(K_SUM, op, wa, wb, wo, rnd, sat)
    if op == O.ADD and ca is not None and cb is None:     # the constant as the source
        wa, fa, wb, fb, ca, cb = wb, fb, wa, fa, cb, ca
        p[P_SWAP] = 1
    x, y = ("in_b", "in_a") if p[P_SWAP] else ("in_a", "in_b")
    if wa == wb == wo and fa == fb == fo and ca is None:
        size = "w" if wo == 16 else "l"
        p[P_KIND] = K_SUMW if wo == 16 else K_SUML
        low = "+2" if wo == 16 else ""
        src = ([_i(f"{mnem}i.{size} #{cb & ((1 << wo) - 1):#x},d0", f"{mnem}i.{size} #,dn")]
               if cb is not None else [_i(f"{mnem}.{size} {y}{low},d0", f"{mnem}.{size} abs,dn")])
        out = [_i(f"move.{size} {x}{low},d0", f"move.{size} abs,dn")] + src
        if sat and not (cb is not None and _fits(*_sum_range(op, interval_of(wo), (cb, cb)), wo)):
            # V: the true sum has the sign opposite to the wrapped one's
            out += (_branch("bvc.s 9f", C_V, False)
                    + _on(C_V, _saturate(wo, C_HI, true_when_pos=False)) + [_i("9:", None)])
        return out + _store("d0", "in_r", wo), p
    g, ka, kb = common_fraction(fa, wa, fb, wb)
    p[P_KA], p[P_KB] = ka, kb
    out, ra = _operand(x, wa, fa, g, ca, "d0")
    if cb is not None:
        xb = shifted_word(cb, kb)
        out += _add_imm(mnem, xb, "d0")
        rb = (xb, xb)
    else:
        load, rb = _operand(y, wb, fb, g, None, "d1")
        out += load + [_i(f"{mnem}.l d1,d0", f"{mnem}.l dn,dn")]
    lo, hi = _sum_range(op, ra, rb)
    if not _fits(lo, hi, 32):
        lo, hi = INT32
        if sat:                  # the 32-bit sum overflowed: the extreme, without the rescale
            p[P_V] = 1
            out += (_branch("bvc.s 1f", C_V, False)
                    + _on(C_V, [_i("not.l d0", "not.l dn")] + _saturate(wo, C_HI)
                          + [_i("bra.w 7f", "bra.w")]) + [_i("1:", None)])   # over the tail
    tail, p[P_CHECK], p[P_S] = _tail(lo, hi, g - fo, wo, rnd, sat)
    if p[P_V]:
        tail = _off(C_V, tail)
    return out + tail + [_i("7:", None)] + _store("d0", "in_r", wo), p


def _sum_range(op, ra, rb):
    return (ra[0] + rb[0], ra[1] + rb[1]) if op == O.ADD else (ra[0] - rb[1], ra[1] - rb[0])


def _cmp(wa, fa, wb, fb, ca, cb):
    p = _params(K_CMP, O.CMP, wa, wb, 32, FLOOR, False)
    g, p[P_KA], p[P_KB] = common_fraction(fa, wa, fb, wb)
    out, _ = _operand("in_a", wa, fa, g, ca, "d0")
    if cb is not None:
        out += [_i(f"cmpi.l #{shifted_word(cb, p[P_KB]) & 0xFFFFFFFF:#x},d0", "cmp.l #,dn")]
    else:
        out += _operand("in_b", wb, fb, g, None, "d1")[0] + [_i("cmp.l d1,d0", "cmp.l dn,dn")]
    out += (_scc("slt d2", C_LT, True) + _scc("sgt d3", C_GT, True)
            + [_i("sub.b d3,d2", "sub.b dn,dn"), _i("ext.w d2", "ext.w"), _i("ext.l d2", "ext.l"),
               _i("move.l d2,in_r", "move.l dn,abs")])
    return out, p


def _negabs(op, wa, fa, wo, fo, rnd, sat):
    p = _params(K_NEGABS, op, wa, 16, wo, rnd, sat)
    out = _load("in_a", wa, "d0")
    lo, hi = interval_of(wa)
    if op == O.NEG:
        out += [_i("neg.l d0", "neg.l dn")]
    else:                        # MOVE/EXT set N: negate a negative value
        out += (_branch("bpl.s 1f", C_ABSNEG, False) + _on(C_ABSNEG, [_i("neg.l d0", "neg.l dn")])
                + [_i("1:", None)])
    lo, hi = (-hi, -lo) if op == O.NEG else (0, -lo)
    if not _fits(lo, hi, 32):    # -(-2^31): V, and NOT gives the largest long
        lo, hi = INT32
        if sat:
            p[P_V] = 1
            out += (_branch("bvc.s 1f", C_V, False) + _on(C_V, [_i("not.l d0", "not.l dn")])
                    + [_i("1:", None)])
    tail, p[P_CHECK], p[P_S] = _tail(lo, hi, fa - fo, wo, rnd, sat)
    return out + tail + _store("d0", "in_r", wo), p


def _i2f(fo, wo, rnd, sat):
    p = _params(K_I2F, O.I2F, 32, 16, wo, rnd, sat)
    tail, p[P_CHECK], p[P_S] = _tail(*INT32, -fo, wo, rnd, sat)
    return [_i("move.l in_a,d0", "move.l abs,dn")] + tail + _store("d0", "in_r", wo), p


def _f2i(wa, fa):
    """Toward zero, saturated to int32 (emulator.ops F2I), whatever the format's modes."""
    p = _params(K_F2I, O.F2I, wa, 16, 32, ZERO, True)
    tail, p[P_CHECK], p[P_S] = _tail(*interval_of(wa), fa, 32, ZERO, True)
    return _load("in_a", wa, "d0") + tail + [_i("move.l d0,in_r", "move.l dn,abs")], p


def _mul16(fa, fb, wo, fo, rnd, sat, ca, cb):
    p = _params(K_MUL16, O.MUL, 16, 16, wo, rnd, sat)
    if cb is None and ca is not None:       # the constant as MULS.W's source
        ca, cb = cb, ca
        x = "in_b"
    else:
        x = "in_a"
    out = [_i(f"move.w {x}+2,d0", "move.w abs,dn")]
    if cb is not None:
        p[P_CONST] = 1
        out += [_i(f"muls.w #{cb & 0xFFFF:#x},d0", "muls.w #,dn"),
                _i("", "muls.w per bit change", times=changes16(cb))]
        lo, hi = sorted((cb * -(1 << 15), cb * ((1 << 15) - 1)))
    else:
        out += [_i("muls.w in_b+2,d0", "muls.w abs,dn")]
        lo, hi = -(1 << 30) + (1 << 15), 1 << 30
    tail, p[P_CHECK], p[P_S] = _tail(lo, hi, fa + fb - fo, wo, rnd, sat)
    return out + tail + _store("d0", "in_r", wo), p


def _mask(src, mask):
    """``mask`` = -1 if ``src`` < 0 else 0, then ``src`` = |src| (no branch)."""
    return [_i(f"move.l {src},{mask}", "move.l dn,dn"), _i(f"add.l {mask},{mask}", "add.l dn,dn"),
            _i(f"subx.l {mask},{mask}", "subx.l dn,dn"), _i(f"eor.l {mask},{src}", "eor.l dn,dn"),
            _i(f"sub.l {mask},{src}", "sub.l dn,dn")]


def _signed_out(wo):
    """The sign mask D4 applied to the magnitude D0, stored."""
    return [_i("eor.l d4,d0", "eor.l dn,dn"), _i("sub.l d4,d0", "sub.l dn,dn")]


def _mag_tail(hi, s, wo, rnd, sat):
    """Rescale the magnitude D0 (0 .. ``hi``) by ``s`` and fit it (saturation symmetric):
    ``(instructions, check, the shift done)``."""
    out = []
    if s > 0:
        s = min(s, 31)
        if rnd == NEAREST:
            out += _addi(1 << (s - 1), "d0")
            hi += 1 << (s - 1)
        elif rnd == EVEN:
            out += _even(s)
            hi += 1 << (s - 1)
        out += _lsr("d0", s)
        hi >>= s
        limit, shift = (1 << (wo - 1)) - 1, []
    else:
        n = min(-s, 31)
        limit, shift = ((1 << (wo - 1)) - 1) >> n, _lsl("d0", n)
    done = s if s > 0 else -min(-s, 31)
    if not (sat and hi > limit):
        return out + shift, CHECK_NONE, done
    top = (1 << (wo - 1)) - 1
    over = [_i("bra.s 2f", "bra")] if shift else []      # over the left shift, if any
    out += ([_i(f"cmp.l #{limit:#x},d0", "cmp.l #,dn")] + _branch("bls.s 1f", C_MSAT, False)
            + _on(C_MSAT, [_i(f"move.l #{top:#x},d0", "move.l #,dn")] + over)
            + [_i("1:", None)] + _off(C_MSAT, shift) + [_i("2:", None)])
    return out, (CHECK_AFTER if s > 0 else CHECK_BEFORE), done


def _mulmag(wa, fa, wb, fb, wo, fo, rnd, sat, ca, cb):
    p = _params(K_MULM, O.MUL, wa, wb, wo, rnd, sat)
    # D0 takes the 32-bit operand x; y (MULU.W's sources) the other, or the constant
    swap = wa == 16 or (wa == wb == 32 and ca is not None and cb is None)
    (x, wx), (y, wy, cy) = (("in_b", wb), ("in_a", wa, ca)) if swap else (("in_a", wa),
                                                                           ("in_b", wb, cb))
    out = _load(x, wx, "d0") + _mask("d0", "d4")
    if cy is not None:                      # the constant's magnitude and sign by the assembler
        p[P_CONST] = 1
        m = abs(cy)
        if cy < 0:
            out += [_i("not.l d4", "not.l dn")]
        src_lo = src_hi = None
        imm_lo, imm_hi = f"#{m & 0xFFFF:#x}", f"#{m >> 16:#x}"
    else:
        out += _load(y, wy, "d1") + _mask("d1", "d5") + [_i("eor.l d5,d4", "eor.l dn,dn")]
        m = 1 << (wy - 1)
        src_lo = src_hi = "d1"

    def mulu(src_reg, imm, part, dst):
        if cy is None:
            return [_i(f"mulu.w {src_reg},{dst}", "mulu.w dn,dn")]
        return [_i(f"mulu.w {imm},{dst}", "mulu.w #,dn"),
                _i("", "mulu.w per one", times=ones16(part))]

    if wy == 16:                         # |x| . |y| / 2^16, exactly (floor)
        k = 16
        out += [_i("move.l d0,d3", "move.l dn,dn"), _i("swap d3", "swap")]
        out += mulu(src_lo, imm_lo if cy is not None else None, m & 0xFFFF, "d3")
        out += mulu(src_lo, imm_lo if cy is not None else None, m & 0xFFFF, "d0")
        out += [_i("clr.w d0", "clr.w dn"), _i("swap d0", "swap"), _i("add.l d3,d0", "add.l dn,dn")]
        hi = ((1 << 31) * m) >> 16
    else:                                # xh.yh + (xh.yl + xl.yh) / 2^16: xl.yl dropped
        k = 32
        out += [_i("move.l d0,d3", "move.l dn,dn"), _i("swap d3", "swap")]
        if cy is None:
            out += [_i("move.l d1,d6", "move.l dn,dn"), _i("swap d6", "swap")]
        out += [_i("move.w d3,d7", "move.w dn,dn")]
        out += mulu("d6", imm_hi if cy is not None else None, m >> 16, "d7")
        out += mulu(src_lo, imm_lo if cy is not None else None, m & 0xFFFF, "d3")
        out += mulu("d6", imm_hi if cy is not None else None, m >> 16, "d0")
        out += [_i("moveq #0,d6", "moveq"), _i("add.l d3,d0", "add.l dn,dn"),
                _i("addx.l d6,d6", "addx.l dn,dn"), _i("swap d6", "swap"),
                _i("clr.w d0", "clr.w dn"), _i("swap d0", "swap"), _i("add.l d6,d0", "add.l dn,dn"),
                _i("add.l d7,d0", "add.l dn,dn")]
        hi = ((1 << 15) * (m >> 16) + (((1 << 15) * (m & 0xFFFF) + (1 << 16) * (m >> 16)) >> 16)
              if cy is not None else (1 << 30) + (1 << 16))
    p[P_SWAP], p[P_K] = int(swap), k
    tail, p[P_CHECK], p[P_S] = _mag_tail(hi, fa + fb - fo - k, wo, rnd, sat)
    return out + tail + _signed_out(wo) + _store("d0", "in_r", wo), p


def _div(wa, fa, wb, fb, wo, fo, rnd, sat):
    """A quotient of magnitudes by DIVU.W: for 16-bit dividend and result one DIVU.W of the
    pre-shifted dividend (its V the overflow); else long division, the 32-bit quotient of
    the dividend (two DIVU.W that cannot overflow), then one DIVU.W of the remainder for
    the fraction the result's scaling asks (at most 16 bits of it)."""
    p = _params(K_DIV, O.DIV, wa, wb, wo, rnd, sat)
    jb = 16 if wb == 32 else 0           # a long divisor by its high word
    k = max(min(fo - fa + fb - jb, 31), -31)
    short = wa == 16 and wo == 16
    p[P_JB], p[P_K], p[P_LONG] = jb, k, int(not short)
    nearest = rnd in (NEAREST, EVEN)     # a quotient's ties-to-even rounds as nearest
    out = _load("in_a", wa, "d0") + _mask("d0", "d4") + _load("in_b", wb, "d1") + _mask("d1", "d5")
    out += [_i("eor.l d5,d4", "eor.l dn,dn")]
    if jb:
        out += [_i("clr.w d1", "clr.w dn"), _i("swap d1", "swap")]
    top = (1 << (wo - 1)) - 1
    half = [_i("moveq #0,d2", "moveq"), _i("move.w d1,d2", "move.w dn,dn"),
            _i("lsr.l #1,d2", "shift.l #1")]
    if short:
        out += _lsl("d0", k) if k > 0 else _lsr("d0", -k)
        if nearest:                      # half the divisor first: the quotient rounds
            out += half + [_i("add.l d2,d0", "add.l dn,dn")]
        out += [_i("tst.w d1", "tst.w dn")] + _branch("beq.s 7f", C_BZ, True)
        body = [_i("divu.w d1,d0", "divu.w dn,dn")]
        p[P_V] = int(bool(sat))
        if sat:                          # V: the destination is left as it was
            body += _branch("bvs.s 6f", C_DV, True)
            body += _off(C_DV, [_i("cmp.w #0x7fff,d0", "cmp.w #,dn")]
                         + _branch("bls.s 9f", C_DSAT, False))
            p[P_CHECK] = CHECK_AFTER
        else:
            body += [_i("bra.s 9f", "bra")]
        reach = [((1 << C_BZ) | (1 << C_DV), 1 << C_DV),
                 ((1 << C_BZ) | (1 << C_DV) | (1 << C_DSAT), 1 << C_DSAT)]
    else:
        out += [_i("tst.w d1", "tst.w dn")] + _branch("beq.s 7f", C_BZ, True)
        body = [_i("move.l d0,d3", "move.l dn,dn"), _i("clr.w d3", "clr.w dn"),
                _i("swap d3", "swap"), _i("divu.w d1,d3", "divu.w dn,dn"),
                _i("move.l d3,d6", "move.l dn,dn"), _i("move.w d0,d3", "move.w dn,dn"),
                _i("divu.w d1,d3", "divu.w dn,dn"), _i("swap d6", "swap"),
                _i("move.w d3,d6", "move.w dn,dn")]        # D6 = |a| / D, D3.h the remainder
        checks = []
        if k >= 0:
            kk = min(k, 16)
            body += [_i("clr.w d3", "clr.w dn"), _i("swap d3", "swap")] + _lsl("d3", kk)
            if nearest:
                body += half + [_i("add.l d2,d3", "add.l dn,dn")]
            body += [_i("divu.w d1,d3", "divu.w dn,dn")]
            if sat:                      # the integer part must leave room for the shift
                checks.append(C_DSAT)
                body += ([_i(f"cmp.l #{top >> k:#x},d6", "cmp.l #,dn")]
                         + _branch("bhi.s 6f", C_DSAT, True))
            body += _off(C_DSAT, _lsl("d6", k) + [_i("swap d3", "swap"), _i("clr.w d3", "clr.w dn"),
                                                  _i("swap d3", "swap")] + _lsl("d3", k - kk)
                         + [_i("move.l d6,d0", "move.l dn,dn"), _i("add.l d3,d0", "add.l dn,dn")])
            second = sat and nearest     # the rounding's carry may reach one past the top
        else:
            body += [_i("move.l d6,d0", "move.l dn,dn")]
            if nearest:
                body += _addi(1 << (-k - 1), "d0")
            body += _lsr("d0", -k)
            second = bool(sat)
        if second:
            body += _off(C_DSAT, [_i(f"cmp.l #{top:#x},d0", "cmp.l #,dn")]
                         + _branch("bls.s 9f", C_DV, False))
            checks.append(C_DV)
        else:
            body += _off(C_DSAT, [_i("bra.s 9f", "bra")])
        p[P_CHECK] = CHECK_AFTER if checks else CHECK_NONE
        reach = [((1 << C_BZ) | (1 << C_DSAT), 1 << C_DSAT),
                 ((1 << C_BZ) | (1 << C_DSAT) | (1 << C_DV), 1 << C_DV)]
    out += _off(C_BZ, body)
    sat_value = (_i(f"move.w #{top:#x},d0", "move.w #,dn") if wo == 16
                 else _i(f"move.l #{top:#x},d0", "move.l #,dn"))
    # reached from the checks above or from a zero divisor (a != 0): the extreme
    block = [sat_value, _i("bra.s 9f", "bra")]
    out += [_i("6:", None)]
    for j, (mask, value) in enumerate([((1 << C_BZ) | (1 << C_AZ), 1 << C_BZ)] + reach):
        out += _when(block if j == 0 else [("",) + e[1:] for e in block], mask, value)
    # zero divisor: 0 / 0 is 0, else the extreme of the dividend's sign
    out += _on(C_BZ, [_i("7: tst.l d0", "tst.l dn")] + _branch("bne.s 6b", C_AZ, False))
    return out + [_i("9:", None)] + _signed_out(wo) + _store("d0", "in_r", wo), p


def _sin_read(odd, neg, ub):
    """The sine of the binary angle in D0.w (2^16 a turn) as 14 fraction bits in D0.l."""
    out = [_i("move.w d0,d1", "move.w dn,dn"), _i("andi.w #0x3fff,d0", "andi.w #,dn"),
           _i("btst #14,d1", "btst #,dn")] + _branch("beq.s 1f", odd, False)
    out += _on(odd, [_i("neg.w d0", "neg.w dn"), _i("addi.w #0x4000,d0", "addi.w #,dn")])
    out += [_i("1: move.w d0,d3", "move.w dn,dn")]
    if ub:
        out += [_i(f"andi.w #{(1 << ub) - 1:#x},d3", "andi.w #,dn")]
        out += _count_shift("lsr", ub, "d0", "w")
    out += [_i("add.w d0,d0", "add.w dn,dn"), _i("move.w 0(a0,d0.w),d5", "move.w (an,dn),dn")]
    if ub:
        out += [_i("move.w 2(a0,d0.w),d6", "move.w (an,dn),dn"), _i("sub.w d5,d6", "sub.w dn,dn"),
                _i("muls.w d3,d6", "muls.w dn,dn")] + _asr("d6", ub) + [
                _i("add.w d6,d5", "add.w dn,dn")]
    out += [_i("tst.w d1", "tst.w dn")] + _branch("bpl.s 2f", neg, False)
    out += _on(neg, [_i("neg.w d5", "neg.w dn")]) + [_i("2: move.w d5,d0", "move.w dn,dn"),
                                                      _i("ext.l d0", "ext.l")]
    return out


def _sincos(wa, fa, wo, fo, wc, fc, rnd, sat, index_bits):
    p = _params(K_SINCOS, O.SINCOS, wa, wc, wo, rnd, sat)
    fx = fa - 16 if wa == 32 else fa     # a long angle by its high word
    p[P_KA] = 15 - fx
    ub = 14 - index_bits
    out = [_i("lea fix_sine_tab,a0", "lea abs,an"),
           _i("move.w in_a,d0" if wa == 32 else "move.w in_a+2,d0", "move.w abs,dn"),
           _i(f"muls.w #{SIN_K},d0", "muls.w #,dn"),
           _i("", "muls.w per bit change", times=changes16(SIN_K))]
    out += _shift("d0", 15 - fx) + [_i("swap d0", "swap"), _i("move.w d0,d7", "move.w dn,dn")]
    parts = []
    for var, w, f, odd, neg, rnd_cond, s_col in (("in_r", wo, fo, C_ODD_S, C_NEG_S, C_RND_S, P_S),
                                                   ("in_s", wc, fc, C_ODD_C, C_NEG_C, C_RND_C,
                                                    P_S2)):
        tail, check, p[s_col] = _tail(-(1 << 14), 1 << 14, 14 - f, w, rnd, sat)
        if check != CHECK_NONE:
            raise ConfigError("scaling", "a sine result that holds ±1 (fraction at most "
                                         "word_bits - 2)", f"{w}-bit, {f} fraction bits")
        tail = [(t, fm, n, _neg_cond((m, v), rnd_cond), x) for t, fm, n, (m, v), x in tail
                if not (v & ((1 << C_SAT) | (1 << C_HI)))]
        parts.append(_sin_read(odd, neg, ub) + tail + _store("d0", var, w))
    cos = [_i("move.w d7,d0", "move.w dn,dn"), _i("addi.w #0x4000,d0", "addi.w #,dn")]
    return out + parts[0] + cos + parts[1], p


def _neg_cond(when, cond):
    """A tail's condition bits moved onto the sin/cos read's own: its rounding's sign onto
    ``cond``; the fit's (saturated, high) dropped, since a sine's tail has no check and its
    entries on a saturated path were left out."""
    m, v = when
    bit, fit = 1 << C_NEG, (1 << C_SAT) | (1 << C_HI)
    m, v = m & ~fit, v & ~fit
    return (((m & ~bit) | (1 << cond)) if m & bit else m,
            ((v & ~bit) | (1 << cond)) if v & bit else v)


def _params(kind, op, wa, wb, wo, rnd, sat):
    p = [0] * N_PARAMS
    p[P_KIND], p[P_OP], p[P_WA], p[P_WB], p[P_WO] = kind, op, wa, wb, wo
    p[P_RND], p[P_SAT] = rnd, int(bool(sat))
    return p


def shape(op, wa, fa, wb, fb, wo, fo, wc=16, fc=0, rnd=NEAREST, sat=True, index_bits=8,
          ca=None, cb=None):
    """The statement of one operation: ``(instructions, parameters)``.

    ``wa``/``fa``, ``wb``/``fb``: the operands' word and fraction lengths; ``wo``/``fo``
    the result's (``wc``/``fc``: SINCOS's cosine); ``rnd`` the rounding code
    (specialize); ``sat``: whether the result saturates.  Instructions are
    ``(text, form, count, (mask, value), times)`` (:mod:`.native`'s module docstring);
    the parameters (:data:`PARAMS`) are what :mod:`.native_ops` computes the words from.
    ``ca``/``cb``: the word of an operand that is a constant (the assembler folds it into
    an immediate: its alignment, its sign, its MULU.W/MULS.W bits), else None.
    """
    op, wa, wb, wo, wc = int(op), int(wa), int(wb), int(wo), int(wc)
    fa, fb, fo, fc, rnd = int(fa), int(fb), int(fo), int(fc), int(rnd)
    if op in (O.ADD, O.SUB):
        return _sum(op, wa, fa, wb, fb, wo, fo, rnd, sat, ca, cb)
    if op == O.CMP:
        return _cmp(wa, fa, wb, fb, ca, cb)
    if op in (O.NEG, O.ABS):
        return _negabs(op, wa, fa, wo, fo, rnd, sat)
    if op == O.I2F:
        return _i2f(fo, wo, rnd, sat)
    if op == O.F2I:
        return _f2i(wa, fa)
    if op == O.MUL:
        if wa == wb == 16:
            return _mul16(fa, fb, wo, fo, rnd, sat, ca, cb)
        return _mulmag(wa, fa, wb, fb, wo, fo, rnd, sat, ca, cb)
    if op == O.DIV:
        return _div(wa, fa, wb, fb, wo, fo, rnd, sat)
    if op == O.SINCOS:
        return _sincos(wa, fa, wo, fo, wc, fc, rnd, sat, index_bits)
    raise ConfigError("op", "a REAL runtime opcode", O.NAMES.get(op, op))


def text(instrs) -> str:
    """The statement as the code generator takes it (``;``-separated)."""
    return "; ".join(t for t, *_ in instrs if t)
