"""The quantized closed loop stays bounded: encoder, D/A, the number format, 15 ms, the delay.

Each run is the paper's experiment (Table IV, the 4-3-4 move, the board of Fig. 3) for
RUN_S with a random payload in [0, 2] kg (Eq. 37 holds with Table IV up to 2.17 kg) and a
small torque disturbance (|offset| and amplitude up to 0.5 N m, up to 20 rad/s), once in
float64 and once in the format: the D/A write lands when the format's computation ends.
"""
import pytest
from hypothesis import given, settings

from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.testing import disturbances, eq37_arms, payloads
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.ultimate_bound import run_s_bound, s_max
from smc68k.hostsim.verdict import Thresholds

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


FINE_PERIOD_S = 0.002


@LOOP
@given(eq37_arms(variation=0.1))
def test_float64_loop_at_a_fine_period_stays_within_theorem_4_3(arm):
    """Theorem 4.3: with β̂ keeping Eq. 37, ‖s‖ ends below sqrt(ε̄ / 2γ̄).  The theorem is
    continuous-time, so the loop runs in float64 (no computation delay) at a 2-ms period;
    the arm's links' masses, inertias and centres of mass are varied by ±10 % and its
    payload drawn up to what keeps Eq. 37 (2 kg at most).  The bound comes from the
    parameters (:func:`hostsim.ultimate_bound.run_s_bound`: ε̄ = Σ|α_i|δ_i with the drawn
    arm's (α, β, η), γ̄ = σd / λ_max(D) over every pose of the drawn arm's links).

    Measured at the paper's arm (README, "What reproduces"): max ‖s‖ after the transient
    0.10-0.14 rad/s against bounds of 0.20 (no load) and 0.25 (2 kg) at 1-5 ms; at 15 ms
    the sampled loop's limit cycle exceeds the bound (0.39 against 0.25), which is why the
    period is fine here.
    """
    cfg = Config(arm=arm, board=BoardConfig(period_s=FINE_PERIOD_S),
                 scenario=Scenario(duration_s=4.0, payload_kg=arm.payload_kg, arith="float64"))
    tr = simulate(cfg)
    assert tr.status == "ok"
    measured, bound = s_max(tr), run_s_bound(cfg)
    assert measured < bound, f"max ||s|| {measured:.4f} rad/s above the bound {bound:.4f}"


@settings(max_examples=15, deadline=None)
@given(arm=eq37_arms())
def test_the_stacked_inertia_matrices_are_the_pose_by_pose_ones(arm):
    """Theorem 4.3's λ_max(D) over the poses comes from one stacked eigenvalue call: the
    same matrices, and the same largest eigenvalue bit for bit, as a call per pose."""
    import numpy as np

    from smc68k.hostsim.plant import TwoLinkArm
    from smc68k.hostsim.ultimate_bound import POSES
    plant = TwoLinkArm(arm)
    stacked = plant.mass_matrices(POSES)
    assert all(np.array_equal(stacked[i], plant.mass_matrix((0.0, q2)))
               for i, q2 in enumerate(POSES))
    one_by_one = max(float(np.linalg.eigvalsh(plant.mass_matrix((0.0, q2)))[-1]) for q2 in POSES)
    assert float(np.linalg.eigvalsh(stacked)[:, -1].max()) == one_by_one
