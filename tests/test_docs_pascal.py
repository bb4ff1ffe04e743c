"""The Pascal page's figures (docs/explanation/pascal.md), remade by the command it names:
``smc68k pascal --compare --format json``."""
import json

import pytest

import pages
from smc68k.emulator.iss import toolchain
from smc68k.emulator.pascal import fpc
from smc68k.tools.cli.entry import main

_WHY = fpc.missing() or toolchain.missing(machine=True, libgcc=False, cc=True)


def _int(cell: str) -> int:
    return int(cell.replace(",", ""))


@pytest.fixture(scope="module")
def compared():
    if _WHY:
        pytest.skip(_WHY)
    import io
    from contextlib import redirect_stdout
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["pascal", "--compare", "--format", "json"]) == 0
    return json.loads(out.getvalue())


def test_the_codes_table(compared):
    rows = pages.table_rows(pages.section("## The D/A codes"))
    assert [r[0] for r in rows] == ["2 kg", "0 kg"]
    for payload, samples, equal, verdict in rows:
        run = compared["runs"][payload.split()[0]]
        assert (_int(samples), _int(equal)) == (run["samples"], run["equal"])
        assert verdict == ("ok" if run["verdict"]["ok"] else "FAILED")


def test_the_blocks_table(compared):
    rows = pages.table_rows(pages.section("## The clocks per block"))
    got = {b["block"]: b for b in compared["blocks"]}
    assert [r[0] for r in rows] == [b for b in got if not b.startswith("step")]
    for name, calls, fpc_mean, fpc_bound, prof_mean, prof_worst, per_call in rows:
        b = got[name]
        assert _int(calls) == b["calls"]
        assert _int(fpc_mean) == round(b["fpc_mean"]) and _int(fpc_bound) == b["fpc_bound"]
        assert _int(prof_mean) == round(b["profile_mean"])
        assert _int(prof_worst) == b["profile_worst"]
        assert _int(per_call) == round(b["per_call"])


def test_the_fit_table(compared):
    rows = pages.table_rows(pages.section("## Does the Pascal step fit 15 ms?"))
    assert len(rows) == len(compared["fit"]) == 4
    for (what, cycles, share, verdict), fit in zip(rows, compared["fit"]):
        assert _int(cycles) == fit["cycles"], what
        assert float(share) == round(fit["of_budget"], 3), what
        assert verdict == fit["verdict"].lower(), what


def test_the_readme_sentence(compared):
    """The README's two figures are the fit table's measured rows."""
    measured = {f["what"]: f["cycles"] for f in compared["fit"]}
    fpc_max = measured["FPC's code, measured (interrupt to RTE, max)"]
    profile_max = measured["--code pascal, on the same readings (max)"]
    text = " ".join(pages.README.read_text(encoding="utf-8").split())
    assert (f"Its step measures {fpc_max:,} clocks at most against `--code pascal`'s "
            f"{profile_max:,} on the same readings") in text


def test_the_figures_in_the_prose(compared):
    """The handler's own clocks, the errors block's clocks per call and the shares of the
    period left, as the page's sentences give them."""
    text = " ".join(pages.text().split())
    blocks = {b["block"]: b for b in compared["blocks"]}
    own = blocks["step (calls, entry, exit)"]["fpc_mean"]
    assert f"the handler's own code is {round(own)} clocks" in text
    assert f"within {round(blocks['errors']['per_call'])} clocks a call" in text
    left = [round(100 * (1 - f["of_budget"])) for f in compared["fit"]]
    assert f"with {left[0]} % (FPC) and {left[2]} % (the profile" in text


def test_the_shapes_table(compared):
    rows = pages.table_rows(pages.section("## The clocks per statement shape"))
    assert [r[0].strip("`") for r in rows] == [s["statement"] for s in compared["shapes"]]
    for (statement, calls, profile, fpc, difference), s in zip(rows, compared["shapes"]):
        assert calls == s["profile_statements"], statement
        assert (_int(profile), _int(fpc), int(difference)) == (s["profile"], s["fpc"],
                                                               s["difference"]), statement
