"""``smc68k budget --sensitivity`` (tools/sensitivity.py) on a small subset of its variants."""
import json
import subprocess
import sys

import pytest

from tools import sensitivity as S
from tools.budget import budget_report


def test_the_variants_cover_codes_checks_wait_states_and_overheads():
    rows = S.variants()
    assert len(rows) == len(S.ARITHS) * 5 * len(S.BOARDS)
    shapes = {(r[1], r[2]) for r in rows}
    # the range checks only where a table is indexed
    assert ("as written", "pascal, checks off") not in shapes
    assert ("factored + ROM trajectory", "pascal, checks off") in shapes


def test_a_row_is_the_budget_of_its_configuration():
    rows = S.variants(ariths=("ffp",), shapes=("factored + ROM trajectory",),
                      codes=("pascal, checks off",), boards=("1 wait state, interrupt + logging 6",))
    (row,) = S.measure(rows=rows)
    from hostsim.config import Config
    base = Config()
    cfg = S._config(base, "ffp", "factored + ROM trajectory", "pascal", False, 1, True, 6)
    d = budget_report(cfg).data
    assert row["wcet_cycles"] == d["wcet_cycles"] and row["observed_mean"] == d["observed"]["mean"]
    assert row["max_sample_rate_hz"] == pytest.approx(cfg.board.clock_hz / d["wcet_cycles"])
    assert row["min_clock_hz"] == pytest.approx(d["wcet_cycles"] / cfg.board.period_s)
    assert row["fits"] == (d["wcet_cycles"] <= cfg.board.budget_cycles)
    assert "1 wait state(s)" in row["assumed"] and "logging 6" in row["assumed"]
    # each assumption adds cycles: the same row with none of them costs less
    (plain,) = S.measure(rows=S.variants(ariths=("ffp",), shapes=("factored + ROM trajectory",),
                                         codes=("pascal, checks off",), boards=("none",)))
    assert plain["wcet_cycles"] < row["wcet_cycles"]
    assert plain["observed_mean"] < row["observed_mean"]


def test_the_report_renders_in_every_format():
    rows = S.measure(rows=S.variants(ariths=("ffp",), shapes=("as written",), codes=("gcc",),
                                     boards=("none", "1 wait state")))
    rep = S.report(rows)
    md = rep.render("markdown")
    assert md.count("| FFP |") == 2 and "fits from (MHz)" in md
    assert json.loads(rep.render("json"))["rows"][1]["wait_states"] == 1
    assert "FFP" in rep.render("text")


@pytest.mark.parametrize("args", [["--sensitivity", "--trace", "x.npz"],
                                  ["--sensitivity", "--format", "yaml"]])
def test_cli_errors_exit_2_one_line(args):
    p = subprocess.run([sys.executable, "-m", "tools.cli", "budget", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1
