"""The native fixed-point statements on the 68000: every shape computes and costs what the
executor's kernel says.

Each statement :mod:`emulator.formats.fixed.native` emits is assembled and run on the
instruction-level 68000 with edge and seeded operands; its result words (in the bits of
the result's word) and its clocks must equal :func:`emulator.formats.fixed.unit.real_op`
on the same words.  The shapes cover every kind of statement with 16- and 32-bit words
mixed, left and right rescaling, constants folded into immediates, every rounding mode,
with and without saturation, and operands at the ends of their words.  Without the
cross toolchain and machine68k the tests skip with the reason.
"""
import numpy as np
import pytest

from smc68k.emulator import ops as O
from smc68k.emulator.formats.fixed import native
from smc68k.emulator.formats.fixed import unit as U
from smc68k.emulator.formats.fixed.costs import clocks, text
from smc68k.emulator.formats.fixed.specialize import OVERFLOW, ROUNDING
from smc68k.emulator.iss import toolchain

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")


def _shapes(rnd, sat, seed):
    """(op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb) drawn around the paper's
    program: fraction lengths a word's width apart at most, a few constants."""
    rng = np.random.default_rng(seed)
    ovf = OVERFLOW["saturate" if sat else "wrap"]
    out = []

    def frac(w):
        return int(w - 1 - rng.integers(-2, 9))

    def const(w, f):
        return int(rng.integers(-(1 << (w - 1)), 1 << (w - 1))) if rng.random() < 0.25 else None

    for op in (O.ADD, O.SUB, O.MUL, O.DIV, O.CMP, O.NEG, O.ABS, O.I2F, O.F2I):
        for wa in (16, 32):
            for wb in (16, 32):
                for wo in (16, 32):
                    for _ in range(2):
                        fa, fb, fo = frac(wa), frac(wb), frac(wo)
                        if op in (O.ADD, O.SUB) and rng.random() < 0.3:
                            fb, wb, fo, wo = fa, wa, fa, wa       # the aligned forms
                        ca = const(wa, fa) if op in (O.ADD, O.SUB, O.MUL, O.CMP) else None
                        cb = const(wb, fb) if op in (O.ADD, O.SUB, O.MUL, O.CMP) else None
                        if op == O.I2F:
                            fo = int(rng.integers(-4, 20))
                        out.append((op, wa, fa, wb, fb, wo, fo, 16, 0, rnd, ovf, sat, ca, cb))
    for wa in (16, 32):
        for wo in (16, 32):
            fa = frac(wa)
            out.append((O.SINCOS, wa, fa, 16, 0, wo, wo - 2, wo, wo - 3, rnd, ovf, sat, None,
                        None))
    return out


def _words(w, rng, n):
    lo, hi = -(1 << (w - 1)), (1 << (w - 1)) - 1
    edges = [0, 1, -1, hi, lo, hi - 1, lo + 1, 2, -2, 1 << (w // 2), -(1 << (w - 2))]
    rand = [int(v) for v in rng.integers(lo, hi + 1, n)]
    small = [int(v) >> int(s) for v, s in zip(rng.integers(lo, hi + 1, n),
                                             rng.integers(0, w - 1, n))]
    return edges + rand + small


def _operands(shape, rng):
    op, wa, fa, wb, fb, *_, ca, cb = shape
    xs = [ca] if ca is not None else _words(wa, rng, 10)
    ys = [cb] if cb is not None else _words(wb, rng, 10)
    pairs = [(x, ys[(i * 7 + 3) % len(ys)]) for i, x in enumerate(xs)]
    pairs += [(xs[(i * 5 + 1) % len(xs)], y) for i, y in enumerate(ys)]
    return pairs


def _image(unit, shapes):
    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_r, in_s", "in_a:\t.long 0",
             "in_b:\t.long 0", "in_r:\t.long 0", "in_s:\t.long 0", "\t.text"]
    table = np.zeros((max(300, len(shapes) + 1), U.N_COLS), np.int64)
    table[:len(unit.sine.entries), U.SINE] = unit.sine.entries
    table[0, U.P_INDEX], table[0, U.P_QUARTER], table[0, U.P_TF] = (
        unit.sine.index_bits, 1, unit.sine.frac_bits)
    for k, shape in enumerate(shapes, start=1):
        instrs = unit.fill_row(table, k, shape)
        lines += [f"\t.globl st{k}", f"st{k}:"] + ["\t" + t for t in text(instrs).split("; ")]
        lines += ["\trts"]
    img = toolchain.assemble(unit.runtime_sources() + [("st.s", "\n".join(lines) + "\n")])
    return img, table


def _signed(v, bits):
    v &= (1 << bits) - 1
    return v - (1 << bits) if v >> (bits - 1) else v


@needs_iss
@pytest.mark.parametrize("rounding", ["nearest", "floor", "zero", "even"])
@pytest.mark.parametrize("sat", [True, False])
def test_native_statements_compute_and_cost_what_the_executor_says(rounding, sat):
    from smc68k.emulator.iss import target

    unit = U.FixedFormat(rounding=rounding, overflow="saturate" if sat else "wrap")
    rnd = ROUNDING[rounding]
    shapes = _shapes(rnd, sat, seed=rnd * 2 + sat)
    img, table = _image(unit, shapes)
    board = target.Board(img)
    rts = clocks()["rts"]
    rng = np.random.default_rng(99)
    bad, runs = [], 0
    for k, shape in enumerate(shapes, start=1):
        op, wa, fa, wb, fb, wo, fo, wc, fc = shape[:9]
        for x, y in _operands(shape, rng):
            r = board.call(f"st{k}", memory={"in_a": x & 0xFFFFFFFF, "in_b": y & 0xFFFFFFFF,
                                             "in_r": 0, "in_s": 0})
            runs += 1
            w, i, second, cy, _ = U.real_op(table, k, op, x, y, x)
            want = i if op in (O.CMP, O.F2I) else w
            bits = 32 if op in (O.CMP, O.F2I) else wo
            got = (_signed(board.r32(img.address("in_r")), bits),
                   _signed(board.r32(img.address("in_s")), wc) if op == O.SINCOS else 0,
                   r.cycles - rts)
            if got != (want, second if op == O.SINCOS else 0, cy):
                bad.append((O.NAMES[op], shape, x, y, got, (want, second, cy)))
    assert runs > 2000
    assert not bad, f"{len(bad)} of {runs}: {bad[:4]}"


def test_every_kind_of_statement_is_drawn():
    kinds = {int(native.shape(*s[:9], s[9], s[11], 8, s[12], s[13])[1][native.P_KIND])
             for s in _shapes(ROUNDING["nearest"], True, 0)}
    assert kinds == set(range(1, len(native.KINDS) + 1))


def test_floor_and_wrap_cost_less_than_nearest_and_saturate():
    """The rounding and the checks are code: a 16-bit product without them is cheaper."""
    def worst(rnd, sat):
        instrs, _ = native.shape(O.MUL, 16, 12, 16, 12, 16, 11, rnd=ROUNDING[rnd], sat=sat)
        return native.worst_clocks(instrs)
    assert worst("floor", False) < worst("nearest", False) < worst("nearest", True)


def test_a_16_bit_statement_uses_word_variables_and_muls():
    instrs, _ = native.shape(O.MUL, 16, 12, 16, 12, 16, 11)
    t = text(instrs)
    assert "muls.w in_b+2,d0" in t and "move.w in_a+2,d0" in t and "move.w d0,in_r+2" in t
    assert "move.l" not in t.replace("move.l d0,d1", "")
