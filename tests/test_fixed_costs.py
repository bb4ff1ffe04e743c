"""The fixed-point statements' clocks come from instruction forms measured on the 68000.

Without the ISS: the stored table has every form and rate the statements use and
its provenance, and a user's table (``SMC68K_COSTS``) changes the statements'
clocks (so no clock is typed into the cost model).  With the ISS: the forms are
measured again and the stored table must equal the measurement.
"""
import json

import numpy as np
import pytest

from emulator import ops as O
from emulator.costs import tables
from emulator.formats.fixed import costs, forms
from emulator.iss import toolchain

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


@needs_iss
def test_a_statement_shape_costs_what_the_iss_counts():
    """The ADD statement (no data-dependent part but the saturation branch) as one routine:
    its measured clocks equal its cost row on the no-overflow path."""
    from emulator.iss import target

    instrs = costs.statement(O.ADD, 29, 30, 29)
    src = "\n".join(["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_r",
                     "in_a:\t.long 0", "in_b:\t.long 0", "in_r:\t.long 0", "\t.text",
                     "\t.globl st", "st:"] + ["\t" + t for t in costs.text(instrs).split("; ")]
                    + ["\trts"]) + "\n"
    # numeric local labels of GNU as: "1:" may repeat; the text uses forward ones only
    img = toolchain.assemble([("st.s", src)])
    r = target.Board(img).call("st", memory={"in_a": 3 << 20, "in_b": 5 << 20})
    row = costs.cost_row(instrs)
    want = row[costs.ALWAYS] + row[costs.A_POS] + row[costs.B_POS] + row[costs.R_POS] \
        + row[costs.NOVF]
    assert r.cycles - forms_rts() == want


def forms_rts() -> int:
    return costs.clocks()["rts"]
