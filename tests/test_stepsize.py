"""RK4 step size from the plant's fastest pole (hostsim.stepsize)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim import stepsize
from smc68k.hostsim.arm_params import ArmParams
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.plant import derivatives
from smc68k.hostsim.simulate import simulate

TABLE = ArmParams()
PERIOD = Config().board.period_s
PAYLOADS = (0.0, 2.0)


def drive_inertia_scaled(factor):
    """Table III with h1 (the drives' inertia) scaled: the stiff arms of issue 11."""
    return replace(TABLE, h1=(TABLE.h1[0] * factor, TABLE.h1[1] * factor))


def rk4_factor(z):
    """RK4's amplification factor for y' = lambda y at z = lambda h."""
    return 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24


def numerical_jacobian(params, x, v, eps=1e-6):
    """d x'/d x of hostsim.plant.derivatives by central differences (no Coulomb friction)."""
    p = replace(params, coulomb=(0.0, 0.0)).as_array()
    dist = np.zeros((2, 3))
    jac = np.empty((4, 4))
    up, down = np.empty(4), np.empty(4)
    for k in range(4):
        xp, xm = x.copy(), x.copy()
        xp[k] += eps
        xm[k] -= eps
        derivatives(p, dist, 0.0, xp, v, up)
        derivatives(p, dist, 0.0, xm, v, down)
        jac[:, k] = (up - down) / (2 * eps)
    return jac


def test_rk4_limit_is_where_the_amplification_returns_to_one():
    assert stepsize.RK4_REAL_LIMIT == pytest.approx(2.7853, abs=1e-4)
    assert rk4_factor(-stepsize.RK4_REAL_LIMIT) == pytest.approx(1.0, abs=1e-12)
    assert abs(rk4_factor(-0.999 * stepsize.RK4_REAL_LIMIT)) < 1 < abs(
        rk4_factor(-1.001 * stepsize.RK4_REAL_LIMIT))


def test_default_arm_needs_no_more_than_todays_eight_substeps():
    """So ``max(cfg.scenario.substeps, stable_substeps(...))`` keeps today's traces bit-identical."""
    n = stepsize.stable_substeps(TABLE, PERIOD, PAYLOADS)
    assert 1 <= n <= Scenario().substeps
    assert stepsize.numerical_instability(TABLE, PERIOD, Scenario().substeps, PAYLOADS) is None


@pytest.mark.parametrize("factor", [1.0, 0.1, 0.02, 0.001])
def test_pole_is_the_largest_eigenvalue_of_the_velocity_block(factor):
    """At rest the analytic pole equals the numerical linearisation's, at cos q2 = +-1."""
    arm = drive_inertia_scaled(factor)
    worst = 0.0
    for kg in PAYLOADS:
        for q2 in np.linspace(-math.pi, math.pi, 73):
            jac = numerical_jacobian(arm.with_payload(kg), np.array([0.3, q2, 0.0, 0.0]), np.zeros(2))
            worst = max(worst, float(np.max(-np.linalg.eigvals(jac[2:, 2:]).real)))
    assert stepsize.fastest_pole(arm, PAYLOADS) == pytest.approx(worst, rel=1e-5)


@pytest.mark.parametrize("factor", [1.0, 0.02, 0.001])
def test_chosen_step_is_stable_for_the_whole_linearisation(factor):
    """Every state of the operating range (angles, speeds to 10 rad/s, voltages to full scale):
    each decaying mode of the full 4x4 linearisation has |R(lambda h)| <= 1 at the chosen step,
    and the growing modes (gravity over the top) are slow, physical."""
    arm = drive_inertia_scaled(factor)
    volts = Config().board.dac_volts
    h = PERIOD / stepsize.stable_substeps(arm, PERIOD, PAYLOADS)
    rng = np.random.default_rng(11)
    for kg in PAYLOADS:
        for _ in range(150):
            x = np.concatenate([rng.uniform(-math.pi, math.pi, 2), rng.uniform(-10, 10, 2)])
            z = np.linalg.eigvals(numerical_jacobian(arm.with_payload(kg), x,
                                                     rng.uniform(-volts, volts, 2))) * h
            decaying = z[z.real <= 0]
            assert np.all(np.abs(rk4_factor(decaying)) <= 1.0), (x, z)
            assert np.all(np.abs(z[z.real > 0]) < 0.2), (x, z)


def test_issue11_stiff_arm_needs_more_than_eight():
    """h1 at 0.02x Table III: 8 substeps are beyond RK4's limit, the verdict says so."""
    stiff = drive_inertia_scaled(0.02)
    assert stepsize.step_margin(stiff, PERIOD, 8, PAYLOADS) > 1.0
    n = stepsize.stable_substeps(stiff, PERIOD, PAYLOADS)
    assert n > 8 and stepsize.step_margin(stiff, PERIOD, n, PAYLOADS) <= 1 / stepsize.SAFETY
    assert stepsize.step_margin(stiff, PERIOD, n - 1, PAYLOADS) > 1 / stepsize.SAFETY
    text = stepsize.numerical_instability(stiff, PERIOD, 8, PAYLOADS)
    assert text.startswith("numerical:") and f"at least {n}" in text


def test_stiff_arm_runs_stable_with_the_chosen_substeps():
    """The closed loop with h1 at 0.02x Table III, asked for today's 8 substeps: simulate
    raises them to the stable number (its meta says how many) and the arm tracks."""
    stiff = drive_inertia_scaled(0.02)
    n = stepsize.stable_substeps(stiff, PERIOD, [0.0])
    trace = simulate(Config(arm=stiff, scenario=Scenario(duration_s=1.5, payload_kg=0.0,
                                                         substeps=8)))
    assert trace.status == "ok" and trace.meta["substeps"] == n > 8
    assert max(trace.summary()["max_error_rad"]) < 0.12   # the closed-loop tests' tolerance


def test_bad_arguments_name_the_parameter():
    with pytest.raises(ConfigError, match="period_s"):
        stepsize.stable_substeps(TABLE, 0.0)
    with pytest.raises(ConfigError, match="params"):
        stepsize.stable_substeps({"h1": 1}, PERIOD)
    with pytest.raises(ConfigError, match="payloads_kg"):
        stepsize.stable_substeps(TABLE, PERIOD, [])
    with pytest.raises(ConfigError, match="payload_kg"):
        stepsize.stable_substeps(TABLE, PERIOD, [-1.0])
    with pytest.raises(ConfigError, match="substeps"):
        stepsize.step_margin(TABLE, PERIOD, 0)
