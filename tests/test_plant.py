"""The two-link arm plant (hostsim.plant): structure, references, conservation, validation."""

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim.plant import (
                                  ArmParams, TwoLinkArm, derivatives, rigid_body_parameters, rk4_advance,
                                  )

angle = st.floats(-2 * math.pi, 2 * math.pi)
speed = st.floats(-10.0, 10.0)
volts = st.floats(-10.0, 10.0)
pair = lambda s: st.tuples(s, s).map(np.array)  # noqa: E731

# A varied arm, so that no test passes only by the accident of Table I's numbers.
params_st = st.builds(
    ArmParams,
    I1=st.floats(0.01, 1.0), I2=st.floats(0.01, 1.0), m1=st.floats(0.5, 20.0),
    m2=st.floats(0.5, 20.0), L1=st.floats(0.1, 1.0), L2=st.floats(0.1, 1.0),
    lc1=st.floats(0.05, 0.5), lc2=st.floats(0.05, 0.5), payload_kg=st.floats(0.0, 5.0),
    viscous=st.tuples(st.floats(0, 2), st.floats(0, 2)),
    coulomb=st.tuples(st.floats(0, 2), st.floats(0, 2)),
)
dist_st = st.lists(st.floats(-5.0, 5.0), min_size=6, max_size=6).map(
    lambda a: np.array(a).reshape(2, 3))


# --- an independent reference: Lagrange's equations from the geometry, by sympy ------------

def _lagrange_reference():
    """D(q), the Coriolis/centripetal vector and G(q) from T and V of the bodies themselves.

    Built from positions and angular velocities (no alpha, beta, eta): link 1's centre of mass,
    link 2's centre of mass, the payload at link 2's tip; theta1 from the horizontal.
    """
    q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2", real=True)
    I1, I2, m1, m2, L1, L2, lc1, lc2, mp, g = sp.symbols("I1 I2 m1 m2 L1 L2 lc1 lc2 mp g")
    q, w = sp.Matrix([q1, q2]), sp.Matrix([w1, w2])

    def point(r):
        pos = sp.Matrix(r)
        vel = pos.jacobian(q) * w
        return pos, vel

    p1, v1 = point([lc1 * sp.cos(q1), lc1 * sp.sin(q1)])
    p2, v2 = point([L1 * sp.cos(q1) + lc2 * sp.cos(q1 + q2), L1 * sp.sin(q1) + lc2 * sp.sin(q1 + q2)])
    pt, vt = point([L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2), L1 * sp.sin(q1) + L2 * sp.sin(q1 + q2)])
    T = (m1 * v1.dot(v1) + I1 * w1**2 + m2 * v2.dot(v2) + I2 * (w1 + w2) ** 2
         + mp * vt.dot(vt)) / 2
    V = g * (m1 * p1[1] + m2 * p2[1] + mp * pt[1])
    D = sp.hessian(T, (w1, w2))
    # d/dt dT/dw = D q'' + (d(dT/dw)/dq) w; the rest of Lagrange's equations is -dT/dq.
    dTdw = sp.Matrix([sp.diff(T, w1), sp.diff(T, w2)])
    cvec = dTdw.jacobian(q) * w - sp.Matrix([sp.diff(T, q1), sp.diff(T, q2)])
    G = sp.Matrix([sp.diff(V, q1), sp.diff(V, q2)])
    args = (q1, q2, w1, w2, I1, I2, m1, m2, L1, L2, lc1, lc2, mp, g)
    return tuple(sp.lambdify(args, expr, "math")
                 for expr in (list(D), list(sp.expand(cvec)), list(G), T + V))


LAGRANGE = _lagrange_reference()


def _reference(which, pr: ArmParams, q, qd):
    f = LAGRANGE[which]
    out = f(q[0], q[1], qd[0], qd[1], pr.I1, pr.I2, pr.m1, pr.m2, pr.L1, pr.L2, pr.lc1, pr.lc2,
            pr.payload_kg, pr.g)
    return np.array(out, dtype=float).reshape(-1) if which < 3 else float(out)


# --- structure --------------------------------------------------------------------------

@settings(max_examples=500, deadline=None)
@given(params_st, pair(angle))
def test_mass_matrix_is_symmetric_positive_definite(pr, q):
    D = TwoLinkArm(pr).mass_matrix(q)
    assert D[0, 1] == D[1, 0]
    assert D[0, 0] > 0 and np.linalg.det(D) > 0
    assert np.all(np.linalg.eigvalsh(D) > 0)


@settings(max_examples=500, deadline=None)
@given(params_st, pair(angle), pair(speed))
def test_mass_matrix_dot_is_the_time_derivative(pr, q, qd):
    arm = TwoLinkArm(pr)
    eps = 1e-6
    fd = (arm.mass_matrix(q + eps * qd) - arm.mass_matrix(q - eps * qd)) / (2 * eps)
    np.testing.assert_allclose(arm.mass_matrix_dot(q, qd), fd, rtol=1e-6, atol=1e-7)


@settings(max_examples=500, deadline=None)
@given(params_st, pair(angle), pair(speed))
def test_property_2_skew_symmetry(pr, q, qd):
    """D' - 2B is skew-symmetric (Property 2), so x^T (D' - 2B) x = 0 for all x."""
    arm = TwoLinkArm(pr)
    N = arm.mass_matrix_dot(q, qd) - 2 * arm.coriolis(q, qd)
    scale = 1.0 + np.abs(N).max()
    np.testing.assert_allclose(N + N.T, 0.0, atol=1e-14 * scale)


@settings(max_examples=500, deadline=None)
@given(params_st, pair(angle), pair(speed))
def test_matrices_match_lagrange_from_geometry(pr, q, qd):
    """D, B q' and G equal Lagrange's equations derived from the bodies' positions."""
    arm = TwoLinkArm(pr)
    np.testing.assert_allclose(arm.mass_matrix(q).reshape(-1), _reference(0, pr, q, qd),
                               rtol=1e-12, atol=1e-12)
    cvec = _reference(1, pr, q, qd)
    np.testing.assert_allclose(arm.coriolis(q, qd) @ qd, cvec, rtol=1e-10,
                               atol=1e-12 * (1 + np.abs(cvec).max() + qd @ qd))
    np.testing.assert_allclose(arm.gravity(q), _reference(2, pr, q, qd), rtol=1e-12, atol=1e-11)
    drives = 0.5 * qd @ arm.drive_inertia() @ qd
    assert arm.energy(q, qd) == pytest.approx(_reference(3, pr, q, qd) + drives,
                                              rel=1e-12, abs=1e-10)


@settings(max_examples=300, deadline=None)
@given(pair(angle))
def test_payload_adds_exactly_the_point_mass_terms(q):
    """With the tip J(q) = d(tip)/dq: D gains mp J^T J and G gains mp g (tip height)'."""
    mp = 2.0
    loaded, bare = TwoLinkArm(ArmParams(payload_kg=mp)), TwoLinkArm(ArmParams(payload_kg=0.0))
    L1, L2, g = 0.36, 0.25, 9.81
    s1, c1, s12, c12 = math.sin(q[0]), math.cos(q[0]), math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    J = np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])
    np.testing.assert_allclose(loaded.mass_matrix(q) - bare.mass_matrix(q), mp * J.T @ J,
                               atol=1e-13)
    np.testing.assert_allclose(loaded.gravity(q) - bare.gravity(q), mp * g * J[1], atol=1e-12)


def test_rigid_body_parameters_with_and_without_load():
    """Eq. 45's (alpha, beta, eta) for Table I, with the 2-kg load and without."""
    assert rigid_body_parameters(ArmParams()) == pytest.approx((2.16635, 0.32311, 0.65088),
                                                               rel=1e-12)
    assert rigid_body_parameters(ArmParams().with_payload(0)) == pytest.approx(
        (1.90715, 0.19811, 0.47088), rel=1e-12)
    assert ArmParams().with_payload(0.0) == ArmParams(payload_kg=0)


# --- the forced plant ---------------------------------------------------------------------

@settings(max_examples=500, deadline=None)
@given(params_st, dist_st, pair(angle), pair(speed), pair(volts), st.floats(0.0, 100.0))
def test_kernel_derivatives_equal_numpy_acceleration(pr, dist, q, qd, v, t):
    arm = TwoLinkArm(pr, dist)
    dx = np.empty(4)
    derivatives(arm.p, arm.dist, t, np.concatenate([q, qd]), v, dx)
    assert np.array_equal(dx[:2], qd)
    acc = arm.acceleration(q, qd, v, t)
    np.testing.assert_allclose(dx[2:], acc, rtol=1e-11, atol=1e-11 * (1 + np.abs(acc).max()))


@settings(max_examples=500, deadline=None)
@given(params_st, dist_st, pair(angle), pair(speed), pair(volts), st.floats(0.0, 100.0))
def test_power_balance(pr, dist, q, qd, v, t):
    """dE/dt = q'^T ((v - h2 q')/h3 - f(q') - u_r): signs of drive, friction and u_r (Eq. 21)."""
    arm = TwoLinkArm(pr, dist)
    qdd = arm.acceleration(q, qd, v, t)
    eps = 1e-6
    dE = (arm.energy(q + eps * qd, qd + eps * qdd) - arm.energy(q - eps * qd, qd - eps * qdd)) / (
        2 * eps)
    tau = (v - np.array(pr.h2) * qd) / np.array(pr.h3) - arm.friction(qd) - arm.disturbance(t)
    power = qd @ tau
    assert dE == pytest.approx(power, rel=1e-5, abs=1e-5 * (1 + abs(power) + arm.energy(q, qd) ** 2))


@settings(max_examples=200, deadline=None)
@given(dist_st, pair(angle), st.floats(0.0, 100.0))
def test_holding_voltage_balances_gravity_and_disturbance(dist, q, t):
    """At rest, v = h3 (G + u_r) gives q'' = 0: u_r stands with G on the left of Eq. 21."""
    arm = TwoLinkArm(ArmParams(), dist)
    v = np.array(arm.params.h3) * (arm.gravity(q) + arm.disturbance(t))
    np.testing.assert_allclose(arm.acceleration(q, [0.0, 0.0], v, t), 0.0, atol=1e-12)


def _naive_rk4_step(arm, x, v, t, h):
    def f(t, x):
        return np.concatenate([x[2:], arm.acceleration(x[:2], x[2:], v, t)])
    k1 = f(t, x)
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


@settings(max_examples=300, deadline=None)
@given(params_st, dist_st, pair(angle), pair(speed), pair(volts), st.floats(0.0, 100.0),
       st.sampled_from([1e-4, 1e-3, 5e-3]))
def test_rk4_kernel_equals_naive_numpy_step(pr, dist, q, qd, v, t0, h):
    arm = TwoLinkArm(pr, dist)
    x0 = np.concatenate([q, qd])
    ref = _naive_rk4_step(arm, x0, v, t0, h)
    x = x0.copy()
    rk4_advance(arm.p, arm.dist, x, v, t0, t0 + h, 1)
    np.testing.assert_allclose(x, ref, rtol=1e-12, atol=1e-12 * (1 + np.abs(ref).max()))
    two = TwoLinkArm(pr, dist).advance(x0, v, t0, t0 + 2 * h, 2)
    np.testing.assert_allclose(two, _naive_rk4_step(arm, ref, v, t0 + h, h),
                               rtol=1e-11, atol=1e-11 * (1 + np.abs(ref).max()))


@settings(max_examples=40, deadline=None)
@given(pair(angle), pair(st.floats(-5.0, 5.0)))
def test_energy_conserved_unforced_frictionless(q, qd):
    """No back-EMF (h2 = 0), v = 0, no friction, no u_r: E is constant.

    Measured (Table I arm, 10 s, 50 seeded states with |q| <= 2 pi, |q'| <= 5 rad/s): the drift
    |E(10 s) - E(0)| relative to the energy scale KE(0) + g1 + g2 is at worst 1.7e-11 at
    h = 1 ms (1.4e-11 without the load) and 2.1e-8 at h = 5 ms, so it is RK4's truncation
    (about h^4), not round-off. The bound asserted (h = 1 ms) is 1e-9.
    """
    arm = TwoLinkArm(dataclasses.replace(ArmParams(), h2=(0.0, 0.0)))
    x0 = np.concatenate([q, qd])
    E0 = arm.energy(q, qd)
    scale = 0.5 * qd @ (arm.mass_matrix(q) + arm.drive_inertia()) @ qd + arm.gravity([0, 0]).sum()
    x = arm.advance(x0, [0.0, 0.0], 0.0, 10.0, 10_000)
    assert abs(arm.energy(x[:2], x[2:]) - E0) / scale < 1e-9
    assert not np.array_equal(x, x0)


def test_back_emf_dissipates():
    """With h2 > 0 (Table III) and v = 0 the arm loses energy every step."""
    arm = TwoLinkArm(ArmParams())
    x = np.array([0.5, 1.0, 3.0, -2.0])
    E = [arm.energy(x[:2], x[2:])]
    for k in range(50):
        x = arm.advance(x, [0.0, 0.0], 1e-3 * k, 1e-3 * (k + 1), 1)
        E.append(arm.energy(x[:2], x[2:]))
    assert np.all(np.diff(E) < 0)


def test_coulomb_friction_is_exact_sign():
    arm = TwoLinkArm(ArmParams(viscous=(0.5, 0.25), coulomb=(1.5, 2.0)))
    np.testing.assert_array_equal(arm.friction([0.0, -0.0]), [0.0, 0.0])
    np.testing.assert_array_equal(arm.friction([1e-300, -2.0]), [1.5, -2.5])


def test_determinism_identical_bits():
    dist = [[0.5, 1.0, 3.0], [-0.2, 0.3, 7.0]]
    pr = ArmParams(viscous=(0.1, 0.2), coulomb=(0.3, 0.4))
    x0 = np.array([0.1, -0.4, 0.7, 1.3])
    runs = []
    for _ in range(2):
        arm = TwoLinkArm(pr, dist)
        x = x0.copy()
        for k in range(20):
            x = arm.advance(x, [2.0, -1.0], 0.015 * k, 0.015 * (k + 1), 15)
        runs.append(x.tobytes())
    assert runs[0] == runs[1]
    arm = TwoLinkArm(pr, dist)
    y = x0.copy()
    rk4_advance(arm.p, arm.dist, y, np.array([2.0, -1.0]), 0.0, 0.015, 15)
    assert arm.advance(x0, [2.0, -1.0], 0.0, 0.015, 15).tobytes() == y.tobytes()


# --- validation ---------------------------------------------------------------------------

POSITIVE = ["I1", "I2", "m1", "m2", "L1", "L2", "lc1", "lc2", "g"]
PAIRS_POSITIVE = ["h1", "h3"]
PAIRS_NONNEGATIVE = ["h2", "viscous", "coulomb"]


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, "x", None])
def test_config_error_names_scalar_field(name, bad):
    with pytest.raises(ConfigError) as e:
        ArmParams(**{name: bad})
    assert e.value.name == name and str(e.value).startswith(f"{name}: must be")


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf, "heavy"])
def test_config_error_payload(bad):
    with pytest.raises(ConfigError) as e:
        ArmParams(payload_kg=bad)
    assert e.value.name == "payload_kg"
    with pytest.raises(ConfigError):
        ArmParams().with_payload(bad)


def test_config_error_payload_message():
    with pytest.raises(ConfigError, match=r"^payload_kg: must be a finite number >= 0 \(got -1.0\)$"):
        ArmParams(payload_kg=-1.0)


@pytest.mark.parametrize("name", PAIRS_POSITIVE + PAIRS_NONNEGATIVE)
def test_config_error_names_pair_field(name):
    for bad in [(1.0,), (1.0, 2.0, 3.0), 5.0]:
        with pytest.raises(ConfigError) as e:
            ArmParams(**{name: bad})
        assert e.value.name == name
    for bad in [-1.0, math.nan, math.inf]:
        with pytest.raises(ConfigError) as e:
            ArmParams(**{name: (1.0, bad)})
        assert e.value.name == f"{name}[1]"
    if name in PAIRS_POSITIVE:
        with pytest.raises(ConfigError):
            ArmParams(**{name: (0.0, 1.0)})
    else:
        assert getattr(ArmParams(**{name: (0.0, 0.0)}), name) == (0.0, 0.0)


def test_zero_payload_and_friction_allowed_and_normalised():
    pr = ArmParams(payload_kg=0, viscous=np.array([1, 2]), coulomb=[0, 1])
    assert pr.payload_kg == 0.0 and pr.viscous == (1.0, 2.0) and pr.coulomb == (0.0, 1.0)
    assert hash(pr) == hash(ArmParams(payload_kg=0.0, viscous=(1.0, 2.0), coulomb=(0.0, 1.0)))


def test_as_array_is_float64_and_round_trips():
    from smc68k.hostsim import arm_params as ap
    pr = ArmParams(viscous=(0.1, 0.2), coulomb=(0.3, 0.4))
    p = pr.as_array()
    assert p.dtype == np.float64 and p.shape == (ap.P_SIZE,)
    assert (p[ap.P_I1], p[ap.P_M2], p[ap.P_LC2], p[ap.P_MP], p[ap.P_G]) == (
        pr.I1, pr.m2, pr.lc2, pr.payload_kg, pr.g)
    for base, value in ((ap.P_H1, pr.h1), (ap.P_H2, pr.h2), (ap.P_H3, pr.h3),
                        (ap.P_FV, pr.viscous), (ap.P_FC, pr.coulomb)):
        assert tuple(p[base:base + 2]) == value


def test_twolinkarm_rejects_bad_arguments():
    with pytest.raises(ConfigError) as e:
        TwoLinkArm(disturbance=np.zeros((3, 2)))
    assert e.value.name == "disturbance"
    with pytest.raises(ConfigError):
        TwoLinkArm(disturbance=[[0, 0, math.nan], [0, 0, 0]])
    with pytest.raises(ConfigError):
        TwoLinkArm(params={"m1": 1.0})
    arm = TwoLinkArm()
    x = np.zeros(4)
    for kwargs, name in [(dict(n=0), "n"), (dict(n=1.5), "n"), (dict(n=True), "n"),
                         (dict(t1=-1.0), "t1"), (dict(t0=math.nan), "t0"),
                         (dict(x=np.zeros(3)), "x"), (dict(v=np.zeros(3)), "v")]:
        args = dict(x=x, v=np.zeros(2), t0=0.0, t1=0.01, n=10) | kwargs
        with pytest.raises(ConfigError) as e:
            arm.advance(**args)
        assert e.value.name == name
    with pytest.raises(ConfigError):
        arm.mass_matrix([0.0, 0.0, 0.0])


def test_gear_ratio_has_one_place_the_encoder_scale():
    """The dynamics are referred to the joint; the harmonic drive's ratio only scales the
    motor-shaft encoder, so it is BoardConfig's alone (issue 11: two gears, one unused)."""
    from smc68k.emulator.peripherals import BoardConfig
    assert "gear" not in {f.name for f in dataclasses.fields(ArmParams)}
    with pytest.raises(TypeError):
        ArmParams(gear=60.0)
    board = BoardConfig(counts_per_turn=2000, gear=30.0)
    assert board.counts_per_rad == 2000 * 30.0 / (2 * math.pi)
