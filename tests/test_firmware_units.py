"""A firmware defined here, and only here, runs on the emulated board in every format.

The acceptance test of the firmware interface (emulator.firmware_api): ``hold`` is a
law written with the tracer's operations only; it runs in the closed loop in every
format, and the budget, the listing and verify-step work on it.  Also the PD
baseline shipped beside the paper's law, and a saved run budgeted and listed from
the file alone.
"""
import json

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.firmware_api import FunctionFirmware, build
from smc68k.emulator.iss import toolchain
from smc68k.emulator.peripherals import BoardConfig
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace
from smc68k.tools.reports.budget import budget_report, listing_report
from smc68k.tools.cli.entry import main

HOME = (-0.5235987755982988, 0.0)
KP = 20.0          # V/rad: the drive's back-EMF (h2) damps it


def hold(fw, board):
    """Hold both joints at HOME: v = -KP (θ - θ_home), θ from the wrap-safe count."""
    with fw.block("sensors"):
        theta = []
        for j in (1, 2):
            count = fw.input(f"encoder{j}")
            previous = fw.state_int(latch=f"encoder{j}")
            position = fw.state_int(latch=f"encoder{j}", signed_bits=16)
            total = position + fw.count_difference(count, previous)
            fw.store(previous, count)
            fw.store(position, total)
            theta.append(fw.to_real(total) * (1.0 / board.counts_per_rad))   # from home
    with fw.block("law"):
        for j in (1, 2):
            volts = -KP * theta[j - 1]
            code = fw.to_int(volts * board.codes_per_volt + (board.dac_mid + 0.5))
            fw.output(f"dac{j}", fw.clamp(code, 0, board.dac_max))
            fw.probe(f"qd{j}", HOME[j - 1])
            fw.probe(f"e{j}", theta[j - 1])


hold.home = HOME
HOLD = FunctionFirmware(hold)
REASON = toolchain.missing(libgcc=False)


@pytest.mark.parametrize("arith", ["float64", "ffp", "ieee32"])
def test_a_users_firmware_runs_in_every_format(arith):
    tr = simulate(Config(firmware=HOLD, scenario=Scenario(duration_s=1.0, arith=arith)))
    assert tr.status == "ok" and tr.meta["firmware"].endswith("hold")
    s = tr.summary()
    assert max(s["max_error_rad"]) < 0.1            # it holds, sagging under gravity
    assert max(s["max_error_rad"]) > 1e-3           # (but it does sag: the error is real)
    assert set(tr.probes) == {"qd1", "qd2", "e1", "e2"}
    np.testing.assert_allclose(tr.probes["e1"], tr.error[:, 0], atol=2 / 19098.6)   # ~1 count
    assert (tr.cycles > 0).all() == (arith != "float64")


def test_budget_and_listing_work_on_it():
    cfg = Config(firmware=HOLD, scenario=Scenario(duration_s=0.3))
    b = budget_report(cfg).data
    paper = budget_report(Config(scenario=Scenario(duration_s=0.3))).data
    assert b["firmware"].endswith("hold") and b["fits"]
    assert b["wcet_cycles"] < paper["wcet_cycles"] / 10        # 22 operations, 8 calls
    assert {blk["name"] for blk in b["blocks"]} == {"sensors", "law"}
    lst = listing_report(cfg, ranges=True).data
    assert any("test_firmware_units.py" in ln["line"] for ln in lst["lines"])
    named = {r["name"]: r for r in lst["ranges"]}
    assert named["e1"]["max"] - named["e1"]["min"] > 0
    assert {"encoder1", "encoder2"} <= set(named)


def test_the_interface_is_checked_when_the_program_is_built():
    def no_output(fw, board):
        fw.input("encoder1")

    def extra_input(fw, board):
        fw.input("adc3")
        fw.output("dac1", 0)
        fw.output("dac2", 0)
    for bad in (no_output, extra_input):
        with pytest.raises(ConfigError, match="firmware"):
            build(FunctionFirmware(bad), BoardConfig())


@pytest.mark.skipif(REASON is not None, reason=f"needs the ISS: {REASON}")
def test_verify_step_works_on_it():
    from smc68k.tools.checks import verify_step as V
    r = V.verify(Config(firmware=HOLD, scenario=Scenario(duration_s=0.1)), samples=5)
    assert r["ok"] and r["op_cycle_mismatches"] == 0 and r["code_mismatches"] == 0


def test_the_command_line_runs_a_firmware_by_module_and_name(capsys):
    assert main(["run", "--firmware", "test_firmware_units:hold", "--duration", "0.5",
                 "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["firmware"] == "test_firmware_units:hold" and s["steps"] == 34
    assert s["exceptions"] == {"overflow": 0, "underflow": 0, "invalid": 0, "divzero": 0}
    assert main(["run", "--firmware", "nomodule:x", "--duration", "0.5"]) == 2
    assert main(["run", "--firmware", "pd", "--sigma-s", "7", "--duration", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "--firmware" in err and "--sigma-s" in err


def test_the_pd_baseline_runs_and_reports(capsys):
    assert main(["run", "--firmware", "pd", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["firmware"] == "pd" and s["status"] == "ok" and s["steps"] == 267
    assert max(s["max_error_rad"]) < 0.1


def test_a_saved_run_is_budgeted_and_listed_from_the_file_alone(tmp_path, capsys):
    assert main(["run", "--out", str(tmp_path), "--duration", "0.6", "--factored"]) == 0
    capsys.readouterr()
    saved = Trace.load(tmp_path / "trace.npz")
    assert saved.program is not None and saved.op_cycles.steps == saved.steps == 40
    from smc68k.firmware.config import FirmwareConfig
    fresh = simulate(Config(scenario=Scenario(duration_s=0.6)),
                     firmware=FirmwareConfig(factored=True))
    np.testing.assert_array_equal(saved.op_cycles.sum, fresh.op_cycles.sum)
    assert main(["budget", "--trace", str(tmp_path / "trace.npz"), "--format", "json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    assert from_file == budget_report(trace=fresh).data
    assert main(["listing", "--trace", str(tmp_path / "trace.npz"), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["lines"] == listing_report(trace=fresh).data["lines"]
    assert main(["budget", "--trace", str(tmp_path / "trace.npz"), "--payload", "1"]) == 2
    assert main(["budget", "--trace", str(tmp_path / "nope.npz")]) == 2
