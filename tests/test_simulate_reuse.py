"""Runs in one process share their set-up (hostsim.simulate.prepare keeps it) and nothing else:
the same configuration gives the same trace bit for bit on its first, second and third run,
with other runs in between, as a set-up built afresh gives it."""
from copy import deepcopy
from dataclasses import replace

import numpy as np
import pytest

from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import prepare, simulate
from smc68k.hostsim.trace import ARRAYS

SHORT = 0.6   # s: 40 samples, past the power-up and the trajectory's first segment


def _run(cfg, **options):
    """A run's trace as it was when the run ended (a later run sharing an array with it
    would change the copy kept here no more)."""
    return deepcopy(simulate(cfg, **options))


def _config(arith, **scenario):
    return Config(scenario=Scenario(duration_s=SHORT, arith=arith, **scenario))


def _fresh(cfg):
    """``cfg`` with its disturbance as lists: equal as a run, but unhashable, so that
    :func:`prepare` builds its set-up afresh instead of reusing one."""
    sc = cfg.scenario
    return replace(cfg, scenario=replace(sc, disturbance=[list(r) for r in sc.disturbance]))


def _same(a, b):
    """Every array, probe, per-operation record and meta entry of two traces, bit for bit."""
    for name in ARRAYS + ("final_state", "op_wcet", "op_flags"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x.view(np.uint8), y.view(np.uint8)), name
    assert sorted(a.probes) == sorted(b.probes)
    for name in a.probes:
        assert np.array_equal(a.probes[name].view(np.uint8), b.probes[name].view(np.uint8)), name
    for part in ("sum", "min", "max"):
        assert np.array_equal(getattr(a.op_cycles, part), getattr(b.op_cycles, part)), part
    assert (a.status, a.overruns, a.meta) == (b.status, b.overruns, b.meta)


@pytest.mark.parametrize("arith", ["float64", "ffp", "fixed"])
def test_a_configuration_run_three_times_with_another_between(arith):
    cfg = _config(arith)
    other = _config(arith, payload_kg=0.0, initial_offset=(0.05, -0.05))
    first = _run(cfg)
    second = _run(cfg)
    between = _run(other)
    third = _run(cfg)
    for run in (second, third, _run(_fresh(cfg))):
        _same(first, run)
    _same(between, _run(_fresh(other)))
    assert not np.array_equal(first.q, between.q)


@pytest.mark.parametrize("options", [{"delay_of": "ffp"}, {"delay_s": 0.004},
                                     {"log_ranges": True}])
def test_reuse_with_a_timer_a_fixed_delay_or_range_logs(options):
    cfg = _config("float64")
    first = _run(cfg, **options)
    simulate(cfg)                                  # the same configuration, other options
    again = _run(cfg, **options)
    _same(first, again)
    _same(first, _run(_fresh(cfg), **options))
    if options.get("log_ranges"):
        for part in ("real_range", "int_range"):
            assert np.array_equal(getattr(first.program, part), getattr(again.program, part))


def test_set_ups_of_one_configuration_share_no_state_a_run_changes():
    cfg = _config("ffp")
    a, b = prepare(cfg, delay_of="fixed"), prepare(cfg, delay_of="fixed")
    for m, n in ((a.machine, b.machine), (a.timer, b.timer)):
        assert m.rw is not n.rw and m.iv is not n.iv
        assert all(x is not y for x, y in zip(m.acc, n.acc))
    assert a.timing.machine.iv is a.timer.iv and a.timing.machine.iv is not b.timing.machine.iv
    own = prepare(cfg)
    assert own.timing.machine.rw is own.machine.rw


def test_a_sweep_over_payloads_logs_the_fixed_ranges_once():
    """The float64 ranges a fixed-point run is scaled from come from runs that set their
    own payloads: configurations that differ only in the payload share them."""
    from smc68k.emulator import formats
    from smc68k.hostsim import ranges
    from smc68k.hostsim.simulate import program_for, range_logs

    logged = []

    def log(configs):
        logged.append(configs)
        return range_logs(configs)

    unit = formats.get("fixed")
    cfg = Config(scenario=Scenario(duration_s=0.3, arith="fixed"))
    program = program_for(cfg.firmware, cfg.board, unit.capabilities)
    ranged = [ranges.attach(replace(cfg, scenario=replace(cfg.scenario, payload_kg=kg)), unit,
                            program, log) for kg in (0.25, 0.75, 1.5)]
    assert len(logged) == 1
    assert all(r is ranged[0] for r in ranged)
    ranges.attach(replace(cfg, scenario=replace(cfg.scenario, duration_s=0.2)), unit, program,
                  log)
    assert len(logged) == 2                 # another duration: other runs, other ranges


@pytest.mark.parametrize("arith", ["ffp", "fixed"])
def test_configurations_differing_in_the_payload_share_the_firmware_and_nothing_a_run_changes(
        arith):
    """A payload sweep loads its firmware once (the same program, table and worst cases
    in every set-up); each run still gives what a set-up built afresh gives."""
    cfgs = [_config(arith, payload_kg=kg) for kg in (0.3, 1.1, 1.7)]
    setups = [prepare(c) for c in cfgs]
    for s in setups[1:]:
        assert s.machine.program is setups[0].machine.program
        assert s.machine.table is setups[0].machine.table and s.op_wcet is setups[0].op_wcet
        assert s.machine.rw is not setups[0].machine.rw
    runs = [_run(c) for c in cfgs]
    for c, run in zip(cfgs, runs):
        _same(run, _run(_fresh(c)))
    assert not np.array_equal(runs[0].q, runs[2].q)
    other = prepare(_config(arith, payload_kg=0.3, initial_offset=(0.05, -0.05)))
    assert (other.machine.program is setups[0].machine.program) == (arith != "fixed")
