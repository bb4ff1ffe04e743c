"""The 68000 code of each fixed-point statement: text, instruction forms and the path each is on.

A statement is built per operation, its shift counts following from the
fraction lengths of its operands and result.  :func:`statement` gives a list of
``(text, form, count, when, times)``: the instruction, its form in :mod:`.forms`
(the measured clocks; ``count`` the bits of a register-count shift), the
condition under which it runs (:data:`WHEN`), and how many times (a loop); an
entry without text is another path's clocks of the instruction before it.  The code generator takes the
text (:func:`text`); the cost model sums the forms per condition
(:mod:`.costs`), so text and clocks come from one list.

Every statement computes what the format's exact model computes (the exact
rational result, rounded and fitted: :mod:`.rounding`) the way SoftFloat-style
code does, in sign-magnitude:

1. the operation's exact value as a 64-bit magnitude ``D1:D0`` and a sign mask
   ``D4`` (0 or -1), made without branches (``ADD.L Dn,Dn; SUBX.L Dn,Dn`` gives
   the mask of a sign, ``EOR``/``SUB`` with the mask the magnitude);
2. one funnel, :func:`_funnel`: a rounding constant added to the magnitude
   (nearest: half; floor: all ones below the point, masked by the sign; even:
   half minus one plus the kept lsb; zero: nothing), the 64-bit shift to the
   result's fraction, the fit (the high long zero and the low one at most
   ``2^(w-1) - 1 - mask``, else the extreme: saturate; wrap omits the test),
   and the sign applied (``EOR``/``SUB`` with the mask).

The only data-dependent paths are the fit's two branches, the division's
zero-divisor test and its loop (one bit of quotient per pass), and the
multiplies (``MULU.W``: clocks per one bit of the source).  A quotient develops
the 34 bits a result can need (32 and two below the point), after one compare
that sends a larger one to the saturation.

Registers: D0/D1 the magnitude, D4 the sign mask, D2 shift counts, D3 D5 D6 D7
scratch, A0 the sine table; operands are 32-bit variables in memory (``in_a``,
``in_b``; results ``in_r``, ``in_s``).
"""
from __future__ import annotations

import re
from pathlib import Path

from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError

from .specialize import EVEN, FLOOR, NEAREST, SATURATE, ZERO
from .trig import TURN_K

__all__ = ["WHEN", "N_WHEN", "ALWAYS", "FITS", "OVF_HI", "OVF_LO", "B_NZ", "B_Z", "Q_FITS",
           "Q_BIG", "PER_ONE_B",
           "PER_ONE_Q", "PER_ONE_U", "statement", "text", "unsupported", "DIV_SHIFT_MAX",
           "SUM_ALIGN_MAX", "SHIFT_MAX", "routine_forms", "SIN_SOURCE"]

#: Conditions of an instruction (columns of a cost row).
WHEN = ("always", "fits", "overflow: high long", "overflow: low long", "b != 0", "b = 0",
        "quotient below 2^34", "quotient from 2^34", "per one of |b|",
        "per one of the quotient", "per one of the interpolation bits")
(ALWAYS, FITS, OVF_HI, OVF_LO, B_NZ, B_Z, Q_FITS, Q_BIG, PER_ONE_B, PER_ONE_Q,
 PER_ONE_U) = range(len(WHEN))
N_WHEN = len(WHEN)

#: Shapes the statements compute exactly (see :func:`unsupported`).
SHIFT_MAX = 63            # the funnel's shift, either way
SUM_ALIGN_MAX = 31        # |fa - fb| of a sum: the aligned operand stays below 2^62
DIV_SHIFT_MAX = 29        # fo - fa + fb of a quotient: |a| · 2^(k+2) stays below 2^63


def _i(text, form, when=ALWAYS, count=0, times=1):
    """One instruction (or, with no text, clocks of another path of the one before)."""
    return (text, form, count, when, times)


def _on(when, instrs) -> list:
    """``instrs`` moved onto path ``when`` (those on ``always``)."""
    return [(t, f, n, when if w == ALWAYS else w, x) for t, f, n, w, x in instrs]


def _imm(value: int, reg: str, when=ALWAYS) -> tuple:
    """``MOVE.L #value`` as the assembler emits it: ``MOVEQ`` when it fits 8 signed bits."""
    value = int(value) & 0xFFFFFFFF
    signed = value - (1 << 32) if value >> 31 else value
    if -128 <= signed <= 127:
        return _i(f"moveq #{signed},{reg}", "moveq", when)
    return _i(f"move.l #{value:#x},{reg}", "move.l #,dn", when)


def _shift(op: str, n: int, reg: str, when=ALWAYS) -> list:
    """``op.l`` of ``reg`` by ``n`` (0 .. 63) bits, the count MOVEQ'd into D2; from 16 bits
    on, 16 of them by ``SWAP`` (and ``CLR.W`` or ``EXT.L``), the rest by the shift."""
    out = []
    if 16 <= n < 32:
        half = {"lsr": [("clr.w", "clr.w dn"), ("swap", "swap")],
                "lsl": [("swap", "swap"), ("clr.w", "clr.w dn")],
                "asr": [("swap", "swap"), ("ext.l", "ext.l")]}[op]
        out = [_i(f"{m} {reg}", f, when) for m, f in half]
        n -= 16
        if n == 0:
            return out
    return out + [_i(f"moveq #{n},d2", "moveq", when), _i(f"{op}.l d2,{reg}", "shift.l dn",
                                                          when, n)]


def _mask(src: str, dst: str) -> list:
    """``dst`` = -1 if ``src`` < 0 else 0, without a branch."""
    return [_i(f"move.l {src},{dst}", "move.l dn,dn"), _i(f"add.l {dst},{dst}", "add.l dn,dn"),
            _i(f"subx.l {dst},{dst}", "subx.l dn,dn")]


def _apply(mask: str, reg: str) -> list:
    """``reg`` = -reg where ``mask`` is -1 (32 bits)."""
    return [_i(f"eor.l {mask},{reg}", "eor.l dn,dn"), _i(f"sub.l {mask},{reg}", "sub.l dn,dn")]


def _apply64(mask: str, hi: str, lo: str) -> list:
    """``hi:lo`` = -(hi:lo) where ``mask`` is -1 (64 bits)."""
    return [_i(f"eor.l {mask},{lo}", "eor.l dn,dn"), _i(f"eor.l {mask},{hi}", "eor.l dn,dn"),
            _i(f"sub.l {mask},{lo}", "sub.l dn,dn"), _i(f"subx.l {mask},{hi}", "subx.l dn,dn")]


def _add64(c: int, when=ALWAYS) -> list:
    """D1:D0 += the constant ``c`` (MOVE does not touch X)."""
    return [_imm(c & 0xFFFFFFFF, "d5", when), _i("add.l d5,d0", "add.l dn,dn", when),
            _imm(c >> 32, "d5", when), _i("addx.l d5,d1", "addx.l dn,dn", when)]


def _round(s: int, rnd: int) -> list:
    """The rounding constant of a right shift by ``s`` >= 1, added to the magnitude D1:D0."""
    h = 1 << (s - 1)
    if rnd == NEAREST:                       # ties away from zero: half, on the magnitude
        return _add64(h)
    if rnd == FLOOR:                         # toward -inf: up on a negative magnitude
        c = (1 << s) - 1
        return [_imm(c & 0xFFFFFFFF, "d5"), _i("and.l d4,d5", "and.l dn,dn"),
                _i("add.l d5,d0", "add.l dn,dn"), _imm(c >> 32, "d5"),
                _i("and.l d4,d5", "and.l dn,dn"), _i("addx.l d5,d1", "addx.l dn,dn")]
    if rnd == EVEN:                          # half - 1, plus the lsb the result will keep
        src, n = ("d0", s) if s < 32 else ("d1", s - 32)
        return ([_i(f"move.l {src},d3", "move.l dn,dn")] + _shift("lsr", n, "d3")
                + [_i("moveq #1,d5", "moveq"), _i("and.l d5,d3", "and.l dn,dn")] + _add64(h - 1)
                + [_i("add.l d3,d0", "add.l dn,dn"), _i("moveq #0,d5", "moveq"),
                   _i("addx.l d5,d1", "addx.l dn,dn")])
    return []                                # ZERO: the magnitude truncated


def _shift64(s: int, keep_hi: bool = True) -> list:
    """D1:D0 >> s (s > 0) or << -s; a left shift leaves D1 non-zero iff bits reach it.

    ``keep_hi=False`` with 0 < s < 32: D1 is left unshifted (the fit compares it with 2^s).
    """
    if s > 0:
        if s < 32:
            return (_shift("lsr", s, "d0") + [_i("move.l d1,d3", "move.l dn,dn")]
                    + _shift("lsl", 32 - s, "d3") + [_i("or.l d3,d0", "or.l dn,dn")]
                    + (_shift("lsr", s, "d1") if keep_hi else []))
        out = [_i("move.l d1,d0", "move.l dn,dn")]
        if s > 32:
            out += _shift("lsr", s - 32, "d0")
        return out + [_i("moveq #0,d1", "moveq")]
    n = -s
    if n == 0:
        return []
    if n < 32:     # the old high long is kept OR'd in: any bit there is an overflow anyway
        return ([_i("move.l d0,d3", "move.l dn,dn")] + _shift("lsr", 32 - n, "d3")
                + [_i("or.l d3,d1", "or.l dn,dn")] + _shift("lsl", n, "d0"))
    return [_i("or.l d0,d1", "or.l dn,dn"), _i("moveq #0,d0", "moveq")]


def _fit(wo: int, ovf: int, s: int = 0) -> list:
    """Saturate the magnitude D1:D0 to ``2^(wo-1) - 1 - mask`` (the extreme of the sign).

    ``0 < s < 32``: D1 is the high long before a right shift by ``s``, so the high long of
    the result is non-zero iff D1 >= 2^s (one compare instead of shifting it).
    """
    if ovf != SATURATE:
        return []
    top = (1 << (wo - 1)) - 1
    bound, sat = _imm(top, "d5"), _imm(top, "d0")
    high = ([_i(f"cmp.l #{1 << s:#x},d1", "cmp.l #,dn"), _i("bcc.s 8f", "bcc taken", OVF_HI)]
            if 0 < s < 32 else [_i("tst.l d1", "tst.l dn"), _i("bne.s 8f", "bcc taken", OVF_HI)])
    return high + [
            _i("", "bcc not taken", FITS), _i("", "bcc not taken", OVF_LO),
            _i(bound[0], bound[1], FITS), _i("", bound[1], OVF_LO),
            _i("sub.l d4,d5", "sub.l dn,dn", FITS), _i("", "sub.l dn,dn", OVF_LO),
            _i("cmp.l d5,d0", "cmp.l dn,dn", FITS), _i("", "cmp.l dn,dn", OVF_LO),
            _i("bls.s 9f", "bcc taken", FITS), _i("", "bcc not taken", OVF_LO),
            _i("8: " + sat[0], sat[1], OVF_HI), _i("", sat[1], OVF_LO),
            _i("sub.l d4,d0", "sub.l dn,dn", OVF_HI), _i("", "sub.l dn,dn", OVF_LO),
            _i("9:", None)]


def _funnel(s: int, wo: int, rnd: int, ovf: int, dst: str = "in_r") -> list:
    """Round the magnitude D1:D0 (sign mask D4) by ``s`` bits, fit it, sign it, store it."""
    out = ((_round(s, rnd) if s > 0 else []) + _shift64(s, keep_hi=False) + _fit(wo, ovf, s)
           + _apply("d4", "d0"))
    if wo < 32 and ovf != SATURATE:         # wrap: the low word, sign-extended in its long
        out += [_i("ext.l d0", "ext.l")]
    return out + [_i(f"move.l d0,{dst}", "move.l dn,abs")]


def _load_mag(var: str, reg: str, mask: str) -> list:
    """``reg`` = |var|, ``mask`` its sign mask."""
    return [_i(f"move.l {var},{reg}", "move.l abs,dn")] + _mask(reg, mask) + _apply(mask, reg)


def _load64(var: str, lo: str, hi: str, d: int) -> list:
    """The signed long ``var`` as the 64-bit ``hi:lo``, shifted left by ``d`` (0 .. 31):
    the high long is the long shifted right arithmetically by 32 - d."""
    out = [_i(f"move.l {var},{lo}", "move.l abs,dn")]
    if not d:
        return out + _mask(lo, hi)
    return (out + [_i(f"move.l {lo},{hi}", "move.l dn,dn")] + _shift("asr", 32 - d, hi)
            + _shift("lsl", d, lo))


def _sum64(op: int, fa: int, fb: int) -> list:
    """D1:D0 = a·2^(f-fa) ± b·2^(f-fb), f = max(fa, fb), exact in 64 bits."""
    f = max(fa, fb)
    out = _load64("in_a", "d0", "d1", f - fa) + _load64("in_b", "d6", "d7", f - fb)
    if op == O.ADD:
        return out + [_i("add.l d6,d0", "add.l dn,dn"), _i("addx.l d7,d1", "addx.l dn,dn")]
    return out + [_i("sub.l d6,d0", "sub.l dn,dn"), _i("subx.l d7,d1", "subx.l dn,dn")]


def _addsub(op, fa, fb, fo, wo, rnd, ovf) -> list:
    out = _sum64(op, fa, fb) + _mask("d1", "d4") + _apply64("d4", "d1", "d0")
    return out + _funnel(max(fa, fb) - fo, wo, rnd, ovf)


def _product(b_src: str) -> list:
    """D1:D3 = D0 · D6 (unsigned 32 x 32 -> 64, four MULU.W with D6's halves as the source)."""
    return [_i("move.l d0,d1", "move.l dn,dn"), _i("swap d1", "swap"),
            _i("move.w d0,d3", "move.w dn,dn"), _i(f"mulu.w {b_src},d3", "mulu.w dn,dn"),
            _i("move.w d1,d5", "move.w dn,dn"), _i(f"mulu.w {b_src},d5", "mulu.w dn,dn"),
            _i(f"swap {b_src}", "swap"),
            _i("move.w d0,d7", "move.w dn,dn"), _i(f"mulu.w {b_src},d7", "mulu.w dn,dn"),
            _i(f"mulu.w {b_src},d1", "mulu.w dn,dn"),
            # the middle terms (33 bits) into the 64-bit sum at bit 16
            _i("moveq #0,d2", "moveq"), _i("add.l d7,d5", "add.l dn,dn"),
            _i("addx.l d2,d2", "addx.l dn,dn"), _i("swap d2", "swap"), _i("swap d5", "swap"),
            _i("move.w d5,d2", "move.w dn,dn"), _i("clr.w d5", "clr.w dn"),
            _i("add.l d5,d3", "add.l dn,dn"), _i("addx.l d2,d1", "addx.l dn,dn")]


def _mul(fa, fb, fo, wo, rnd, ovf) -> list:
    out = _load_mag("in_a", "d0", "d4") + _load_mag("in_b", "d6", "d5")
    out += [_i("eor.l d5,d4", "eor.l dn,dn")] + _product("d6")
    out += [_i("", "mulu.w per one", PER_ONE_B, times=2)]     # two MULU.W per half of |b|
    out += [_i("move.l d3,d0", "move.l dn,dn")]
    return out + _funnel(fa + fb - fo, wo, rnd, ovf)


def _div(fa, fb, fo, wo, rnd, ovf) -> list:
    k = min(max(fo - fa + fb, 0), DIV_SHIFT_MAX) + 2   # two quotient bits below the point
    out = _load_mag("in_a", "d0", "d4") + _load_mag("in_b", "d6", "d5")
    out += [_i("eor.l d5,d4", "eor.l dn,dn"), _i("tst.l d6", "tst.l dn"),
            _i("bne.s 1f", "bcc taken", B_NZ), _i("", "bcc not taken", B_Z),
            # a / 0: the magnitude |a| · 2^32 saturates to the extreme of a's sign, 0 / 0 is 0
            _i("move.l d0,d1", "move.l dn,dn", B_Z), _i("moveq #0,d0", "moveq", B_Z),
            _i("bra.w 7f", "bra.w", B_Z)]           # over the division: a word displacement
    # |a| · 2^k as D1:D0 (N); its top 30 bits N >> 34 against |b|: from there the quotient
    # reaches 2^34 (an overflow: D1 is non-zero at 7); else they are the first remainder
    body = ([_i("1: moveq #0,d1", "moveq"), _i("move.l d0,d3", "move.l dn,dn")]
            + _shift("lsr", 32 - k, "d3") + [_i("or.l d3,d1", "or.l dn,dn")]
            + _shift("lsl", k, "d0") + [_i("move.l d1,d7", "move.l dn,dn")]
            + _shift("lsr", 2, "d7")
            + [_i("cmp.l d6,d7", "cmp.l dn,dn"), _i("bcc.w 7f", "bcc.w taken", Q_BIG),
               _i("", "bcc.w not taken", Q_FITS)])
    # the other 34 bits of N, then 34 passes of shift, compare, subtract (remainder D7)
    loop = ([_i("move.l d0,d3", "move.l dn,dn")] + _shift("lsr", 2, "d3")
            + _shift("lsl", 30, "d1") + [_i("or.l d3,d1", "or.l dn,dn")]
            + _shift("lsl", 30, "d0")
            + [_i("moveq #33,d3", "moveq"),
               _i("5: add.l d0,d0", "add.l dn,dn", times=34),
               _i("addx.l d1,d1", "addx.l dn,dn", times=34),
               _i("addx.l d7,d7", "addx.l dn,dn", times=34),
               _i("cmp.l d6,d7", "cmp.l dn,dn", times=34),
               _i("bcs.s 6f", "bcc taken", times=34),
               _i("", "bcc taken", PER_ONE_Q, times=-1), _i("", "bcc not taken", PER_ONE_Q),
               _i("sub.l d6,d7", "sub.l dn,dn", PER_ONE_Q), _i("addq.l #1,d0", "addq.l", PER_ONE_Q),
               _i("6: dbra d3,5b", "dbra loop", times=33), _i("", "dbra exit"),
               # the remainder, if any, as a sticky lsb: (r | -r) >> 31
               _i("move.l d7,d3", "move.l dn,dn"), _i("neg.l d3", "neg.l dn"),
               _i("or.l d7,d3", "or.l dn,dn")] + _shift("lsr", 31, "d3")
            + [_i("or.l d3,d0", "or.l dn,dn")] + _round(2, rnd) + _shift64(2))
    body += _on(Q_FITS, loop)
    return out + _on(B_NZ, body) + [_i("7:", None)] + _funnel(0, wo, rnd, ovf)


def _unary(op, fa, fo, wo, rnd, ovf) -> list:
    if op == O.I2F:
        return _load_mag("in_a", "d0", "d4") + [_i("moveq #0,d1", "moveq")] + _funnel(
            -fo, wo, rnd, ovf)
    if op == O.F2I:              # toward zero, saturated to int32 (emulator.ops F2I)
        return _load_mag("in_a", "d0", "d4") + [_i("moveq #0,d1", "moveq")] + _funnel(
            fa, 32, ZERO, SATURATE)
    out = _load_mag("in_a", "d0", "d4") + [_i("moveq #0,d1", "moveq")]
    if op == O.NEG:              # the sign flipped (0 stays 0 whatever the mask)
        out += [_i("not.l d4", "not.l dn")]
    else:                        # ABS
        out += [_i("moveq #0,d4", "moveq")]
    return out + _funnel(fa - fo, wo, rnd, ovf)


def _cmp(fa, fb) -> list:
    """-1, 0, 1: the mask of a - b (exact, 64 bits), OR'd with (t | -t) >> 31 of its bits."""
    return (_sum64(O.SUB, fa, fb) + _mask("d1", "d4")
            + [_i("or.l d1,d0", "or.l dn,dn"), _i("move.l d0,d3", "move.l dn,dn"),
               _i("neg.l d3", "neg.l dn"), _i("or.l d0,d3", "or.l dn,dn")]
            + _shift("lsr", 31, "d3")
            + [_i("or.l d4,d3", "or.l dn,dn"), _i("move.l d3,in_r", "move.l dn,abs")])


def _sincos(fa, fo, fc, rnd, index_bits) -> list:
    """The binary angle of a (x · TURN_K >> fa, mod 2^32), then the table twice (fix_sin_phase)."""
    out = _load_mag("in_a", "d0", "d4") + [_imm(TURN_K, "d6")] + _product("d6")
    out += [_i("", "mulu.w per one", times=2 * bin(TURN_K).count("1"))]   # its halves, twice
    out += [_i("move.l d3,d0", "move.l dn,dn")] + _apply64("d4", "d1", "d0")
    if fa > 0:                   # an arithmetic shift: floor of a negative angle
        if fa < 32:
            out += (_shift("lsr", fa, "d0") + _shift("lsl", 32 - fa, "d1")
                    + [_i("or.l d1,d0", "or.l dn,dn")])
        else:
            out += [_i("move.l d1,d0", "move.l dn,dn")] + _shift("asr", fa - 32, "d0")
    elif fa < 0:
        out += _shift("lsl", -fa, "d0")
    read = [_i("jsr fix_sin_phase", "jsr abs")] + routine_forms(index_bits)
    out += [_i("move.l d0,d7", "move.l dn,dn")] + read + [_i("moveq #0,d1", "moveq")]
    out += _funnel(30 - fo, 32, rnd, OVERFLOW_FREE, "in_r")
    # the MULU.W's rate once: the executor counts the ones of both reads' u in one number
    read = [i for i in read if i[3] != PER_ONE_U]
    out += [_i("move.l d7,d0", "move.l dn,dn"), _imm(1 << 30, "d5"),
            _i("add.l d5,d0", "add.l dn,dn")] + read + [_i("moveq #0,d1", "moveq")]
    return out + _funnel(30 - fc, 32, rnd, OVERFLOW_FREE, "in_s")


#: The sine's result holds ±1 (trig: fraction at most word_bits - 2): no overflow to test.
OVERFLOW_FREE = -1
#: The table-read routine (68000 assembly; each instruction's form in its comment).
SIN_SOURCE = Path(__file__).resolve().parent / "fix_sin_phase.s"
_ANNOTATED = re.compile(r"^\s+([a-z][\w.]*\s[^|]*?|[a-z][\w.]*)\s*\|\s*(.+?)\s*$")


def routine_forms(index_bits: int) -> list:
    """fix_sin_phase's instructions as ``(None, form, count, when, 1)`` from its comments.

    A comment is the form, then optionally ``/ bits N`` (a register-count shift:
    N a number, ``sh`` = 30 - index_bits or ``ush`` = sh - 16, the table's
    shifts) and ``/ per one of u`` (MULU.W by the interpolation bits).
    """
    names = {"sh": 30 - index_bits, "ush": 30 - index_bits - 16}
    out = []
    for line in SIN_SOURCE.read_text().splitlines():
        m = _ANNOTATED.match(line)
        if not m or m.group(1).endswith(":"):
            continue
        parts = [p.strip() for p in m.group(2).split(" / ")]
        form, count = parts[0], 0
        for p in parts[1:]:
            if p.startswith("bits "):
                v = p[5:].strip()
                count = names[v] if v in names else int(v)
            elif p == "per one of u":
                out.append(_i(None, "mulu.w per one", PER_ONE_U))
            else:
                raise ValueError(f"{SIN_SOURCE.name}: {line.strip()!r}: unknown note {p!r}")
        out.append(_i(None, form, ALWAYS, count))
    return out


def unsupported(op, fa=0, fb=0, fo=0, fc=0, wo=32) -> str | None:
    """Why the statement of this shape does not compute the exact result (None: it does)."""
    if op in (O.ADD, O.SUB, O.CMP):
        if abs(fa - fb) > SUM_ALIGN_MAX:
            return f"|fa - fb| = {abs(fa - fb)} > {SUM_ALIGN_MAX}"
        if op != O.CMP and abs(max(fa, fb) - fo) > SHIFT_MAX:
            return f"|max(fa, fb) - fo| > {SHIFT_MAX}"
    elif op == O.MUL and abs(fa + fb - fo) > SHIFT_MAX:
        return f"|fa + fb - fo| > {SHIFT_MAX}"
    elif op == O.DIV and not 0 <= fo - fa + fb <= DIV_SHIFT_MAX:
        return f"fo - fa + fb = {fo - fa + fb} outside 0 .. {DIV_SHIFT_MAX}"
    elif op in (O.NEG, O.ABS) and abs(fa - fo) > SHIFT_MAX:
        return f"|fa - fo| > {SHIFT_MAX}"
    elif op == O.I2F and not 0 <= fo <= SHIFT_MAX:
        return f"fo outside 0 .. {SHIFT_MAX}"
    elif op == O.F2I and not 0 <= fa <= SHIFT_MAX:
        return f"fa outside 0 .. {SHIFT_MAX}"
    elif op == O.SINCOS and not (abs(fa) <= SHIFT_MAX and fo <= 30 and fc <= 30):
        return "an angle shift beyond 63 bits or a result finer than 30 bits"
    return None


def statement(op, fa=0, fb=0, fo=0, fc=0, wo=32, rnd=NEAREST, ovf=SATURATE,
              index_bits=8) -> list:
    """The instructions of one operation: ``[(text, form, count, when, times), ...]``."""
    if op in (O.ADD, O.SUB):
        return _addsub(op, fa, fb, fo, wo, rnd, ovf)
    if op == O.MUL:
        return _mul(fa, fb, fo, wo, rnd, ovf)
    if op == O.DIV:
        return _div(fa, fb, fo, wo, rnd, ovf)
    if op == O.CMP:
        return _cmp(fa, fb)
    if op == O.SINCOS:
        return _sincos(fa, fo, fc, rnd, index_bits)
    if op in (O.NEG, O.ABS, O.I2F, O.F2I):
        return _unary(op, fa, fo, wo, rnd, ovf)
    raise ConfigError("op", "a REAL runtime opcode", O.NAMES.get(op, op))


def text(instrs) -> str:
    """The statement as the code generator takes it (``;``-separated)."""
    return "; ".join(t for t, *_ in instrs if t)
