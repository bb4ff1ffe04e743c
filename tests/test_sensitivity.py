"""``smc68k budget --sensitivity`` (tools/reports/sensitivity.py) on a small subset of its variants."""
import json
import subprocess
import sys
from dataclasses import replace

import pytest

from smc68k.emulator import formats, overheads
from smc68k.emulator import ops as O
from smc68k.emulator.program import C_OP
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import simulate
from smc68k.tools.reports import sensitivity as S


def test_the_variants_cover_codes_checks_wait_states_and_overheads():
    rows = S.variants()
    assert len(rows) == len(S.arith_names()) * 5 * len(S.BOARDS)
    shapes = {(r[1], r[2]) for r in rows}
    # the range checks only where a table is indexed
    assert ("as written", "pascal, checks off") not in shapes
    assert ("factored + ROM trajectory", "pascal, checks off") in shapes


def test_a_row_is_its_configuration_run_and_priced_from_its_parts():
    """One row against the same variant built by hand, run, and priced from the pieces of
    the budget: each operation's static worst case at the board's wait states plus the
    board's worst overhead (the handler, the logging, the idle loop's wait); observed, the
    mean of the run's steps (which hold the overheads the loop ran)."""
    (row,) = S.measure(rows=S.variants(ariths=("ffp",), shapes=("factored + ROM trajectory",),
                                       codes=("pascal, checks off",),
                                       boards=("1 wait state, interrupt + logging 6",)))
    base = Config()
    cfg = replace(base, firmware=replace(base.firmware, factored=True, trajectory_table=True),
                  scenario=replace(base.scenario, arith="ffp", code="pascal", range_checks=False),
                  board=replace(base.board, wait_states=1, interrupt=True, logging=6))
    trace = simulate(cfg)
    program = trace.program
    assert program.code_profile == "pascal-unchecked" and O.RLOAD in program.code[:, C_OP]
    per_op = overheads.op_wcet(formats.get("ffp"), program, wait_states=1)
    board = overheads.step_overhead(cfg.board, program=program)
    assert board["in_cycles"] and board["worst"] > 0
    worst = int(per_op.sum()) + int(board["worst"])
    assert row["wcet_cycles"] == worst
    assert row["observed_mean"] == float(trace.cycles.mean())
    assert row["observed_max"] == int(trace.cycles.max()) <= worst
    assert row["max_sample_rate_hz"] == pytest.approx(cfg.board.clock_hz / worst)
    assert row["min_clock_hz"] == pytest.approx(worst / cfg.board.period_s)
    assert row["fits"] == (worst <= cfg.board.budget_cycles)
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
    p = subprocess.run([sys.executable, "-m", "smc68k", "budget", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1
