"""smc68k sweep: SPEC validation, failed runs as rows, and an interrupted sweep resumed on a
local Dask cluster of 2 worker processes equal to an uninterrupted one."""
import json
import sys
import math

import pytest

from smc68k.hostsim.config import Config
from smc68k.tools.cli.entry import main
from smc68k.tools.studies.sweep_run import run_one
from smc68k.tools.studies.sweep_spec import parse_spec, run_key

SPEC = """
[sweep]
name = "small"
[base]
scenario.duration_s = 0.3
scenario.arith = "float64"
[[grid]]
board.dac_bits = [8, 12, 16]
scenario.payload_kg = [0, 2.0]
[[grid]]
scenario.payload_kg = [60.0]      # more than the drives hold: a run that fails
[[sample]]
n = 2
seed = 7
board.counts_per_turn = { log_uniform = [500, 16000], integer = true }
"""


def _one_line_error(capsys, argv, *words):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err, err
    return err


@pytest.mark.parametrize("text, words", [
    ("[[grid]]\nboard.dac_bitz = [8]\n", ["board.dac_bitz", "dac_bits", "period_s"]),
    ("[[grid]]\nboardd.dac_bits = [8]\n", ["grid[0]: boardd", "board.FIELD", "delay_of"]),
    ("[[grid]]\nboard.dac_bits = 8\n", ["grid[0]: board.dac_bits", "non-empty list"]),
    ("[[sample]]\nn = 3\nseed = 1\nboard.period_s = { uniform = [0.02, 0.01] }\n",
     ["board.period_s.uniform", "lo < hi"]),
    ("[[sample]]\nn = 3\nseed = 1\nboard.period_s = { log_uniform = [0, 0.01] }\n",
     ["log_uniform", "lo > 0"]),
    ("[[sample]]\nn = 3\nseed = 1\nboard.period_s = { normal = [1, 2] }\n",
     ["uniform, log_uniform, choice"]),
    ("[[sample]]\nseed = 1\nboard.period_s = { uniform = [0.01, 0.02] }\n", ["sample[0]", "n (runs)"]),
    ("[grids]\nboard.dac_bits = [8]\n", ["grids", "sweep, base, grid, sample"]),
    ("[[grid]]\nboard = [8]\n", ["board", "not the whole section"]),
    ("[[grid\n", ["SPEC", "valid TOML"]),
])
def test_spec_errors_are_one_line_and_exit_2(tmp_path, capsys, text, words):
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    _one_line_error(capsys, ["sweep", str(spec), "--out", str(tmp_path / "out")], *words)


def test_a_field_added_later_is_a_factor_without_sweep_code(monkeypatch):
    """Paths are checked against the dataclasses, so any field of them is a factor."""
    study = parse_spec({"grid": [{"board": {"gear": [30.0, 60.0]},
                                  "firmware": {"trajectory": {"times": [[0.5, 2.0, 0.5]]}}}]})
    assert study.scales == {"board.gear": "linear"}
    assert study.runs[1]["firmware.trajectory.times"] == [0.5, 2.0, 0.5]


def test_keys_name_the_configuration_not_the_spelling():
    assert run_key({"board.dac_bits": 12, "scenario.payload_kg": 2.0}) == run_key({})
    study = parse_spec({"grid": [{"board": {"dac_bits": [12, 12]}},
                                 {"scenario": {"payload_kg": [2]}}]})
    assert len(study.runs) == 1                # the paper's point, written three ways
    assert run_key({"firmware.delta": [0.1] * 3}) == parse_spec(
        {"grid": [{"firmware": {"delta": [0.1]}}]}).keys[0]


@pytest.mark.parametrize("settings, status, words", [
    ({"scenario.payload_kg": 60.0}, "config-error", ["payload_kg", "kg"]),
    ({"scenario.arith": "nope"}, "config-error", ["arith", "ffp"]),
    ({"scenario.disturbance": "abc"}, "error", ["ValueError"]),
    ({"scenario.disturbance": [[1e9, 0, 0], [0, 0, 0]], "scenario.arith": "float64"},
     "diverged", ["plant diverged at t = "]),
])
def test_a_failing_run_is_a_row_with_status_and_message(settings, status, words):
    row = run_one(Config(), dict(settings, **{"scenario.duration_s": 0.3}))
    assert row["status"] == status
    for w in words:
        assert w in row["message"]
    if status == "diverged":                   # the figures of the samples up to then
        assert row["steps"] >= 1 and math.isfinite(row["max_error_rad_j1"])
        assert row["verdict"].split(",")[0] == "divergence"
    else:
        assert math.isnan(row["max_error_rad_j1"]) and row["overruns"] == -1
        assert row["verdict"] == "no run"


@pytest.mark.parametrize("settings, verdict", [
    ({}, "ok"),
    ({"scenario.arith": "ffp", "board.period_s": 0.005}, "tracking,saturation,overruns"),
])
def test_a_row_says_whether_the_loop_controlled_the_arm_in_time(settings, verdict):
    """The status is the run's (it ran, or diverged); the verdict judges it (hostsim.verdict):
    FFP at 5 ms overruns every sample and loses the arm, yet its status is ok."""
    row = run_one(Config(), dict(settings, **{"scenario.duration_s": 1.0}))
    assert row["status"] == "ok" and row["verdict"] == verdict


def test_a_study_table_prints_each_run_s_verdict_in_the_order_of_its_value():
    """A run that ran but lost the arm or overran is not "ok" in the table: its verdict is
    printed, and the rows follow the factor's value."""
    from smc68k.tools.studies.sweep_report import judged, table_lines
    base = {"max_error_rad_j1": 0.1, "max_error_rad_j2": 0.1, "chattering_volts_j1": 0.0,
            "chattering_volts_j2": 0.0, "overruns": 0}
    rows = [dict(base, **{"board.period_s": 0.015, "status": "ok", "verdict": "ok"}),
            dict(base, **{"board.period_s": 0.005, "status": "ok", "overruns": 18,
                          "verdict": "tracking,overruns"}),
            dict(base, **{"board.period_s": 0.01, "status": "diverged", "verdict": "divergence"})]
    assert [judged(r) for r in rows] == ["ok", "FAILED tracking,overruns", "diverged"]
    lines = table_lines("board.period_s", {"ieee32": rows})
    assert [line.split()[-1] for line in lines[2:]] == ["tracking,overruns", "diverged", "ok"]
    assert lines[1].rstrip().endswith("verdict")


pytest.importorskip("distributed", reason="needs the sweep extra (dask.distributed)")
pytest.importorskip("pyarrow", reason="needs the sweep extra (pyarrow)")


def _rows(directory):
    from smc68k.tools.studies.sweep_table import read_table
    return repr(read_table(directory).to_pylist())     # nan compares equal in text


def test_interrupted_sweep_resumed_equals_an_uninterrupted_one(tmp_path, scheduler):
    from smc68k.tools.studies.sweep import run_sweep
    from smc68k.tools.studies.sweep_table import read_table
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC)
    whole = run_sweep(spec, tmp_path / "whole", scheduler=scheduler, progress=False)
    assert whole["ran"] == 9 and whole["statuses"] == {"ok": 8, "config-error": 1}
    cut = run_sweep(spec, tmp_path / "cut", scheduler=scheduler, batch=1, stop_after_parts=3,
                    progress=False)
    assert cut["ran"] == 3 and cut["stopped"] == 6
    assert len(read_table(tmp_path / "cut")) == 3
    assert main(["sweep", str(spec), "--out", str(tmp_path / "cut"), "--scheduler", scheduler]) == 2
    again = run_sweep(spec, tmp_path / "cut", scheduler=scheduler, batch=1, resume=True,
                      progress=False)
    assert again["done_before"] == 3 and again["ran"] == 6
    table = read_table(tmp_path / "cut")
    keys = table.column("key").to_pylist()
    assert len(keys) == len(set(keys)) == 9
    assert _rows(tmp_path / "cut") == _rows(tmp_path / "whole")
    failed = [r for r in table.to_pylist() if r["status"] != "ok"]
    assert [r["scenario.payload_kg"] for r in failed] == [60.0] and "kg" in failed[0]["message"]
    assert run_sweep(spec, tmp_path / "cut", scheduler=scheduler, resume=True)["ran"] == 0


def test_refused_settings_are_rows_and_exit_2_unless_kept_going(tmp_path, scheduler, capsys):
    """A grid value the configuration refuses (60 kg) is a config-error row; the sweep says
    how many at the end and exits 2, or 0 with --keep-going."""
    from smc68k.tools.studies.sweep_table import read_table
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "a"), "--scheduler", scheduler]) == 2
    err = capsys.readouterr().err
    assert "1 of 9 runs" in err and "config-error" in err and "--keep-going" in err
    assert len(read_table(tmp_path / "a")) == 9          # the table is written all the same
    assert main(["sweep", str(spec), "--out", str(tmp_path / "b"), "--scheduler", scheduler,
                 "--keep-going"]) == 0


def test_resume_refuses_another_spec(tmp_path, scheduler, capsys):
    spec = tmp_path / "a.toml"
    spec.write_text("[base]\nscenario.duration_s = 0.3\nscenario.arith = 'float64'\n"
                    "[[grid]]\nboard.dac_bits = [8]\n")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--scheduler", scheduler]) == 0
    spec.write_text(spec.read_text().replace("[8]", "[10]"))
    _one_line_error(capsys, ["sweep", str(spec), "--out", str(out), "--resume"],
                    "--resume", "sweep.json")


def test_a_local_sweep_leaves_nothing_in_the_temporary_directory(tmp_path, monkeypatch):
    """The local cluster's scratch space (dask-scratch-space and its lock files) is a
    folder of the sweep's own, removed at the end."""
    import tempfile
    from smc68k.tools.studies.sweep import run_sweep
    temp = tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setenv("TMPDIR", str(temp))             # the worker processes' too
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    spec = tmp_path / "two.toml"
    spec.write_text("[base]\nscenario.duration_s = 0.1\nscenario.arith = 'float64'\n"
                    "[[grid]]\nboard.dac_bits = [8, 12]\n")
    assert run_sweep(spec, tmp_path / "out", workers=1, progress=False)["ran"] == 2
    assert sorted(p.name for p in temp.iterdir()) == []


def test_report_draws_a_plot_per_factor(tmp_path, scheduler):
    from smc68k.tools.studies.sweep import run_sweep
    from smc68k.tools.studies.sweep_report import report
    spec = tmp_path / "small.toml"
    spec.write_text(SPEC)
    run_sweep(spec, tmp_path / "s", scheduler=scheduler, progress=False)
    paths, lines = report(tmp_path / "s")
    names = sorted(p.rsplit("/", 1)[1] for p in paths)
    assert names == ["overview.png", "sweep_board_counts_per_turn.png", "sweep_board_dac_bits.png",
                     "sweep_scenario_payload_kg.png"]
    meta = json.loads((tmp_path / "s" / "sweep.json").read_text())
    assert meta["scales"]["board.counts_per_turn"] == "log"
    assert any(line.startswith("board.dac_bits") for line in lines)


@pytest.mark.parametrize("module", ["pyarrow", "distributed"])
def test_without_the_sweep_extra_the_commands_name_it(tmp_path, capsys, monkeypatch, module):
    """No traceback when Dask or pyarrow is missing: one line naming the extra, exit 2."""
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nname = "x"\n[[grid]]\nboard.dac_bits = [8, 12]\n')
    monkeypatch.setitem(sys.modules, module, None)
    if module == "pyarrow":
        monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    _one_line_error(capsys, ["sweep", str(spec), "--out", str(tmp_path / "out")],
                    "pip install -e '.[sweep]'")
