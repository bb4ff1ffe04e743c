"""emulator.testing keeps its promises: what each strategy draws is what its docstring says."""
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, strategies as st

from smc68k.emulator import peripherals as P
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.testing import (IEEE32_KINDS, arm_states, boards, eq37_arms, eq37_firmwares,
                                     ffp_words, fixed_specs, fixed_words, ieee32_words, joint_motions,
                                     speed_limits)
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.arm_params import rigid_body_parameters


def test_without_hypothesis_the_import_names_the_extra():
    code = ("import sys; sys.modules['hypothesis'] = None\n"
            "try:\n    import emulator.testing\nexcept ImportError as e:\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert "pip install smc68k[test]" in out


def test_unknown_fields_are_refused():
    with pytest.raises(ConfigError, match="periodd"):
        boards(periodd=0.01)
    with pytest.raises(ConfigError, match="kinds"):
        ieee32_words(kinds=("denormal",))


@given(boards())
def test_boards_are_within_the_validated_ranges(b):
    assert P.CLOCK_HZ_RANGE[0] <= b.clock_hz <= P.CLOCK_HZ_RANGE[1]
    assert P.PERIOD_S_RANGE[0] <= b.period_s <= P.PERIOD_S_RANGE[1]
    assert P.MIN_COUNTS_PER_TURN <= b.counts_per_turn * b.gear <= 2**31


@given(st.one_of(st.just(P.BoardConfig()), boards()).flatmap(
    lambda b: st.tuples(st.just(b), joint_motions(b, max_accel=50.0))))
def test_motions_respect_their_bounds(case):
    board, m = case
    assert m.max_accel <= 50.0
    half = 2 ** (board.encoder_bits - 1)                         # the port's wrap-safe motion
    limit = (half - 2) / (board.period_s * board.counts_per_rad)
    assert np.all(np.abs(m.omega) <= limit * (1 + 1e-12))
    counts = np.floor((m.theta - m.home) * board.counts_per_rad)
    assert np.all(np.abs(counts[0]) < half)                     # the power-up assumption
    assert np.all(np.abs(np.diff(counts, axis=0)) < half)        # the port's difference


@given(ffp_words())
def test_ffp_words_are_well_formed(w):
    assert 0 <= w < 2**32 and (w == 0 or w & 0x80000000)


@given(st.sampled_from(IEEE32_KINDS).flatmap(lambda k: st.tuples(st.just(k), ieee32_words((k,)))))
def test_ieee32_words_are_of_their_kind(case):
    kind, w = case
    exp, frac = (w >> 23) & 0xFF, w & 0x7FFFFF
    if exp == 0:
        got = "zero" if frac == 0 else "subnormal"
    elif exp == 255:
        got = "infinity" if frac == 0 else "nan"
    else:
        got = "normal"
    assert got == kind or kind == "extreme" and got in ("normal", "subnormal")


@given(fixed_specs().flatmap(lambda s: st.tuples(st.just(s), fixed_words(s))))
def test_fixed_words_fit_their_spec(case):
    spec, w = case
    assert spec.min_word <= w <= spec.max_word


@given(arm_states())
def test_arm_states_within_the_limits(x):
    assert np.all(np.abs(x[:2]) <= math.pi)
    assert np.all(np.abs(x[2:]) <= np.array(speed_limits()))


@given(eq37_arms().flatmap(lambda arm: st.tuples(st.just(arm), eq37_firmwares(arm))))
def test_eq37_strategies_keep_eq37(case):
    arm, cfg = case
    assert 0.0 <= arm.payload_kg <= 2.0
    assert FirmwareConfig().eq37_holds(rigid_body_parameters(arm))
    assert cfg.eq37_holds(rigid_body_parameters(arm))
