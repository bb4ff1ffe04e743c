"""The firmware's equations, traced and executed in float64: Eq. 45, Eqs. 36-37, the 4-3-4 path."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from smc68k.emulator.evaluate import evaluate
from smc68k.emulator.program import TraceError, Tracer
from smc68k.firmware import law, regressor, trajectory
from smc68k.firmware.config import FirmwareConfig, Trajectory434
from smc68k.hostsim.arm_params import ArmParams, rigid_body_parameters

angle = st.floats(-3.0, 3.0)
speed = st.floats(-5.0, 5.0)
accel = st.floats(-50.0, 50.0)


def eq45_torque(alpha, beta, eta, th, om, qr_dot, qr_ddot, e):
    """D q̈r + B q̇r + G with Eq. 45's matrices (its point-mass gravity column)."""
    c2, s2 = math.cos(th[1]), math.sin(th[1])
    D = np.array([[alpha + beta + 2 * eta * c2, eta * c2 + beta], [eta * c2 + beta, beta]])
    B = np.array([[-eta * om[1] * s2, -(om[0] + om[1]) * eta * s2], [eta * om[0] * s2, 0.0]])
    G = np.array([alpha * math.cos(th[0]) + eta * math.cos(th[0] + th[1]),
                  eta * math.cos(th[0] + th[1])]) * e
    return D @ np.asarray(qr_ddot) + B @ np.asarray(qr_dot) + G


@settings(max_examples=300, deadline=None)
@given(st.tuples(angle, angle), st.tuples(speed, speed), st.tuples(speed, speed),
       st.tuples(accel, accel), st.booleans())
def test_regressor_times_parameters_is_eq45(th, om, qr_dot, qr_ddot, factored):
    e = 9.81 / 0.36
    (p11, p12, p13, p23), _ = evaluate(
        lambda fw, *a: regressor.regressor(fw, a[0:2], a[2:4], a[4:6], a[6:8], e, factored),
        [*th, *om, *qr_dot, *qr_ddot])
    for abe in ((1.907, 0.198, 0.471), (2.166, 0.323, 0.651), (1.0, 2.0, 3.0)):
        a, b, n = abe
        lhs = np.array([p11 * a + p12 * b + p13 * n, p12 * b + p23 * n])
        rhs = eq45_torque(a, b, n, th, om, qr_dot, qr_ddot, e)
        assert np.allclose(lhs, rhs, rtol=1e-12, atol=1e-9)


def test_sign_convention_makes_lyapunov_derivative_negative():
    """V' = −sᵀKd s − Σ φ_i (ψ_i + α_i) <= −sᵀKd s when |φ_i| >= ε_i (proof of Theorem 4.3)."""
    cfg = FirmwareConfig()
    alpha = rigid_body_parameters(ArmParams(payload_kg=2.0))
    rng = np.random.default_rng(1)
    for _ in range(200):
        varphi = rng.uniform(0.1, 20.0, 3) * rng.choice([-1, 1], 3)
        psi, _ = evaluate(lambda fw, *v: law.switching(fw, v, cfg.beta_hat, cfg.delta), list(varphi))
        for i in range(3):
            assert -varphi[i] * (psi[i] + alpha[i]) <= 1e-12
            assert -varphi[i] * (psi[i] - alpha[i]) <= 1e-12


@pytest.mark.parametrize("payload", [0.0, 2.0])
def test_table_iv_satisfies_eq37(payload):
    abe = rigid_body_parameters(ArmParams(payload_kg=payload))
    assert FirmwareConfig().eq37_holds(abe)
    # with the load the margin is smallest on the third parameter (β̂3 = 1 against about 0.98)
    need = [(1 + d / e) * a for d, e, a in zip(FirmwareConfig().delta, FirmwareConfig().epsilon, abe)]
    assert all(b >= n for b, n in zip(FirmwareConfig().beta_hat, need))
    assert not FirmwareConfig(beta_hat=(4.0, 1.0, 0.5)).eq37_holds(rigid_body_parameters(ArmParams()))


@pytest.mark.parametrize("law_name", ["smooth", "sign"])
def test_switching_laws(law_name):
    vals = [-3.0, 0.0, 0.02]
    psi, _ = evaluate(lambda fw, *v: law.switching(fw, v, (4.0, 1.0, 1.0), (0.05,) * 3, law_name), vals)
    if law_name == "sign":
        assert psi == [-4.0, 0.0, 1.0]
    else:
        assert psi == pytest.approx([-4 * 3 / 3.05, 0.0, 0.02 / 0.07])


@st.composite
def trajectories(draw):
    def joint():
        knots = sorted(draw(st.lists(st.floats(-2, 2), min_size=4, max_size=4, unique=True)))
        return knots if draw(st.booleans()) else knots[::-1]
    j1, j2 = joint(), joint()
    times = tuple(draw(st.floats(0.1, 3.0)) for _ in range(3))
    return Trajectory434(*zip(j1, j2), times=times)


def _poly(c, tau, der):
    k = np.arange(5)
    coef = c * np.array([math.perm(int(i), der) for i in k])
    return sum(coef[i] * tau ** (i - der) for i in range(der, 5))


@settings(max_examples=200, deadline=None)
@given(trajectories())
def test_434_is_continuous_and_starts_and_ends_at_rest(traj):
    c = trajectory.joint_coefficients(traj)
    t1, t2, t3 = traj.times
    for j in range(2):
        scale = 1 + max(abs(x) for x in (traj.start[j], traj.final[j]))
        tol = 1e-9 * scale / min(traj.times) ** 2
        assert _poly(c[j, 0], 0.0, 0) == pytest.approx(traj.start[j], abs=tol)
        assert _poly(c[j, 2], t3, 0) == pytest.approx(traj.final[j], abs=tol)
        for der in (1, 2):
            assert abs(_poly(c[j, 0], 0.0, der)) <= tol
            assert abs(_poly(c[j, 2], t3, der)) <= tol
        for seg, T, knot in ((0, t1, traj.lift[j]), (1, t2, traj.setdown[j])):
            assert _poly(c[j, seg], T, 0) == pytest.approx(knot, abs=tol)
            assert _poly(c[j, seg + 1], 0.0, 0) == pytest.approx(knot, abs=tol)
            for der in (1, 2):
                assert _poly(c[j, seg], T, der) == pytest.approx(_poly(c[j, seg + 1], 0.0, der), abs=tol)


def test_firmware_trajectory_equals_host_reference():
    traj = Trajectory434()
    ts = np.linspace(0.0, 4.0, 97)
    p, v, a = trajectory.evaluate(traj, ts)
    for k, t in enumerate(ts):
        out, _ = evaluate(lambda fw, tt: trajectory.desired(fw, tt, traj), [t])
        got = np.array(out).reshape(2, 3)
        assert np.allclose(got[:, 0], p[:, k], atol=1e-12)
        assert np.allclose(got[:, 1], v[:, k], atol=1e-10)
        assert np.allclose(got[:, 2], a[:, k], atol=1e-9)
    assert np.allclose(p[:, -1], traj.final) and np.allclose(v[:, -1], 0) and np.allclose(a[:, -1], 0)


def test_knots_out_of_order_are_refused():
    from smc68k.emulator.errors import ConfigError
    with pytest.raises(ConfigError, match="knots of joint 1"):
        Trajectory434(start=(0.0, 0.0), lift=(0.5, 0.1), setdown=(0.2, 0.5), final=(1.0, 1.0))
    with pytest.raises(ConfigError, match=r"trajectory.times\[1\]"):
        Trajectory434(times=(0.5, -1.0, 0.5))


def test_tracing_refuses_python_branches_and_names_the_line():
    fw = Tracer()
    x = fw.state_real(1.0)
    with pytest.raises(TraceError, match=r"test_firmware.py:\d+: Python control flow"):
        if x - 1.0:
            pass
    with pytest.raises(TraceError):
        _ = x < 0.0
    with pytest.raises(TraceError):
        _ = max(x, 0.0)
    n = fw.input("encoder1")
    with pytest.raises(TraceError):
        _ = bool(n)


def test_firmware_source_traces_cleanly_in_both_runtimes():
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.firmware.step import build
    for native in (frozenset(), frozenset({"sincos"})):
        prog = build(FirmwareConfig(), BoardConfig(), native)
        assert set(prog.blocks) >= {"sensors", "trajectory", "errors", "regressor", "switching",
                                    "law", "output"}
        assert prog.outputs.keys() == {"dac1", "dac2"}
        assert all(path.startswith("firmware/") for path, _ in prog.lines)


def test_rom_trajectory_tables_give_the_polynomials_values():
    from dataclasses import replace
    from smc68k.hostsim.config import Config
    from smc68k.hostsim.simulate import simulate
    poly = simulate(duration_s=3.5, arith="float64")
    rom = simulate(Config(firmware=replace(FirmwareConfig(), trajectory_table=True)),
                   duration_s=3.5, arith="float64")
    assert np.max(np.abs(poly.qd - rom.qd)) < 1e-12
    assert rom.program.n_ops < poly.program.n_ops
    assert rom.program.opcode_counts()["rload"] == 6
