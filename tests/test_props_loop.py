"""The quantized closed loop stays bounded: encoder, D/A, the number format, 15 ms, the delay.

Each run is the paper's experiment (Table IV, the 4-3-4 move, the board of Fig. 3) for
RUN_S with a random payload in [0, 2] kg (Eq. 37 holds with Table IV up to 2.17 kg) and a
small torque disturbance (|offset| and amplitude up to 0.5 N m, up to 20 rad/s), once in
float64 and once in the format: the D/A write lands when the format's computation ends.
"""
import pytest
from hypothesis import given, settings

from emulator.testing import disturbances, payloads
from firmware.config import FirmwareConfig
from hostsim.config import Config, Scenario
from hostsim.simulate import simulate
from hostsim.verdict import Thresholds

RUN_S = 2.0
# A closed-loop example (two runs) costs some ten times a port or word example, once the
# loops are compiled.
LOOP = settings(max_examples=max(5, settings().max_examples // 4))
TRACKING = Thresholds().max_error_rad           # the verdict's "still tracking" (0.2 rad)


def run(arith, payload, disturbance, firmware=FirmwareConfig()):
    cfg = Config(firmware=firmware, scenario=Scenario(duration_s=RUN_S, payload_kg=payload,
                                                      disturbance=disturbance, arith=arith))
    return simulate(cfg)


@pytest.mark.parametrize("arith", ["float64", "ffp"])
@LOOP
@given(payloads(2.0), disturbances())
def test_loop_tracks_within_the_verdict(arith, payload, disturbance):
    """float64 and FFP (66,000 of 120,000 cycles a step: no overrun) keep the error after
    the transient below the verdict's 0.2 rad, the D/A out of saturation for most samples.

    Measured excess of FFP's max |e| over float64's on the same scenario (40 seeded
    scenarios of this kind): 0.022 to 0.035 rad, the larger joint's; float64's own max |e|
    0.023 to 0.033 rad.  The failure message gives the excess of the failing run.
    """
    ref, tr = run("float64", payload, disturbance), run(arith, payload, disturbance)
    assert ref.status == tr.status == "ok"
    err, err_ref = tr.summary()["max_error_rad"], ref.summary()["max_error_rad"]
    excess = [e - r for e, r in zip(err, err_ref)]
    assert max(err) < TRACKING, f"{arith}: max |e| {err} rad, excess over float64 {excess} rad"
    assert tr.overruns == 0


@LOOP
@given(payloads(2.0), disturbances())
def test_overrunning_ieee32_stays_bounded_when_it_measures_the_ticks(payload, disturbance):
    """lb1sf68 takes about 3.5 periods a step, so the loop samples every fourth tick.  What
    the project claims for it (README): with the speed divided by the ticks measured
    (``speed_from_ticks``) the arm stays under control, tracking badly; so: its steps
    overrun, the run does not diverge, and over these 2 s the error stays below twice the
    verdict's threshold, 0.4 rad (the README's 4-s run reaches 0.16 and 0.60 rad in the
    move's last second, which these runs do not reach).

    Measured excess of its max |e| over float64's (the same firmware, 40 seeded scenarios):
    0.11 to 0.20 rad; its own max |e| 0.12 to 0.21 rad.
    """
    firmware = FirmwareConfig(speed_from_ticks=True)
    ref = run("float64", payload, disturbance, firmware)
    tr = run("ieee32", payload, disturbance, firmware)
    assert tr.status == "ok"
    err, err_ref = tr.summary()["max_error_rad"], ref.summary()["max_error_rad"]
    excess = [e - r for e, r in zip(err, err_ref)]
    assert tr.overruns > 0
    assert max(err) < 2 * TRACKING, f"ieee32: max |e| {err} rad, excess over float64 {excess} rad"
