"""The fixed-point statements' clocks come from instruction forms measured on the 68000.

Without the ISS: the stored table has every form and rate the statements use and
its provenance, and a user's table (``SMC68K_COSTS``) changes the statements'
clocks (so no clock is typed into the cost model).  With the ISS: the forms are
measured again and the stored table must equal the measurement.
"""
import json

import numpy as np
import pytest

from smc68k.emulator import ops as O
from smc68k.emulator.costs import tables
from smc68k.emulator.formats.fixed import costs, forms
from smc68k.emulator.iss import toolchain

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")

SHAPES = [(O.ADD, 45, 28, 28), (O.SUB, 29, 30, 29), (O.MUL, 28, 32, 32), (O.DIV, 24, 26, 27),
          (O.CMP, 29, 29, 0), (O.I2F, 0, 0, 21), (O.F2I, 17, 0, 0), (O.NEG, 21, 0, 21),
          (O.ABS, 24, 0, 24)]


def test_table_has_every_form_and_its_provenance():
    doc = costs.load_json()
    assert set(doc["forms"]) == set(forms.FORMS) and set(doc["rates"]) == set(forms.RATES)
    for name, (setup, instr) in forms.FORMS.items():
        assert doc["forms"][name]["text"] == instr and doc["forms"][name]["cycles"] > 0
    p = doc["provenance"]
    assert p["command"].startswith("smc68k calibrate") and p["machine68k"] and p["date"]


def test_a_users_table_sets_the_statement_clocks(tmp_path, monkeypatch):
    doc = costs.load_json()
    before = [costs.cost_row(costs.statement(*s)) for s in SHAPES]
    slower = json.loads(json.dumps(doc))
    for e in list(slower["forms"].values()) + list(slower["rates"].values()):
        e["cycles"] *= 3
    (tmp_path / costs.TABLE_PATH.name).write_text(json.dumps(slower))
    monkeypatch.setenv(tables.ENV, str(tmp_path))
    after = [costs.cost_row(costs.statement(*s)) for s in SHAPES]
    for b, a, s in zip(before, after, SHAPES):
        assert np.array_equal(a, 3 * b), O.NAMES[s[0]]


@needs_iss
def test_stored_forms_equal_the_iss():
    got = forms.measure()
    doc = costs.load_json()
    stored = {n: e["cycles"] for n, e in doc["forms"].items()}
    stored.update({n: e["cycles"] for n, e in doc["rates"].items()})
    assert stored == got


# shapes (op, fa, fb, fo, fc) from the paper's program and around it: both alignments of a
# sum, left and right rescaling, a product beyond 32 bits of shift, a quotient, the sine
ISS_SHAPES = [(O.ADD, 45, 28, 28, 0), (O.ADD, 29, 29, 35, 0), (O.SUB, 24, 30, 24, 0),
              (O.SUB, 29, 28, 28, 0), (O.MUL, 28, 32, 32, 0), (O.MUL, 21, 45, 36, 0),
              (O.MUL, 30, 32, 34, 0), (O.MUL, 20, 20, 8, 0), (O.DIV, 24, 26, 27, 0),
              (O.DIV, 28, 28, 29, 0), (O.NEG, 21, 0, 21, 0), (O.ABS, 24, 0, 20, 0),
              (O.CMP, 29, 31, 0, 0), (O.I2F, 0, 0, 21, 0), (O.F2I, 17, 0, 0, 0),
              (O.SINCOS, 29, 0, 29, 29), (O.SINCOS, 39, 0, 30, 28)]
EDGES = [0, 1, -1, 2**31 - 1, -2**31, 3, -7, 1 << 20, -(1 << 27)]


def _iss_cases(seed):
    rng = np.random.default_rng(seed)
    rand = [int(v) for v in rng.integers(-2**31, 2**31, 12)]
    small = [int(v) >> int(s) for v, s in zip(rng.integers(-2**31, 2**31, 12),
                                             rng.integers(0, 31, 12))]
    xs = EDGES + rand + small
    return [(x, xs[(i * 7 + 3) % len(xs)]) for i, x in enumerate(xs)]


def _board_for(unit, instrs):
    from smc68k.emulator.iss import target
    body = ["\t" + t for t in costs.text(instrs).split("; ")]
    src = "\n".join(["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_r, in_s",
                     "in_a:\t.long 0", "in_b:\t.long 0", "in_r:\t.long 0", "in_s:\t.long 0",
                     "\t.text", "\t.globl st", "st:"] + body + ["\trts"]) + "\n"
    img = toolchain.assemble(unit.runtime_sources() + [("st.s", src)])
    return img, target.Board(img)


def _signed(v):
    v &= 0xFFFFFFFF
    return v - (1 << 32) if v >> 31 else v


@needs_iss
@pytest.mark.parametrize("rounding", ["nearest", "floor", "zero", "even"])
@pytest.mark.parametrize("overflow", ["saturate", "wrap"])
def test_statements_compute_and_cost_what_the_executor_says(rounding, overflow):
    """Each statement of the exact code on the ISS: its result words equal the executor's
    kernel and its clocks (final RTS excluded) equal the kernel's, on edge and seeded
    operands (the native code: tests/test_fixed_native.py)."""
    from smc68k.emulator.formats.fixed import unit as U
    from smc68k.emulator.formats.fixed.specialize import OVERFLOW, ROUNDING

    unit = U.FixedFormat(rounding=rounding, overflow=overflow, code="exact")
    rts = costs.clocks()["rts"]
    bad = []
    for shape in ISS_SHAPES:
        op, fa, fb, fo, fc = shape
        if op == O.DIV and overflow == "wrap":
            continue                 # not a 68000 statement (unit._check_68000_form)
        table = np.zeros((300, U.N_COLS), np.int64)
        table[:len(unit.sine.entries), U.SINE] = unit.sine.entries
        table[0, U.P_INDEX], table[0, U.P_QUARTER], table[0, U.P_TF] = (
            unit.sine.index_bits, 1, unit.sine.frac_bits)
        k = 7
        instrs = unit.fill_row(table, k, (op, 32, fa, 32, fb, 32, fo, 32, fc, ROUNDING[rounding],
                                          OVERFLOW[overflow], True, None, None))
        img, board = _board_for(unit, instrs)
        for x, y in _iss_cases(hash(shape) % 2**32):
            if op == O.SINCOS:
                x = x >> 2              # |angle| within the phase's 2^32 bound (trig)
            r = board.call("st", memory={"in_a": x, "in_b": y})
            w, i, second, cy, _ = U.real_op(table, k, op, x, y, x)
            want = i if op in (O.CMP, O.F2I) else w
            got = (_signed(board.r32(img.address("in_r"))), _signed(board.r32(img.address("in_s"))),
                   r.cycles - rts)
            if got != (want, second if op == O.SINCOS else 0, cy):
                bad.append((O.NAMES[op], shape, x, y, got, (want, second, cy)))
    assert not bad, bad[:5]
