"""The round-off bound holds every observed open-loop difference, and catches a broken model.

For hypothesis-drawn scalings (word lengths, margins, rounding modes, native or exact
code) and input bounds (the joints' travel, a tracking envelope), every value's
|fixed - float64| on the float64 runs' own port readings, and every D/A code
difference, lies within :func:`emulator.analysis.roundoff.roundoff_bound`.  The same
check run with a local error model that forgets the format's own rounding fails: the
property can fail.
"""
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smc68k.emulator.analysis.roundoff import roundoff_bound
from smc68k.emulator.formats.fixed.specialize import ROUNDING
from smc68k.emulator.formats.fixed.unit import FixedFormat
from smc68k.hostsim.config import Config
from smc68k.hostsim.input_bounds import input_bounds
from smc68k.hostsim.proved_scaling import proved_scaling, static_analysis
from smc68k.hostsim.ranges import scenario_configs
from smc68k.hostsim.scaling import open_loop_errors, open_loop_inputs
from smc68k.hostsim.simulate import range_logs


@pytest.fixture(scope="module")
def runs():
    cfg = Config()
    program, max_abs, traces = range_logs(scenario_configs(cfg))
    return cfg, program, max_abs, traces


def violations(program, unit, bound, traces) -> list:
    """What the open loop shows beyond ``bound``: ``[(value, observed, bound)]``."""
    out = []
    for ref in traces:
        err, c64, cfx, _ = open_loop_errors(program, unit, open_loop_inputs(ref, program))
        over = np.nonzero(err > bound.real * (1 + 1e-9) + 1e-300)[0]
        out += [(program.slot_name("real", s), err[s], bound.real[s]) for s in over]
        for name in program.outputs:
            seen = int(np.abs(cfx[name] - c64[name]).max())
            if seen > bound.outputs[name]:
                out.append((name, seen, bound.outputs[name]))
    return out


ENVELOPES = [(None, None), (0.05, 0.3)]


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(word_bits=st.sampled_from([None, 16, 32]), margin=st.integers(1, 3),
       rounding=st.sampled_from(sorted(ROUNDING)), code=st.sampled_from(["native", "exact"]),
       envelope=st.sampled_from(ENVELOPES), proved=st.booleans())
def test_every_observed_difference_is_within_the_bound(runs, word_bits, margin, rounding, code,
                                                       envelope, proved):
    cfg, program, max_abs, traces = runs
    base = FixedFormat(word_bits, margin, rounding, code=code)
    bounds = input_bounds(cfg, envelope_rad=envelope[0], speed_envelope=envelope[1])
    if proved:
        scaling, _ = proved_scaling(program, base, static_analysis(program, bounds), max_abs)
    else:
        scaling = base.propose(program, max_abs)
    unit = base.with_scaling(scaling)
    bound = roundoff_bound(program, unit, unit.local_errors(program), bounds)
    assert not violations(program, unit, bound, traces)


def test_the_envelope_bounds_the_codes(runs):
    """Under a tracking envelope the D/A codes' bound is finite, and above what is seen."""
    cfg, program, max_abs, traces = runs
    base = FixedFormat(32)
    bounds = input_bounds(cfg, envelope_rad=0.05, speed_envelope=0.3)
    scaling, bound = proved_scaling(program, base, static_analysis(program, bounds), max_abs)
    assert np.isfinite(bound.dac_codes) and bound.dac_codes < 2 ** cfg.board.dac_bits
    assert not violations(program, base.with_scaling(scaling), bound, traces)


def test_a_model_without_the_formats_own_rounding_is_caught(runs):
    """The planted bug: the fixed format's local errors without their rounding terms (only
    the constants' quantization kept).  The property must see it."""
    cfg, program, max_abs, traces = runs
    base = FixedFormat(16)
    unit = base.with_scaling(base.propose(program, max_abs))
    local = unit.local_errors(program)
    zero = np.zeros_like(local.out)
    broken = replace(local, out=zero, second=zero, operand_a=zero, operand_b=zero)
    bounds = input_bounds(cfg)
    assert violations(program, unit, roundoff_bound(program, unit, broken, bounds), traces)
    assert not violations(program, unit, roundoff_bound(program, unit, local, bounds), traces)
