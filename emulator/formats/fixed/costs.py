"""The 68000 code of each fixed-point statement, and its clocks, from one description.

A statement is built per operation (its shift counts follow from the fraction
lengths of its operands and result) by :func:`statement` as a list of
instructions, each with its clocks (per instruction form, measured on the
instruction-level 68000 by ``smc68k calibrate``: :mod:`.forms`,
``fixed_costs.json``) and the condition under which it runs
(:data:`WHEN`: always, on a sign, on the saturation path) or a data-dependent
rate (clocks per one bit of ``|b|`` for ``MULU.W``, per bit pair change of ``b``
for ``MULS.W``, per one bit of the quotient in the division loop).  The same
list gives the text compiled code runs (:func:`text`) and the row of the
prepared table the executor charges (:func:`cost_row`, :func:`cycles`), so the
two cannot drift apart.

Register use: D0 the accumulator, D1 the second operand, D2 shift counts, D3-D7
scratch; operands are 32-bit variables in memory (``in_a``, ``in_b``, results
``in_r``, ``in_s``), the addressing mode absolute long, as for the other formats.

Shift counts are loaded with ``MOVEQ`` and applied by register (clocks on a long
measured as a base and a rate per bit), so one text serves every count up to 63.  Rounding a right shift by
``n`` (a value in a register, ``h = 2^(n-1)``):

- floor: ``ASR`` alone (the bits shifted out are dropped toward -inf);
- zero: add ``2^n - 1`` first when the value is negative;
- nearest (ties away from zero): add ``h``, or ``h - 1`` when negative;
- even: add ``h - 1`` plus the lsb the result will have.

Multiplication (32-bit words) forms the 64-bit product of the magnitudes from
four ``MULU.W`` (``mulu_l64``'s partial products), shifts the 64-bit value right
by ``fa + fb - fo`` (``LSL`` of the high long, ``LSR`` of the low one, ``OR``),
rounds on the magnitude and negates; 16-bit words use one ``MULS.W``.  Division
develops a 32-bit quotient of the magnitudes bit by bit (shift, compare,
subtract: ``ADD.L``/``ADDX.L``/``CMP.L``/``SUB.L`` per bit, ``DBRA``), the
68000's ``DIVU.W`` being limited to 16-bit divisors and quotients.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from emulator import ops as O
from emulator.costs import tables
from emulator.costs.tables import locate

from . import forms
from .specialize import EVEN, FLOOR, NEAREST, ZERO

__all__ = ["TABLE_PATH", "load_json", "clocks", "WHEN", "N_WHEN", "statement", "text", "cost_row", "cycles", "wcet",
           "ALWAYS", "A_NEG", "A_POS", "B_NEG", "B_POS", "R_NEG", "R_POS", "OVF", "NOVF",
           "PER_ONE_B", "PER_TRANS_B", "PER_ONE_Q"]

#: Conditions of an instruction (columns of a cost row).
WHEN = ("always", "a<0", "a>=0", "b<0", "b>=0", "r<0", "r>=0", "overflow", "no overflow",
        "per one of |b|", "per bit change of b", "per one of the quotient")
(ALWAYS, A_NEG, A_POS, B_NEG, B_POS, R_NEG, R_POS, OVF, NOVF, PER_ONE_B, PER_TRANS_B,
 PER_ONE_Q) = range(len(WHEN))
N_WHEN = len(WHEN)

TABLE_PATH = Path(__file__).resolve().parent / "fixed_costs.json"


def load_json(path: str | None = None) -> dict:
    """The instruction-form table as stored (text, clocks, provenance), written by
    ``smc68k calibrate`` from :mod:`.forms` measured on the instruction-level 68000."""
    return tables.load(Path(path) if path else TABLE_PATH, "fixed-point instruction form")


def clocks(path: str | None = None) -> dict:
    """``{form or rate: clocks}`` (:data:`.forms.FORMS`, :data:`.forms.RATES`), measured."""
    doc = load_json(str(path) if path else None)
    out = {name: int(e["cycles"]) for name, e in doc["forms"].items()}
    out.update({name: int(e["cycles"]) for name, e in doc["rates"].items()})
    missing = sorted((set(forms.FORMS) | set(forms.RATES)) - set(out))
    if missing:
        raise FileNotFoundError(f"{locate(TABLE_PATH)}: no clocks for {missing}; run "
                                f"`smc68k calibrate`")
    return out


def _sh(c, size, n):
    """A shift by a register count of ``n`` (MOVEQ'd into D2): base + rate per bit."""
    return c[f"shift.{size} dn"] + c[f"shift.{size} per bit"] * n


def _move_imm(c, value: int, reg: str) -> tuple:
    """``MOVE.L #value`` as the assembler emits it: ``MOVEQ`` when it fits 8 signed bits."""
    if -128 <= value <= 127:
        return (f"moveq #{value},{reg}", c["moveq"], ALWAYS)
    return (f"move.l #{value},{reg}", c["move.l #,dn"], ALWAYS)


def _shift_right_round(n: int, rnd: int, signed: bool = True) -> list:
    """Right shift of D0 by ``n`` > 0 bits, rounded per ``rnd`` (the value's sign: R_*)."""
    c = clocks()
    out = [(f"moveq #{n},d2", c["moveq"], ALWAYS)]
    half = 1 << (n - 1)
    if rnd == ZERO and signed:
        out += [("tst.l d0", c["tst.l dn"], ALWAYS), ("bpl.s 1f", c["bcc taken"], R_POS),
                ("", c["bcc not taken"], R_NEG),
                (f"addi.l #{(1 << n) - 1},d0", c["addi.l #,dn"], R_NEG), ("1:", 0, ALWAYS)]
    elif rnd == NEAREST:
        out += [_move_imm(c, half, "d1")]
        if signed:
            out += [("tst.l d0", c["tst.l dn"], ALWAYS), ("bpl.s 1f", c["bcc taken"], R_POS),
                    ("", c["bcc not taken"], R_NEG), ("subq.l #1,d1", c["subq.l"], R_NEG),
                    ("1:", 0, ALWAYS)]
        out += [("add.l d1,d0", c["add.l dn,dn"], ALWAYS)]
    elif rnd == EVEN:
        out += [("move.l d0,d1", c["move.l dn,dn"], ALWAYS),
                ("lsr.l d2,d1", _sh(c, "l", n), ALWAYS),
                ("moveq #1,d3", c["moveq"], ALWAYS), ("and.l d3,d1", c["and.l dn,dn"], ALWAYS),
                (f"addi.l #{half - 1},d1", c["addi.l #,dn"], ALWAYS),
                ("add.l d1,d0", c["add.l dn,dn"], ALWAYS)]
    # FLOOR: nothing before the shift (and on a magnitude, ZERO is the same)
    op = "asr.l" if signed else "lsr.l"
    return out + [(f"{op} d2,d0", _sh(c, "l", n), ALWAYS)]


def _saturate(reg: str = "d0") -> list:
    """BVC over the saturation: the extreme of the result's sign into ``reg``."""
    c = clocks()
    return [("bvc.s 9f", c["bcc taken"], NOVF), ("", c["bcc not taken"], OVF),
            ("move.l #0x7fffffff,d1", c["move.l #,dn"], OVF), ("tst.l d4", c["tst.l dn"], OVF),
            ("bpl.s 8f", c["bcc taken"], OVF), ("not.l d1", c["not.l dn"], OVF),
            (f"8: move.l d1,{reg}", c["move.l dn,dn"], OVF), ("9:", 0, ALWAYS)]


def _align(reg: str, n: int, sign_src: str) -> list:
    """D<reg> shifted left by ``n`` (a finer fraction), V kept for the saturation check."""
    c = clocks()
    if n <= 0:
        return []
    return [(f"moveq #{n},d2", c["moveq"], ALWAYS),
            (f"asl.l d2,{reg}", _sh(c, "l", n), ALWAYS)]


def _rescale(shift: int, rnd: int, signed: bool = True) -> list:
    """D0 from its fraction to the result's: ``shift`` > 0 right (rounded), < 0 left."""
    if shift > 0:
        return _shift_right_round(shift, rnd, signed)
    if shift < 0:
        return _align("d0", -shift, "d0") + [("move.l d0,d4", clocks()["move.l dn,dn"], ALWAYS)] \
            + _saturate()
    return []


def _addsub(op, fa, fb, fo, wo, rnd) -> list:
    c = clocks()
    f = max(fa, fb)
    load = "move.w in_{0},d{1}; ext.l d{1}" if wo == 16 else "move.l in_{0},d{1}"
    lc = c["move.w abs,dn"] + c["ext.l"] if wo == 16 else c["move.l abs,dn"]
    out = [(load.format("a", 0), lc, ALWAYS)] + _align("d0", f - fa, "d0")
    out += [(load.format("b", 1), lc, ALWAYS)] + _align("d1", f - fb, "d1")
    out += [("move.l d0,d4", c["move.l dn,dn"], ALWAYS),
            ("add.l d1,d0" if op == O.ADD else "sub.l d1,d0", c["add.l dn,dn"], ALWAYS)]
    out += _saturate() + _rescale(f - fo, rnd)
    return out


def _mul(fa, fb, fo, wo, rnd) -> list:
    c = clocks()
    s = fa + fb - fo
    if wo == 16:
        out = [("move.w in_a,d0", c["move.w abs,dn"], ALWAYS),
               ("move.w in_b,d1", c["move.w abs,dn"], ALWAYS),
               ("muls.w d1,d0", c["muls.w dn,dn"], ALWAYS), ("", c["muls.w per bit change"], PER_TRANS_B)]
        return out + _rescale(s, rnd)
    out = [("move.l in_a,d0", c["move.l abs,dn"], ALWAYS), ("smi d4", c["scc false"], A_POS),
           ("", c["scc true"], A_NEG), ("bpl.s 1f", c["bcc taken"], A_POS),
           ("", c["bcc not taken"], A_NEG), ("neg.l d0", c["neg.l dn"], A_NEG), ("1:", 0, ALWAYS),
           ("move.l in_b,d1", c["move.l abs,dn"], ALWAYS), ("smi d5", c["scc false"], B_POS),
           ("", c["scc true"], B_NEG), ("bpl.s 2f", c["bcc taken"], B_POS),
           ("", c["bcc not taken"], B_NEG), ("neg.l d1", c["neg.l dn"], B_NEG), ("2:", 0, ALWAYS),
           ("eor.b d5,d4", c["eor.b dn,dn"], ALWAYS),
           # partial products: d3 = al·bl, d5 = ah·bl, d6 = al·bh, d7 = ah·bh
           ("move.l d0,d7; swap d7", c["move.l dn,dn"] + c["swap"], ALWAYS),
           ("move.w d0,d3; mulu.w d1,d3", c["move.w dn,dn"] + c["mulu.w dn,dn"], ALWAYS),
           ("move.w d7,d5; mulu.w d1,d5", c["move.w dn,dn"] + c["mulu.w dn,dn"], ALWAYS),
           ("swap d1", c["swap"], ALWAYS),
           ("move.w d0,d6; mulu.w d1,d6", c["move.w dn,dn"] + c["mulu.w dn,dn"], ALWAYS),
           ("mulu.w d1,d7", c["mulu.w dn,dn"], ALWAYS), ("", 2 * c["mulu.w per one"], PER_ONE_B),
           # middle terms into the 64-bit sum d7:d3
           ("moveq #0,d1; add.l d6,d5; addx.l d1,d1; swap d1",
            c["moveq"] + c["add.l dn,dn"] + c["addx.l dn,dn"] + c["swap"], ALWAYS),
           ("swap d5; move.w d5,d1; clr.w d5", c["swap"] + c["move.w dn,dn"] + c["clr.w dn"], ALWAYS),
           ("add.l d5,d3; addx.l d1,d7", c["add.l dn,dn"] + c["addx.l dn,dn"], ALWAYS)]
    # d7:d3 >> s into d0, rounded on the magnitude (ties away from zero: add half)
    if s > 0:
        out += [(f"moveq #{min(s, 32)},d2", c["moveq"], ALWAYS),
                ("lsr.l d2,d3", _sh(c, "l", min(s, 32)), ALWAYS),
                (f"moveq #{max(32 - s, 0)},d2", c["moveq"], ALWAYS),
                ("move.l d7,d0; lsl.l d2,d0", c["move.l dn,dn"] + _sh(c, "l", max(32 - s, 0)), ALWAYS),
                ("or.l d3,d0", c["or.l dn,dn"], ALWAYS)]
        if rnd != FLOOR and rnd != ZERO:
            out += [("addx.l d1,d0", c["addx.l dn,dn"], ALWAYS)]   # the last bit out (nearest)
    else:
        out += [("move.l d3,d0", c["move.l dn,dn"], ALWAYS)] + _align("d0", -s, "d0")
    out += [("tst.b d4", c["tst.b dn"], ALWAYS), ("beq.s 3f", c["bcc taken"], R_POS),
            ("", c["bcc not taken"], R_NEG), ("neg.l d0", c["neg.l dn"], R_NEG), ("3:", 0, ALWAYS)]
    return out + _saturate()


def _div(fa, fb, fo, wo, rnd) -> list:
    c = clocks()
    k = fo - fa + fb                     # |a| · 2^k / |b|
    out = [("move.l in_a,d0", c["move.l abs,dn"], ALWAYS), ("smi d4", c["scc false"], A_POS),
           ("", c["scc true"], A_NEG), ("bpl.s 1f", c["bcc taken"], A_POS),
           ("", c["bcc not taken"], A_NEG), ("neg.l d0", c["neg.l dn"], A_NEG), ("1:", 0, ALWAYS),
           ("move.l in_b,d2", c["move.l abs,dn"], ALWAYS), ("smi d5", c["scc false"], B_POS),
           ("", c["scc true"], B_NEG), ("bpl.s 2f", c["bcc taken"], B_POS),
           ("", c["bcc not taken"], B_NEG), ("neg.l d2", c["neg.l dn"], B_NEG), ("2:", 0, ALWAYS),
           ("eor.b d5,d4", c["eor.b dn,dn"], ALWAYS),
           ("moveq #0,d1", c["moveq"], ALWAYS)]
    out += _align("d0", k, "d0") if k > 0 else _shift_right_round(-k, FLOOR, False) if k < 0 else []
    # 32 quotient bits: remainder d1, dividend/quotient d0, divisor d2, count d3
    out += [("moveq #31,d3", c["moveq"], ALWAYS),
            ("5: add.l d0,d0; addx.l d1,d1; cmp.l d2,d1",
             32 * (c["add.l dn,dn"] + c["addx.l dn,dn"] + c["cmp.l dn,dn"]), ALWAYS),
            ("bcs.s 6f", 32 * c["bcc taken"], ALWAYS),
            ("sub.l d2,d1; addq.l #1,d0", c["sub.l dn,dn"] + c["addq.l"] + c["bcc not taken"]
             - c["bcc taken"], PER_ONE_Q),
            ("6: dbra d3,5b", 31 * c["dbra loop"] + c["dbra exit"], ALWAYS)]
    if rnd == NEAREST or rnd == EVEN:      # the remainder against half the divisor
        out += [("add.l d1,d1; cmp.l d2,d1", c["add.l dn,dn"] + c["cmp.l dn,dn"], ALWAYS),
                ("bcs.s 7f; addq.l #1,d0; 7:", c["bcc taken"], ALWAYS)]
    out += [("tst.b d4", c["tst.b dn"], ALWAYS), ("beq.s 3f", c["bcc taken"], R_POS),
            ("", c["bcc not taken"], R_NEG), ("neg.l d0", c["neg.l dn"], R_NEG), ("3:", 0, ALWAYS)]
    return out + _saturate()


def _unary(op, fa, fo, rnd) -> list:
    c = clocks()
    out = [("move.l in_a,d0", c["move.l abs,dn"], ALWAYS)]
    if op == O.NEG:
        out += [("neg.l d0", c["neg.l dn"], ALWAYS)]
    elif op == O.ABS:
        out += [("bpl.s 1f", c["bcc taken"], A_POS), ("", c["bcc not taken"], A_NEG),
                ("neg.l d0", c["neg.l dn"], A_NEG), ("1:", 0, ALWAYS)]
    elif op == O.I2F:
        fa = 0
    elif op == O.F2I:                     # truncate toward zero: the ZERO rounding
        return out + _shift_right_round(fa, ZERO) + [("move.l d0,in_r", c["move.l dn,abs"],
                                                      ALWAYS)] if fa > 0 else out + _align(
            "d0", -fa, "d0") + [("move.l d0,in_r", c["move.l dn,abs"], ALWAYS)]
    return out + _rescale(fa - fo, rnd)


def _cmp(fa, fb) -> list:
    c = clocks()
    f = max(fa, fb)
    out = [("move.l in_a,d0", c["move.l abs,dn"], ALWAYS)] + _align("d0", f - fa, "d0")
    out += [("move.l in_b,d1", c["move.l abs,dn"], ALWAYS)] + _align("d1", f - fb, "d1")
    return out + [("cmp.l d1,d0; sgt d2; slt d3; sub.b d3,d2; ext.w d2; ext.l d2",
                   c["cmp.l dn,dn"] + c["scc false"] + c["scc true"] + c["eor.b dn,dn"] + c["ext.w"] + c["ext.l"], ALWAYS),
                  ("move.l d2,in_r", c["move.l dn,abs"], ALWAYS)]


def _sincos(fa, fo, fc, index_bits) -> list:
    """Angle to binary angle (a 32 x 30-bit product by TURN_K), then two table reads.

    The clocks are the instruction forms of the two routines as they are planned
    (the angle: four ``MULU.W`` with TURN_K's halves as the source, the 64-bit
    shift by ``fa``; a table read: the quadrant, the index, two ``MOVE.W`` from the
    table, one ``MULU.W`` by the 16 interpolation bits, half of them ones on average);
    the routines are not yet written (verify-step does not run fixed).
    """
    from .trig import TURN_K
    c = clocks()
    ones_k = bin(TURN_K >> 16).count("1") + bin(TURN_K & 0xFFFF).count("1")
    mulk = (c["jsr abs"] + c["rts"] + 4 * (c["move.w dn,dn"] + c["mulu.w dn,dn"])
            + 2 * c["mulu.w per one"] * ones_k + 4 * c["add.l dn,dn"] + 2 * c["addx.l dn,dn"]
            + 2 * _sh(c, "l", min(fa, 31)) + c["or.l dn,dn"])
    out = [("move.l in_a,d0", c["move.l abs,dn"], ALWAYS), ("jsr fix_angle", mulk, ALWAYS)]
    per = (c["jsr abs"] + c["rts"] + 2 * c["move.l dn,dn"] + 3 * c["moveq"] + _sh(c, "l", 30)
           + c["and.l dn,dn"] + c["bcc taken"] + c["sub.l dn,dn"] + _sh(c, "l", 30 - index_bits)
           + c["add.l dn,dn"] + c["lea abs,an"] + 2 * c["move.w (an,dn),dn"] + c["sub.l dn,dn"]
           + _sh(c, "l", max(30 - index_bits - 16, 0)) + c["mulu.w dn,dn"]
           + 8 * c["mulu.w per one"] + c["swap"] + c["add.l dn,dn"])
    for dst, f in (("in_r", fo), ("in_s", fc)):
        out += [("jsr fix_sin_phase", per, ALWAYS)] + _shift_right_round(max(14 + 16 - f, 1),
                                                                         NEAREST, True)
        out += [(f"move.l d0,{dst}", c["move.l dn,abs"], ALWAYS)]
    return out


def statement(op, fa=0, fb=0, fo=0, fc=0, wo=32, rnd=NEAREST, index_bits=8) -> list:
    """The instructions of one fixed-point operation: ``[(text, clocks, when), ...]``."""
    if op in (O.ADD, O.SUB):
        body = _addsub(op, fa, fb, fo, wo, rnd)
    elif op == O.MUL:
        body = _mul(fa, fb, fo, wo, rnd)
    elif op == O.DIV:
        body = _div(fa, fb, fo, wo, rnd)
    elif op == O.CMP:
        return _cmp(fa, fb)
    elif op == O.SINCOS:
        return _sincos(fa, fo, fc, index_bits)
    else:
        body = _unary(op, fa, fo, rnd)
        if op == O.F2I:
            return body
    store = ("move.w d0,in_r", clocks()["move.w dn,abs"]) if wo == 16 else \
        ("move.l d0,in_r", clocks()["move.l dn,abs"])
    return body + [(store[0], store[1], ALWAYS)]


def text(instrs) -> str:
    """The statement as the code generator takes it (``;``-separated)."""
    return "; ".join(t for t, _, _ in instrs if t)


def cost_row(instrs) -> np.ndarray:
    """Clocks per condition (:data:`WHEN`), int64."""
    row = np.zeros(N_WHEN, np.int64)
    for _, clocks, when in instrs:
        row[when] += clocks
    return row


@njit(cache=True)
def _ones(x):
    n = 0
    while x:
        n += x & 1
        x >>= 1
    return n


@njit(cache=True)
def cycles(row, base, a_neg, b_neg, r_neg, ovf, b, q):
    """Clocks of one operation: its cost row (from ``base``) on these operands and result.

    ``b``: the second operand's word (MULU.W bits of ``|b|``; MULS.W bit changes of
    the low word of ``b``); ``q``: the division loop's raw quotient.
    """
    c = row[base + ALWAYS]
    c += row[base + A_NEG] if a_neg else row[base + A_POS]
    c += row[base + B_NEG] if b_neg else row[base + B_POS]
    c += row[base + R_NEG] if r_neg else row[base + R_POS]
    c += row[base + OVF] if ovf else row[base + NOVF]
    if row[base + PER_ONE_B] != 0:
        c += row[base + PER_ONE_B] * _ones(abs(b) & 0xFFFFFFFF)
    if row[base + PER_TRANS_B] != 0:
        w = b & 0xFFFF
        c += row[base + PER_TRANS_B] * _ones((w ^ (w << 1)) & 0xFFFF)
    if row[base + PER_ONE_Q] != 0:
        c += row[base + PER_ONE_Q] * _ones(q & 0xFFFFFFFF)
    return c


def wcet(row: np.ndarray) -> int:
    """The row's worst case: the slower side of each condition, every data bit set."""
    r = [int(x) for x in row]
    return (r[ALWAYS] + max(r[A_NEG], r[A_POS]) + max(r[B_NEG], r[B_POS])
            + max(r[R_NEG], r[R_POS]) + max(r[OVF], r[NOVF]) + 32 * r[PER_ONE_B]
            + 16 * r[PER_TRANS_B] + 32 * r[PER_ONE_Q])
