"""Computation time shapes the loop: the D/A write lands when the step ends; overruns skip ticks."""
import json
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.iss import toolchain

from smc68k.emulator.peripherals import BoardConfig, next_tick
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.tools.cli.entry import main


def test_next_tick_is_the_first_tick_after_the_computation():
    assert next_tick(0, 120_000) == 1
    assert next_tick(120_000, 120_000) == 1
    assert next_tick(120_001, 120_000) == 2
    assert next_tick(240_001, 120_000) == 3


def test_write_delay_changes_the_response_but_not_the_first_sample():
    """Same firmware numbers at sample 0; the plant then sees the new voltage later."""
    fast = simulate(Config(board=BoardConfig(clock_hz=1e12), scenario=Scenario(arith="ieee32")),
                    duration_s=0.5)
    slow = simulate(Config(board=BoardConfig(clock_hz=1e8), scenario=Scenario(arith="ieee32")),
                    duration_s=0.5)
    assert np.array_equal(fast.codes[0], slow.codes[0])
    assert fast.cycles[0] == slow.cycles[0] > 0
    assert not np.array_equal(fast.q[1:], slow.q[1:])
    assert slow.overruns == fast.overruns == 0


def test_overruns_skip_ticks_and_are_counted():
    cfg = Config(board=BoardConfig(clock_hz=1e6), scenario=Scenario(arith="ieee32", duration_s=1.0))
    tr = simulate(cfg)
    steps = np.diff(tr.ticks)
    assert tr.overruns > 0 and np.all(steps >= 1) and steps.max() >= 2
    budget = cfg.board.budget_cycles
    for k in range(tr.steps - 1):       # each gap is the first tick after that step's end
        assert steps[k] == max(1, -(-int(tr.cycles[k]) // budget))
    assert tr.overruns == int(np.sum(steps > 1)) + int(tr.cycles[-1] > budget)


@pytest.mark.skipif(toolchain.missing(machine=False) is not None,
                    reason=f"ieee32 needs the cross toolchain: {toolchain.missing(machine=False)}")
@pytest.mark.parametrize("arith", ["ieee32"])
def test_budget_exit_status_gates(arith, capsys):
    assert main(["budget", "--arith", arith, "--duration", "0.3", "--period", "1.0"]) == 0
    capsys.readouterr()
    assert main(["budget", "--arith", arith, "--duration", "0.3", "--period", "0.0001",
                 "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    for key in ("arith", "clock_hz", "period_s", "budget_cycles", "wcet_cycles", "observed",
                "fits", "utilization", "blocks"):
        assert key in data
    assert data["fits"] is False and data["wcet_cycles"] > data["budget_cycles"]
    assert data["observed"]["max"] <= data["wcet_cycles"]
    assert sum(b["wcet_cycles"] for b in data["blocks"]) == data["wcet_cycles"]
    assert {b["name"] for b in data["blocks"]} >= {"sensors", "trajectory", "errors", "regressor",
                                                    "runtime", "switching", "law", "output"}


def test_float64_budget_always_fits():
    assert main(["budget", "--arith", "float64", "--duration", "0.3", "--format", "json"]) == 0


def test_speed_from_ticks_is_the_nominal_speed_without_overruns_and_saves_an_overrunning_loop():
    from smc68k.firmware.config import FirmwareConfig
    ticks = Config(firmware=FirmwareConfig(speed_from_ticks=True))
    a = simulate(Config(), arith="float64")
    b = simulate(ticks, arith="float64")
    assert np.array_equal(a.omega_fw, b.omega_fw) and np.array_equal(a.q, b.q)
    nominal = simulate(Config(), arith="ieee32")            # 4 ticks a step, speed 4x too high
    measured = simulate(ticks, arith="ieee32")
    assert nominal.overruns == measured.overruns == nominal.steps
    assert max(nominal.summary()["max_error_rad"]) > 5.0    # measured: 11 rad, D/A saturated
    assert max(measured.summary()["max_error_rad"]) < 1.0   # measured: 0.16, 0.60 rad
