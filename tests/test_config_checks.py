"""Validation at the door (ranges, memory, payload), the warnings, the verdict, paths, progress."""
import io
import math

import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.peripherals import BoardConfig
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim import checks
from smc68k.hostsim.config import (TRACE_BYTES_PER_SAMPLE, TRACE_LIMIT_BYTES, PROBE_COLUMNS, Config,
                                   Scenario, holding_payload_kg)
from smc68k.hostsim.verdict import Thresholds, verdict
from smc68k.tools.cli.entry import main


# --- ranges ---------------------------------------------------------------------------------
@pytest.mark.parametrize("field, value", [
    ("clock_hz", 1), ("clock_hz", 30), ("clock_hz", 1e14), ("period_s", 1e-9), ("period_s", 2.0),
    ("counts_per_turn", 3), ("counts_per_turn", 2**31 // 60 + 1), ("counts_per_turn", 2000.0),
    ("gear", 0.5), ("dac_volts", 100.0), ("clock_hz", float("nan")),
])
def test_board_numbers_outside_their_range_are_refused(field, value):
    with pytest.raises(ConfigError, match=rf"^{field}: must be"):
        BoardConfig(**{field: value})


def test_every_board_in_range_has_at_least_one_cycle_per_period():
    slowest = BoardConfig(clock_hz=1e5, period_s=1e-5)
    assert slowest.budget_cycles >= 1


def test_a_run_shorter_than_a_period_is_refused():
    with pytest.raises(ConfigError, match="duration_s: must be at least one sample period"):
        Config(scenario=Scenario(duration_s=1e-300))


# --- memory ---------------------------------------------------------------------------------
def test_trace_bound_covers_what_a_run_holds():
    from smc68k.hostsim.simulate import simulate
    cfg = Config(scenario=Scenario(duration_s=0.3, arith="float64"))
    tr = simulate(cfg)
    assert len(tr.program.probes) <= PROBE_COLUMNS
    held = sum(getattr(tr, k).nbytes for k in ("t", "ticks", "q", "qdot", "qd", "error",
                                               "counts", "codes", "volts", "cycles"))
    held += sum(v.nbytes for v in tr.probes.values())
    assert tr.steps == cfg.n_samples() and held <= cfg.trace_bytes(len(tr.program.probes))


def test_a_trace_beyond_the_limit_is_refused_with_its_size():
    limit_samples = TRACE_LIMIT_BYTES // TRACE_BYTES_PER_SAMPLE
    period = BoardConfig().period_s
    Config(scenario=Scenario(duration_s=(limit_samples - 1) * period))          # just fits
    with pytest.raises(ConfigError, match=r"would need 66,666,666,667 samples, 49.5 TiB"):
        Config(scenario=Scenario(duration_s=1e9))


def test_a_rom_trajectory_beyond_the_68000s_address_space_is_refused():
    from smc68k.firmware.config import Trajectory434
    fw = FirmwareConfig(trajectory_table=True, trajectory=Trajectory434(times=(10.0, 10.0, 10.0)))
    Config(firmware=fw)
    with pytest.raises(ConfigError, match="16 MiB"):
        Config(firmware=fw, board=BoardConfig(period_s=1e-5))


# --- payload --------------------------------------------------------------------------------
def test_the_heaviest_payload_needs_full_scale_to_hold_the_arm_out():
    """At the limit, h3 times the gravity torque of the stretched-out arm is the D/A's full
    scale on the weaker joint (Table I/III numbers written out here)."""
    cfg = Config()
    kg = holding_payload_kg(cfg.arm, cfg.board)
    a = cfg.arm
    g1 = (a.m1 * a.lc1 + (a.m2 + kg) * a.L1) * a.g
    g2 = (a.m2 * a.lc2 + kg * a.L2) * a.g
    volts = [a.h3[0] * (g1 + g2), a.h3[1] * g2]
    assert max(volts) == pytest.approx(cfg.board.dac_volts, rel=1e-12)
    with pytest.raises(ConfigError, match="payload_kg: must be from 0 to 49.7 kg"):
        Config(scenario=Scenario(payload_kg=kg * 1.001))
    with pytest.raises(ConfigError, match=r"payload_changes\[0\].kg"):
        Config(scenario=Scenario(payload_changes=((1.0, 1e6),)))


@pytest.mark.parametrize("bad", [-1.0, -1e-9, math.nan, -math.inf, math.inf, "heavy", None])
def test_a_payload_out_of_range_is_told_both_limits(bad):
    """Below zero or not a number, as above the limit: one message with the whole range
    (it was "a finite number >= 0", the upper limit only when that was passed)."""
    with pytest.raises(ConfigError, match=r"^payload_kg: must be from 0 to 49.7 kg") as e:
        Config(scenario=Scenario(payload_kg=bad))
    assert e.value.name == "payload_kg"
    with pytest.raises(ConfigError, match=r"^payload_changes\[1\].kg: must be from 0 to 49.7 kg"):
        Config(scenario=Scenario(payload_changes=((1.0, 2.0), (2.0, bad))))


def test_the_payloads_limits_themselves_are_allowed():
    cfg = Config()
    top = holding_payload_kg(cfg.arm, cfg.board)
    for kg in (0, 0.0, top):
        assert Config(scenario=Scenario(payload_kg=kg, payload_changes=((1.0, kg),)))


def test_with_the_electrics_the_amplifiers_limits_bound_the_payload_too():
    """At rest a drive holds Kt N i, i = min(gain v, amp volts) / R at most the current
    limit: with limits that do not bind it is the rigid drive's payload; a current limit
    lowers it, and a payload above it is refused naming the limits."""
    from smc68k.hostsim.drive import DriveParams
    cfg = Config()
    rigid = holding_payload_kg(cfg.arm, cfg.board)
    loose = DriveParams(electrics=True, amp_volts=1000.0, current_limit_a=1000.0)
    assert holding_payload_kg(cfg.arm, cfg.board, loose) == pytest.approx(rigid, rel=1e-12)
    tight = DriveParams(electrics=True, current_limit_a=5.0)
    kg = holding_payload_kg(cfg.arm, cfg.board, tight)
    assert 0 < kg < holding_payload_kg(cfg.arm, cfg.board, DriveParams(electrics=True)) < rigid
    Config(drive=tight, scenario=Scenario(payload_kg=kg * 0.999))
    with pytest.raises(ConfigError, match="120 V and 5 A"):
        Config(drive=tight, scenario=Scenario(payload_kg=kg * 1.001))


# --- warnings -------------------------------------------------------------------------------
def test_the_papers_configuration_has_no_warning():
    assert checks.config_warnings(Config()) == []
    assert checks.config_warnings(Config(scenario=Scenario(payload_kg=0.0))) == []


@pytest.mark.parametrize("kwargs, words", [
    ({"scenario": Scenario(payload_changes=((99.0, 1.0),))}, "never applies"),
    ({"scenario": Scenario(payload_changes=((3.995, 1.0),))}, "never applies"),  # after tick 266
    ({"scenario": Scenario(duration_s=1e-2)}, "ends before the 0.5-s transient"),
    ({"board": BoardConfig(counts_per_turn=100)}, "use at least 140"),
    ({"board": BoardConfig(counts_per_turn=2**24)}, "wrap"),
    ({"scenario": Scenario(disturbance=((400.0, 0.0, 0.0), (0.0, 0.0, 0.0)))}, "saturation"),
    ({"scenario": Scenario(disturbance=((0.0, 1.0, 300.0), (0.0, 0.0, 0.0)))}, "Nyquist"),
])
def test_each_warning_fires_on_its_case(kwargs, words):
    found = checks.config_warnings(Config(**kwargs))
    assert len(found) == 1 and words in found[0], found


def test_a_payload_change_that_lands_gives_no_warning():
    assert checks.config_warnings(Config(scenario=Scenario(payload_changes=((3.99, 1.0),)))) == []


def test_eq37_warning_follows_the_papers_inequality_with_the_payload():
    """β̂_i >= (1 + δ_i/ε_i)|α_i| with the rigid-body η = m2 L1 lc2 + mp L1 L2 binding first:
    it holds up to mp = (β̂_3 / 1.5 - m2 L1 lc2) / (L1 L2)."""
    a, fw = Config().arm, FirmwareConfig()
    factor = 1 + fw.delta[2] / fw.epsilon[2]
    limit = (fw.beta_hat[2] / factor - a.m2 * a.L1 * a.lc2) / (a.L1 * a.L2)
    below = checks.config_warnings(Config(scenario=Scenario(payload_kg=limit * 0.999)))
    above = checks.config_warnings(Config(scenario=Scenario(payload_kg=limit * 1.001)))
    assert below == [] and len(above) == 1 and "Eq. 37" in above[0]
    changed = Scenario(payload_kg=0.0, payload_changes=((1.0, limit * 1.01),))
    assert any("Eq. 37" in w for w in checks.config_warnings(Config(scenario=changed)))


def test_cli_prints_warnings_as_lines_and_still_runs(capsys):
    rc = main(["run", "--arith", "float64", "--duration", "0.3", "--payload-change", "99:1",
               "--payload", "5"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 0 and len(err) == 3 and all(ln.startswith("smc68k run: warning: ") for ln in err)


def test_a_step_longer_than_the_period_is_warned_of_in_cycles():
    """After the run: the longest step against the period's cycles, warned of only when it
    does not fit (a step of exactly the period fits)."""
    cfg = Config()                                  # 8 MHz x 15 ms: 120,000 cycles
    ran = {"steps": 10, "overruns": 0, "cycles": {"min": 1, "mean": 90_000.0, "max": 120_000}}
    assert checks.overrun_warnings(cfg, ran) == []
    ran = {"steps": 10, "overruns": 3, "cycles": {"min": 1, "mean": 100_500.4, "max": 120_001}}
    text, = checks.overrun_warnings(cfg, ran)
    assert ("a step takes 100,500 cycles on average and 120,001 at most, more than the "
            "120,000 cycles of the 15-ms period at 8 MHz: 3 of 10 samples overran") in text


# --- verdict --------------------------------------------------------------------------------
def _summary(**changes):
    s = {"steps": 100, "status": "ok", "max_error_rad": [0.05, 0.08], "dac_saturations": [0, 3],
         "overruns": 0}
    s.update(changes)
    return s


@pytest.mark.parametrize("changes, failed", [
    ({}, []),
    ({"status": "plant diverged at t = 0.3 s"}, ["divergence"]),
    ({"max_error_rad": [0.05, 0.21]}, ["tracking"]),
    ({"max_error_rad": [float("nan"), 0.0]}, ["tracking"]),
    ({"dac_saturations": [6, 0]}, ["saturation"]),
    ({"overruns": 1}, ["overruns"]),
    ({"overruns": 68, "dac_saturations": [59, 52], "max_error_rad": [11.2, 9.6]},
     ["tracking", "saturation", "overruns"]),
])
def test_verdict_names_each_failed_check(changes, failed):
    v = verdict(_summary(**changes))
    assert v["failed"] == failed and v["ok"] == (not failed)


def test_verdict_thresholds_are_the_users():
    assert verdict(_summary(overruns=3), Thresholds(max_overruns=3))["ok"]
    assert not verdict(_summary(), Thresholds(max_error_rad=0.07))["ok"]
    assert verdict(_summary(dac_saturations=[0, 5]), Thresholds(max_saturation_share=0.05))["ok"]
    with pytest.raises(ConfigError, match="max_saturation_share"):
        Thresholds(max_saturation_share=1.5)


def test_run_json_has_the_verdict_and_check_makes_it_the_exit_status(capsys):
    import json
    base = ["run", "--arith", "float64", "--duration", "1"]
    assert main(base + ["--json"]) == 0
    v = json.loads(capsys.readouterr().out)["verdict"]
    assert v["ok"] and v["failed"] == [] and set(v["checks"]) == {"divergence", "tracking",
                                                                    "saturation", "overruns"}
    assert main(base + ["--max-error", "0.001"]) == 0            # without --check: as before
    assert "verdict: FAILED tracking" in capsys.readouterr().out
    assert main(base + ["--check"]) == 0
    capsys.readouterr()
    assert main(base + ["--check", "--max-error", "0.001", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["verdict"]["failed"] == ["tracking"]


def test_default_run_text_output_has_no_verdict_line(capsys):
    assert main(["run", "--arith", "float64", "--duration", "1"]) == 0
    assert "verdict" not in capsys.readouterr().out


# --- paths ----------------------------------------------------------------------------------
def test_paths_are_checked_and_named(tmp_path):
    from smc68k.tools.cli.paths import writable_dir, writable_file
    assert writable_dir(tmp_path / "a" / "b", "--out") == str(tmp_path / "a" / "b")
    assert (tmp_path / "a" / "b").is_dir() and list((tmp_path / "a" / "b").iterdir()) == []
    (tmp_path / "f").write_text("x")
    with pytest.raises(ConfigError, match="^--out: must be a folder"):
        writable_dir(tmp_path / "f" / "x", "--out")
    with pytest.raises(ConfigError, match="^--json-out: must be a file path, not a folder"):
        writable_file(tmp_path, "--json-out")
    assert writable_file(tmp_path / "new" / "t.json", "--out").endswith("t.json")
    assert not (tmp_path / "new" / "t.json").exists()


# --- progress -------------------------------------------------------------------------------
class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_draws_only_on_a_terminal_and_when_enabled(monkeypatch):
    from smc68k.tools.cli import progress
    pipe = io.StringIO()
    monkeypatch.setattr("sys.stderr", pipe)
    with progress.progress_bar(10, "quiet") as advance:
        advance(10)
    assert pipe.getvalue() == ""
    term = _Terminal()
    monkeypatch.setattr("sys.stderr", term)
    with progress.progress_bar(10, "json", enabled=False) as advance:
        advance(10)
    assert term.getvalue() == ""
    with progress.progress_bar(4, "counting") as advance:
        for _ in range(4):
            advance()
    assert "counting" in term.getvalue() and "4/4" in term.getvalue()


@pytest.mark.skipif(__import__("smc68k.emulator.iss.toolchain", fromlist=["missing"]).missing(libgcc=False)
                    is not None, reason="needs the m68k toolchain and machine68k")
def test_verify_ffp_advances_once_per_case():
    from smc68k.tools.checks import verify_ffp
    seen = []
    out = verify_ffp.verify(samples=3, routines=("neg", "i2f"), advance=seen.append)
    assert len(seen) == verify_ffp.case_count(3, ("neg", "i2f"))
    assert len(seen) == sum(s["cases"] for s in out.values())



def test_epsilon_option_enters_only_eq37s_check(capsys):
    """``--epsilon`` is Eq. 37's ε: a larger one lifts the warning of a wide boundary layer,
    and the run (which the law computes without ε) is the same, code for code."""
    import json
    args = ["run", "--arith", "float64", "--duration", "0.3", "--delta", "1", "--json"]
    assert main(args) == 0
    warned = capsys.readouterr()
    assert "Eq. 37" in warned.err
    assert main(args + ["--epsilon", "2"]) == 0
    lifted = capsys.readouterr()
    assert "Eq. 37" not in lifted.err
    for key in ("max_error_rad", "chattering_codes", "max_abs_volts"):
        assert json.loads(warned.out)[key] == json.loads(lifted.out)[key]
    assert main(["run", "--epsilon", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--epsilon" in err and "Traceback" not in err
