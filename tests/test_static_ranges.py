"""Static range analysis: every range a float64 run logs lies inside the proved one.

For the paper's scenarios (with and without the load) under the joints' travel and under
a tracking envelope, and for hypothesis-drawn admissible arms, payloads and disturbances
whose runs keep the declared inputs (their speeds within the speed limit); Eq. 36's
``|φ| + δ`` is proved at least δ, and a quotient whose divisor may be 0 has a reason.
"""
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from smc68k.emulator import ops as O
from smc68k.emulator.analysis import intervals as I
from smc68k.emulator.analysis.static_ranges import prove_ranges
from smc68k.emulator.testing import arm_params, disturbances, payloads
from smc68k.hostsim.config import Config
from smc68k.hostsim.input_bounds import input_bounds, speed_limits
from smc68k.hostsim.ranges import scenario_configs
from smc68k.hostsim.scaling import logged_ranges
from smc68k.hostsim.simulate import range_logs


@pytest.fixture(scope="module")
def paper():
    cfg = Config()
    program, _, traces = range_logs(scenario_configs(cfg))
    return cfg, program, traces


@pytest.mark.parametrize("envelope", [None, 0.05], ids=["travel", "envelope"])
def test_every_logged_range_is_inside_its_proved_range(paper, envelope):
    cfg, program, traces = paper
    bounds = input_bounds(cfg, envelope_rad=envelope,
                          speed_envelope=None if envelope is None else 0.3)
    proved = prove_ranges(program, bounds)
    lo, hi = logged_ranges(traces)
    assert proved.proved().mean() >= 0.9
    inside = proved.holds(lo, hi)
    assert inside.all(), [program.slot_name("real", s) for s in np.nonzero(~inside)[0]]
    for s in np.nonzero(~proved.proved())[0]:
        assert proved.reason[s], program.slot_name("real", s)


def test_the_envelope_is_tighter_than_the_travel(paper):
    cfg, program, _ = paper
    travel = prove_ranges(program, input_bounds(cfg)).max_abs()
    envelope = prove_ranges(program, input_bounds(cfg, envelope_rad=0.05,
                                                  speed_envelope=0.3)).max_abs()
    assert (envelope < travel).sum() > len(travel) // 4     # constants and the trajectory: alike


def test_the_switching_divisor_is_proved_at_least_delta(paper):
    """|φ_i| + δ_i (Eq. 36) from δ up, though φ_i's own range holds 0."""
    cfg, program, _ = paper
    proved = prove_ranges(program, input_bounds(cfg))
    delta = cfg.firmware.delta
    sums = [int(program.code[k, 1]) for k in range(program.n_ops)
            if program.code[k, 0] == O.ADD and program.real_is_const[int(program.code[k, 3])]
            and program.real_init[int(program.code[k, 3])] in delta]
    assert sums
    for s in sums:
        assert proved.real_lo[s] >= min(delta) - 1e-12


def test_a_divisor_that_may_be_zero_leaves_no_interval():
    out, straddles = I.div((np.array([1.0]), np.array([2.0])), (np.array([-1.0]), np.array([1.0])))
    assert straddles.all()
    assert not np.isfinite(out[0]).all() or not np.isfinite(out[1]).all()
    lo, hi = I.quotient_by_magnitude_plus((np.array([-5.0]), np.array([5.0])), 0.05)
    assert -1.0 <= lo[0] <= hi[0] <= 1.0


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arm=arm_params(variation=0.1), kg=payloads(2.0), dist=disturbances(0.5, 0.5, 20.0))
def test_drawn_arms_payloads_and_disturbances_stay_inside(arm, kg, dist):
    cfg = replace(Config(arm=arm), scenario=replace(Config().scenario, arith="float64",
                                                    payload_kg=kg, disturbance=dist))
    program, _, traces = range_logs([cfg])
    tr = traces[0]
    # the declared speed limit must hold in the run for the proof to speak of it
    # (the ports' readings wrap: their wrap-safe differences, as the firmware takes them)
    m = 1 << cfg.board.encoder_bits
    d = np.diff(tr.counts.astype(np.int64), axis=0) % m
    d = np.where(d >= m // 2, d - m, d)
    speed = np.abs(d) / (cfg.board.counts_per_rad * cfg.board.period_s)
    assume(not np.any(speed > np.array(speed_limits(cfg)) * 1.25))
    proved = prove_ranges(program, input_bounds(cfg))
    lo, hi = logged_ranges(traces)
    inside = proved.holds(lo, hi)
    assert inside.all(), [program.slot_name("real", s) for s in np.nonzero(~inside)[0]]
