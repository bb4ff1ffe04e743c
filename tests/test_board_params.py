"""The board's resolutions as parameters: encoder port width, D/A width, full scale, offset
and gain error, the speed estimate; refused with the option and its range when out of it."""
import json

import numpy as np
import pytest
from hypothesis import given, strategies as st

from smc68k.emulator import ops as O
from smc68k.emulator.costs import inline
from smc68k.emulator.costs.statements import DIFF_BITS
from smc68k.emulator.executor import machine
from smc68k.emulator.iss import toolchain
from smc68k.emulator.peripherals import BoardConfig, encoder_port, wrap_diff
from smc68k.emulator.program import Tracer
from smc68k.emulator.testing import encoder_counts
from smc68k.firmware import sensors
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.checks import config_warnings
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace
from smc68k.tools.cli.entry import main

SHORT = Scenario(duration_s=1.0, arith="float64")
REASON = toolchain.missing(libgcc=False)


def _run(capsys, argv):
    try:
        rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    return rc, capsys.readouterr()


# --- the command line -----------------------------------------------------------------------
@pytest.mark.parametrize("argv, words", [
    (["--encoder-bits", "7"], ["--encoder-bits", "from 8 to 32"]),
    (["--encoder-bits", "33"], ["--encoder-bits", "from 8 to 32"]),
    (["--dac-bits", "17"], ["--dac-bits", "from 8 to 16"]),
    (["--dac-bits", "7"], ["--dac-bits", "from 8 to 16"]),
    (["--dac-volts", "30"], ["--dac-volts", "1 to 24 V"]),
    (["--dac-offset-lsb", "300"], ["--dac-offset-lsb", "-204.8 to 204.8"]),
    (["--dac-bits", "8", "--dac-offset-lsb", "13"], ["--dac-offset-lsb", "-12.8 to 12.8"]),
    (["--dac-gain-error", "0.5"], ["--dac-gain-error", "-0.1 to 0.1"]),
    (["--speed-estimate", "filtered", "--speed-filter-s", "0"], ["--speed-filter-s", "1e-05 to 10"]),
    (["--speed-filter-s", "0.01"], ["--speed-filter-s", "--speed-estimate filtered"]),
    (["--speed-estimate", "filtered", "--speed-from-ticks"], ["--speed-from-ticks", "ticks"]),
    (["--firmware", "pd", "--speed-estimate", "filtered"], ["--firmware", "--speed-estimate"]),
    (["--speed-estimate", "median"], ["--speed-estimate", "backward", "filtered", "ticks"]),
])
def test_bad_board_values_name_the_option_and_the_range(argv, words, capsys):
    rc, cap = _run(capsys, ["run", "--arith", "float64", "--duration", "0.05"] + argv)
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and cap.out == "", cap.err
    assert all(w in lines[0] for w in words), lines[0]


@pytest.mark.parametrize("option", ["--encoder-bits", "--dac-bits", "--dac-volts",
                                    "--dac-offset-lsb", "--dac-gain-error"])
@pytest.mark.parametrize("value", ["nan", "inf", "-1e6", "1e300", "999999999999"])
def test_extremes_are_refused_in_one_line(option, value, capsys):
    rc, cap = _run(capsys, ["run", "--arith", "float64", "--duration", "0.05", option, value])
    assert rc == 2 and "Traceback" not in cap.err
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and option in lines[0], cap.err


def test_run_json_names_the_board_and_the_chattering_in_volts(capsys):
    argv = ["run", "--json", "--arith", "float64", "--duration", "1", "--encoder-bits", "24",
            "--dac-bits", "10", "--dac-volts", "5", "--speed-estimate", "filtered",
            "--speed-filter-s", "0.03"]
    rc, cap = _run(capsys, argv)
    assert rc == 0, cap.err
    s = json.loads(cap.out)
    assert s["board"]["encoder_bits"] == 24 and s["board"]["dac_bits"] == 10
    assert s["board"]["dac_volts"] == 5.0 and s["speed_estimate"] == "filtered"
    per_volt = 512 / 5.0
    assert s["chattering_volts"] == pytest.approx([c / per_volt for c in s["chattering_codes"]],
                                                  rel=1e-12)
    rc, cap = _run(capsys, argv[:1] + argv[2:])          # the text table: both, labelled
    assert "chattering V/sample" in cap.out and "chattering codes/sample" in cap.out
    assert "24-bit encoder ports" in cap.out and "10-bit D/A ±5 V" in cap.out


def test_speed_from_ticks_is_the_ticks_estimate():
    assert FirmwareConfig(speed_from_ticks=True) == FirmwareConfig(speed_estimate="ticks")
    assert FirmwareConfig(speed_estimate="ticks").speed_from_ticks
    from smc68k.tools.cli.options import config_from_args, OneLineParser, add_config_args
    p = OneLineParser()
    add_config_args(p)
    a = config_from_args(p.parse_args(["--speed-from-ticks"]))
    b = config_from_args(p.parse_args(["--speed-estimate", "ticks"]))
    assert a == b and a.firmware.speed_estimate == "ticks"


# --- the encoder port's width ---------------------------------------------------------------
def test_the_16_bit_difference_is_the_papers_sequence_at_its_measured_clocks():
    prog = simulate(Config(scenario=replace_duration(0.05))).program
    rows = prog.code[prog.code[:, 0] == O.IDIFF]
    assert len(rows) == 2 and (rows[:, 4] == 16).all()
    entry = inline.load_json()["ops"]["idiff"]
    p16 = [p for p in entry["paths"] if p["path"] == "16 bits"][0]
    assert entry["sequence"] == "move.w in_a+2,d0; sub.w in_b+2,d0; ext.l d0; move.l d0,in_r"
    assert p16["cycles"] == 56 and "sequence" not in p16


def replace_duration(s):
    return Scenario(duration_s=s)


@pytest.fixture(scope="module")
def runs16():
    return simulate(Config(scenario=SHORT))


@pytest.mark.parametrize("bits", [12, 24, 32])
def test_other_widths_read_the_same_angles(bits, runs16):
    """Below the wrap-safe motion the firmware's count does not depend on the port's width:
    the same angles, speeds and D/A codes as on the 16-bit port, from readings that are the
    same counts modulo 2^bits."""
    tr = simulate(Config(board=BoardConfig(encoder_bits=bits), scenario=SHORT))
    home = np.array(FirmwareConfig().home)
    true = np.floor((tr.q - home) * BoardConfig().counts_per_rad).astype(np.int64)
    assert np.array_equal(tr.counts, true % (1 << bits))
    assert np.array_equal(runs16.counts, true % (1 << 16))
    for name in ("theta1", "theta2", "omega1", "omega2"):
        assert np.array_equal(tr.probes[name], runs16.probes[name]), name
    assert np.array_equal(tr.codes, runs16.codes)


def test_a_port_too_narrow_for_the_motion_is_warned_and_misreads():
    cfg = Config(board=BoardConfig(encoder_bits=8), scenario=SHORT)
    assert any("--encoder-bits" in w and "8-bit port" in w for w in config_warnings(cfg))
    tr = simulate(cfg)
    behind = (tr.q[:, 0] - tr.probes["theta1"]) * BoardConfig().counts_per_rad
    assert np.abs(behind).max() > 100                  # whole port turns lost


@pytest.mark.parametrize("bits", [9, 12, 17, 24, 32])
def test_the_executor_charges_the_difference_of_the_ports_width(bits):
    """With the write at a fixed delay the plant is the same: each step's clocks differ from
    the 16-bit port's by the two differences' measured clocks."""
    paths = inline.load_paths()
    common = dict(scenario=Scenario(duration_s=0.3, arith="ffp"))
    a = simulate(Config(**common), delay_s=0.008)
    b = simulate(Config(board=BoardConfig(encoder_bits=bits), **common), delay_s=0.008)
    assert np.array_equal(a.codes, b.codes)
    d = 2 * (paths[O.IDIFF, bits - 8] - paths[O.IDIFF, 16 - 8])
    assert (b.cycles - a.cycles == d).all() and d != 0


@given(st.sampled_from(DIFF_BITS).flatmap(
    lambda n: st.tuples(st.just(n), encoder_counts(bits=n, joints=1, max_size=30))))
def test_wrap_safe_difference_is_exact_below_half_the_port(case):
    """For any width n, a motion of less than 2^(n-1) counts a sample is read exactly, by
    the host's reference and by the traced IDIFF in the executor."""
    n, readings = case
    fw = Tracer()
    fw.probe("d", fw.diff(fw.input("encoder1"), fw.input("encoder2"), n))
    prog = fw.program()
    m = machine(prog, "float64")
    for old, new in zip(readings, readings[1:]):
        step = int(wrap_diff(new, old, n))
        assert abs(step) < 1 << (n - 1) and (old + step) % (1 << n) == new
        m.iv[prog.inputs["encoder1"]], m.iv[prog.inputs["encoder2"]] = new, old
        m.step()
        assert m.iv[prog.probes["d"][1]] == step


@given(st.sampled_from(DIFF_BITS), st.floats(-3.0, 3.0), st.floats(-1.0, 1.0))
def test_angle_is_within_half_a_count_of_the_counts_middle(bits, home, rel):
    """θ − (θ_fw + ½ count) within ±½ count, for any width, from a power-up reading off home."""
    board = BoardConfig(encoder_bits=bits)
    c = board.counts_per_rad
    theta = home + rel * (board.port_half - 2) / c
    fw = Tracer()
    (th1, _), _ = sensors.joint_angles_and_speeds(fw, board, (home, 0.0))
    fw.probe("th1", th1)
    prog = fw.program()
    m = machine(prog, "float64")
    m.iv[prog.inputs["encoder1"]] = int(encoder_port(theta, home, c, bits))
    prog.power_up(m.iv)
    m.step()
    mid = m.rw[prog.probes["th1"][1]] + 0.5 / c
    assert abs(theta - mid) * c <= 0.5 + 1e-6


@pytest.mark.iss
@pytest.mark.skipif(REASON is not None, reason=f"needs the ISS: {REASON}")
@pytest.mark.parametrize("argv", [["--encoder-bits", "12"],
                                  ["--encoder-bits", "24", "--speed-estimate", "filtered"]])
def test_verify_step_at_other_widths_has_no_mismatch(argv, capsys):
    assert main(["verify-step", "--samples", "20", "--format", "json"] + argv) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["ok"] and r["code_mismatches"] == r["op_cycle_mismatches"] == 0


# --- the speed estimate ---------------------------------------------------------------------
def _speeds(board, firmware, readings):
    fw = Tracer()
    (_, om1), _ = sensors.joint_angles_and_speeds(
        fw, board, (0.0, 0.0), firmware.speed_from_ticks, firmware.speed_estimate,
        firmware.speed_filter_s)
    fw.probe("om1", om1)
    prog = fw.program()
    m = machine(prog, "float64")
    out = []
    for k, r in enumerate(readings):
        m.iv[prog.inputs["encoder1"]] = r
        if k == 0:
            prog.power_up(m.iv)
        m.step()
        out.append(m.rw[prog.probes["om1"][1]])
    return np.array(out)


@pytest.mark.parametrize("tau", [0.015, 0.05])
def test_filtered_estimate_follows_a_ramp_as_a_first_order_lag(tau):
    """A ramp of 100 counts a sample from rest: the backward difference jumps to the speed,
    the filtered one reaches 1 − (1 − a)^k of it after k samples, a = T / (τ + T)."""
    board = BoardConfig()
    readings = [0] * 3 + [100 * k for k in range(1, 60)]
    speed = 100 / (board.counts_per_rad * board.period_s)
    back = _speeds(board, FirmwareConfig(), readings)
    filt = _speeds(board, FirmwareConfig(speed_estimate="filtered", speed_filter_s=tau), readings)
    assert back[:3].tolist() == [0.0] * 3 and np.allclose(back[3:], speed, rtol=1e-12)
    a = board.period_s / (tau + board.period_s)
    k = np.arange(1, len(readings) - 2)
    np.testing.assert_allclose(filt[3:], speed * (1 - (1 - a) ** k), rtol=1e-9)
    assert filt[3] < back[3] and abs(filt[-1] - speed) < 1e-3 * speed


def test_filtered_estimate_runs_in_every_format_and_is_priced():
    fw = FirmwareConfig(speed_estimate="filtered")
    back = simulate(Config(scenario=Scenario(duration_s=0.3)))
    filt = simulate(Config(firmware=fw, scenario=Scenario(duration_s=0.3)))
    assert filt.status == "ok" and filt.cycles.mean() > back.cycles.mean()
    extra = filt.program.n_ops - back.program.n_ops
    assert extra == 2 * 3 + 2       # per joint sub, mul, add; the two state stores
    assert filt.meta["speed_estimate"] == "filtered" and filt.meta["speed_filter_s"] == 0.015


# --- the D/A --------------------------------------------------------------------------------
def test_chattering_volts_is_the_codes_figure_over_codes_per_volt(runs16):
    s = runs16.summary()
    per_volt = BoardConfig().codes_per_volt
    assert s["chattering_volts"] == pytest.approx([c / per_volt for c in s["chattering_codes"]],
                                                  rel=1e-12)


def test_dac_offset_and_gain_error_shift_the_volts_the_plant_receives(runs16):
    off = simulate(Config(board=BoardConfig(dac_offset_lsb=3.0), scenario=SHORT))
    # the same codes at first (the plant has not yet felt the offset): shifted by 3 codes
    np.testing.assert_allclose(off.volts[:1] - runs16.volts[:1], 3 / BoardConfig().codes_per_volt,
                               rtol=1e-12)
    assert not np.array_equal(off.q, runs16.q)           # and the plant moves otherwise
    gain = simulate(Config(board=BoardConfig(dac_gain_error=-0.05), scenario=SHORT))
    mid, full = BoardConfig().dac_mid, BoardConfig().dac_volts
    np.testing.assert_allclose(gain.volts, (gain.codes - mid) * (full / mid) * 0.95, rtol=1e-12)
    zero = simulate(Config(board=BoardConfig(dac_offset_lsb=0.0, dac_gain_error=0.0),
                           scenario=SHORT))
    assert np.array_equal(zero.volts, runs16.volts) and np.array_equal(zero.q, runs16.q)


@pytest.mark.parametrize("bits", [9, 11, 13])
def test_every_dac_width_runs(bits):
    tr = simulate(Config(board=BoardConfig(dac_bits=bits), scenario=SHORT))
    assert tr.status == "ok" and 0 <= tr.codes.min() and tr.codes.max() <= (1 << bits) - 1
    assert tr.meta["dac_max"] == (1 << bits) - 1


def test_the_board_round_trips_through_a_saved_trace(tmp_path):
    board = BoardConfig(encoder_bits=20, dac_bits=14, dac_offset_lsb=-1.5, dac_gain_error=0.01)
    tr = simulate(Config(board=board, scenario=Scenario(duration_s=0.1, arith="float64")))
    tr.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert BoardConfig(**back.meta["board"]) == board
    assert back.summary()["board"] == tr.summary()["board"]
