"""Arithmetic apart from time: a run with another format's computation delay, or a given one.

float64 with FFP's delay (FFP's program on the same readings, in lockstep) must track
as FFP does, to within what the arithmetic changes; float64 with a zero delay is
float64; a given delay moves the write as a format with that many cycles would.
"""
import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim.simulate import simulate

DURATION = 3.0
ARITH_RAD = 2e-3      # |rms(float64 with ffp's delay) - rms(ffp)| per joint: the arithmetic's part


def _rms(tr):
    keep = tr.t >= tr.meta["transient_s"]
    return np.sqrt(np.mean(tr.error[keep] ** 2, axis=0))


@pytest.fixture(scope="module")
def runs():
    return {"float64": simulate(duration_s=DURATION, arith="float64"),
            "ffp": simulate(duration_s=DURATION, arith="ffp"),
            "float64@ffp": simulate(duration_s=DURATION, arith="float64", delay_of="ffp")}


def test_float64_with_ffps_delay_tracks_like_ffp(runs):
    own, ffp, delayed = (_rms(runs[k]) for k in ("float64", "ffp", "float64@ffp"))
    assert np.all(np.abs(delayed - ffp) <= ARITH_RAD), (delayed, ffp)
    # and the delay is what separates float64 from ffp: far more than the arithmetic
    assert np.all(np.abs(own - ffp) > 5 * np.abs(delayed - ffp)), (own, delayed, ffp)
    assert runs["float64@ffp"].meta["delay_of"] == "ffp"
    assert np.all(runs["float64@ffp"].cycles == 0)          # its own cycles stay float64's


def test_a_given_delay_is_the_cycles_of_that_length(runs):
    ffp = runs["ffp"]
    mean_s = float(ffp.cycles.mean()) / ffp.meta["clock_hz"]
    zero = simulate(duration_s=DURATION, arith="float64", delay_s=0.0)
    assert np.array_equal(zero.q, runs["float64"].q)
    fixed = simulate(duration_s=DURATION, arith="float64", delay_s=mean_s)
    assert np.all(np.abs(_rms(fixed) - _rms(runs["float64@ffp"])) <= ARITH_RAD)


def test_delay_of_runs_any_format_beside_any_other():
    tr = simulate(duration_s=0.3, arith="ffp", delay_of="ieee32")     # different programs
    ref = simulate(duration_s=0.3, arith="ieee32")
    assert tr.status == "ok" and tr.overruns == ref.overruns


@pytest.mark.parametrize("kw, name", [({"delay_s": -0.001}, "delay_s"),
                                      ({"delay_s": 10.0}, "delay_s"),
                                      ({"delay_s": 0.001, "delay_of": "ffp"}, "delay_s"),
                                      ({"delay_of": "nope"}, "arith")])
def test_bad_delays_are_refused(kw, name):
    with pytest.raises(ConfigError, match=name):
        simulate(duration_s=0.1, **kw)
