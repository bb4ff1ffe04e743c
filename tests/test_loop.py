"""The closed loop: it tracks, it is deterministic, it stops cleanly when the plant diverges."""
import json

import numpy as np
import pytest

from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import ARRAYS, Trace
from smc68k.tools.cli.entry import main


@pytest.mark.parametrize("arith", ["float64", "ffp"])
@pytest.mark.parametrize("payload", [0.0, 2.0])
def test_paper_experiment_tracks(payload, arith):
    """Measured max |e|: float64 0.030-0.047 rad; ffp (its 8 ms write delay included) 0.058-0.083."""
    tr = simulate(payload_kg=payload, arith=arith)
    s = tr.summary()
    assert tr.status == "ok" and tr.steps == 267 and tr.overruns == 0
    assert max(s["max_error_rad"]) < 0.12
    assert max(s["rms_error_rad"]) < 0.06
    assert np.all(np.abs(tr.error[-20:]) < 0.1)    # holding at the end, not drifting away
    assert s["dac_saturations"] == [0, 0]


def test_same_configuration_gives_identical_traces():
    a, b = simulate(payload_kg=2.0), simulate(payload_kg=2.0)
    for name in ARRAYS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    c = simulate(payload_kg=0.0)
    assert not np.array_equal(a.q, c.q)


def test_payload_change_mid_run_takes_effect_at_a_tick():
    base = simulate(payload_kg=0.0)
    changed = simulate(payload_kg=0.0, payload_changes=((2.0, 2.0),))
    k = int(np.argmax(base.t >= 2.0))
    assert np.array_equal(base.q[: k + 1], changed.q[: k + 1])
    assert not np.array_equal(base.q[k + 2:], changed.q[k + 2:])


def test_diverging_plant_stops_with_time_and_state_and_keeps_the_trace(tmp_path):
    tr = simulate(Config(scenario=Scenario(disturbance=((1e9, 0, 0), (0, 0, 0)))))
    assert tr.status.startswith("plant diverged at t = ")
    assert "q = (" in tr.status and 0 < tr.steps < 267
    assert np.all(np.isfinite(tr.final_state))            # the last finite state, as promised
    np.testing.assert_array_equal(tr.final_state[:2], tr.q[-1])


def test_cli_diverging_run_says_when_exits_1_and_writes_the_trace(tmp_path, capsys):
    rc = main(["run", "--arith", "float64", "--disturbance", "1e9,0,0,0,0,0", "--out", str(tmp_path)])
    cap = capsys.readouterr()
    assert rc == 1 and "plant diverged at t = " in cap.err
    kept = Trace.load(tmp_path / "trace.npz")
    assert 0 < kept.steps < 267 and kept.status.startswith("plant diverged")


def test_trace_round_trips_without_pickle(tmp_path):
    tr = simulate(duration_s=0.3)
    tr.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    for name in ARRAYS:
        assert np.array_equal(getattr(tr, name), getattr(back, name))
    assert back.meta["arith"] == tr.meta["arith"]


@pytest.mark.parametrize("argv, name", [
    (["run", "--period", "-0.01"], "period_s"),
    (["run", "--payload", "-1"], "payload_kg"),
    (["run", "--delta", "0"], "delta[0]"),
    (["run", "--counts-per-turn", "0"], "--counts-per-turn"),
    (["run", "--segment-times", "1,0.5,-2"], "trajectory.times[2]"),
    (["run", "--duration", "0"], "duration_s"),
])
def test_bad_input_is_one_line_exit_2(argv, name, capsys):
    try:
        rc = main(argv)
    except SystemExit as exc:          # refused by the parser itself (an option's range)
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and name in err[0] and "must be" in err[0]


def test_run_json_has_the_documented_keys(capsys):
    assert main(["run", "--json", "--duration", "1"]) == 0
    s = json.loads(capsys.readouterr().out)
    for key in ("payload_kg", "steps", "max_error_rad", "rms_error_rad", "max_abs_volts",
                "dac_saturations", "chattering_codes"):
        assert key in s
    assert len(s["max_error_rad"]) == 2 and s["payload_kg"] == 2.0


def test_unwritable_trace_folder_is_refused_before_the_run(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["run", "--duration", "0.5", "--out", str(blocker / "sub")]) == 2
    cap = capsys.readouterr()
    err = cap.err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and "not the existing file" in err[0]
    assert cap.out == ""               # refused before the simulation, nothing to print


def test_arm_started_off_home_is_seen_where_it_is():
    off = (0.05, -0.08)
    tr = simulate(payload_kg=2.0, arith="float64", initial_offset=off, duration_s=1.0)
    start = np.array(tr.q[0])
    assert np.all(np.abs(tr.theta_fw[0] - start) < 1e-4)       # within a count
    assert np.allclose(tr.error[0], off, atol=1e-12)
    assert tr.status == "ok" and np.all(np.abs(tr.error[-5:]) < 0.1)


def test_simulate_rejects_unknown_keywords():
    from smc68k.emulator.errors import ConfigError
    with pytest.raises(ConfigError, match="payload: must be a Scenario field"):
        simulate(payload=2.0)
