"""The traced firmware against the hand-written law and loop (hostsim.reference_loop).

Two programs that share no code but the board's ports and the plant: the firmware traced
into operations and run by the executor in float64, and the paper's law written again
in plain numba.  On the same port readings they must write the same D/A codes; a code
may differ only where the value it is truncated from lies within ``BOUNDARY`` of an
integer (a last-bit difference of the two operation orders could tip it), and none does.
"""
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.config import Config
from smc68k.hostsim.reference_loop import reference_codes, reference_run
from smc68k.hostsim.simulate import simulate

BOUNDARY = 1e-9     # how close to a rounding boundary a code may be and still differ


def _config(payload_kg, **firmware):
    cfg = Config()
    return replace(cfg, firmware=replace(cfg.firmware, **firmware),
                   scenario=replace(cfg.scenario, payload_kg=payload_kg, arith="float64"))


def _near_boundary(rounded):
    return np.abs(rounded - np.round(rounded)) < BOUNDARY


@pytest.mark.parametrize("payload_kg", [2.0, 0.0])
@pytest.mark.parametrize("firmware", [{}, {"factored": True}, {"switching": "sign"},
                                      {"speed_from_ticks": True}],
                         ids=["paper", "factored", "sign", "from-ticks"])
def test_same_codes_on_the_same_port_readings(payload_kg, firmware):
    cfg = _config(payload_kg, **firmware)
    tr = simulate(cfg)
    codes, rounded = reference_codes(cfg.firmware, cfg.board, tr.counts, tr.ticks)
    differ = codes != tr.codes
    assert not np.any(differ & ~_near_boundary(rounded)), np.argwhere(differ)[:5]
    assert differ.sum() == 0 and _near_boundary(rounded).sum() == 0
    assert len(np.unique(tr.codes)) > 100            # the run exercises the law, not a constant


@pytest.mark.parametrize("payload_kg", [2.0, 0.0])
def test_closed_loop_is_the_float64_trace(payload_kg):
    """float64 writes at the sample instant (0 clocks): the same states, counts and codes,
    bit for bit."""
    cfg = _config(payload_kg)
    tr = simulate(cfg)
    ref = reference_run(cfg, delay_cycles=0, substeps=tr.meta["substeps"])
    assert ref.status == 0 and len(ref.t) == len(tr.t)
    assert np.array_equal(ref.t, tr.t) and np.array_equal(ref.ticks, tr.ticks)
    assert np.array_equal(ref.x, np.concatenate([tr.q, tr.qdot], axis=1))
    assert np.array_equal(ref.counts, tr.counts)
    assert np.array_equal(ref.codes, tr.codes)


@pytest.mark.parametrize("delay_s", [0.0085, 0.02], ids=["within", "overrun"])
def test_closed_loop_with_a_delay_is_float64_with_that_delay(delay_s):
    cfg = _config(2.0)
    tr = simulate(cfg, delay_s=delay_s)
    delay = int(round(delay_s * cfg.board.clock_hz))
    ref = reference_run(cfg, delay_cycles=delay, substeps=tr.meta["substeps"])
    assert np.array_equal(ref.ticks, tr.ticks)
    assert np.array_equal(ref.x, np.concatenate([tr.q, tr.qdot], axis=1))
    assert np.array_equal(ref.codes, tr.codes)


def test_refuses_what_it_does_not_model():
    cfg = _config(2.0, trajectory_table=True)
    with pytest.raises(ConfigError, match="trajectory_table"):
        reference_run(cfg)
    with pytest.raises(ConfigError, match="delay_cycles"):
        reference_run(_config(2.0), delay_cycles=-1)
    with pytest.raises(ConfigError, match="firmware"):
        reference_codes(object(), Config().board, np.zeros((1, 2)), np.zeros(1))
    assert isinstance(Config().firmware, FirmwareConfig)
