"""The two-link arm of the paper's experiment with its drives, integrated by fixed-step RK4.

Joint angles: theta1 from the horizontal, theta2 relative to link 1. The links obey Eq. 21,

    D(q) q'' + B(q, q') q' + G(q) + u_r = tau,

with the true rigid-body D, with B built per Eq. 3 (so D' - 2B is skew-symmetric, Property 2)
and with rigid-body gravity G. The drives (Eqs. 43-44) deliver the joint torque
``tau_i = (v_i - h1i q_i'' - h2i q_i') / h3i`` for the amplifier input v_i in volts, so

    (D(q) + diag(h1/h3)) q'' = (v - h2 q') / h3 - B q' - G - f(q') - u_r(t),

where ``f = viscous q' + coulomb sgn(q')`` is joint friction and
``u_r_i(t) = offset_i + amplitude_i sin(omega_i t)`` the torque disturbance. Both stand on the
left of Eq. 21 with D, B and G, as in the paper: a positive u_r opposes a positive drive torque.

Coulomb friction uses the exact sign, ``sgn(0) = 0``, unsmoothed: it is the paper's
``F_c sgn(q')``, it needs no extra parameter, and fixed-step RK4 over it is deterministic (near
zero speed it chatters by about ``coulomb * h / inertia``, well below encoder resolution for
h = 1 ms).

The kernels take ``p = ArmParams.as_array()``, ``dist`` a float64 (2, 3) array with rows
(offset, amplitude, omega) per joint, and the state ``x = [q1, q2, q1', q2']``.

With the drive electrics on (hostsim.drive) the state carries the two armature currents,
``x = [q1, q2, q1', q2', i1, i2]``, and ``p`` the drive block (``hostsim.drive.plant_vector``);
the drive torque is then ``Kt N i`` instead of ``(v - h2 q') / h3``.  The state's length
selects the model, so the four-entry plant computes exactly what it did before.
"""

import math
import numbers

import numpy as np
from numba import njit

from smc68k.emulator.errors import ConfigError, require
from smc68k.hostsim.arm_params import (
                                       P_FC, P_FV, P_H1, P_H2, P_H3, ArmParams, gravity_coefficients_k, rigid_body_k,
                                       rigid_body_parameters,
                                       )
from smc68k.hostsim.drive import D_GAIN, D_IMAX, D_KE, D_KT, D_L, D_R, D_VMAX, N_STATE_ELECTRIC

__all__ = [
    "ArmParams", "rigid_body_parameters", "TwoLinkArm", "no_disturbance",
    "mass_matrix_k", "mass_matrices_k", "coriolis_k", "gravity_k", "friction_k", "disturbance_k",
    "derivatives", "derivatives_electric", "rk4_advance",
]


# --- scalar pieces, shared by the array helpers and by derivatives (no allocation) ---------

@njit(cache=True)
def _mass_entries(p, q2):
    """(D11, D12, D22) of the link inertia matrix D(q) (Eq. 45's left matrix, true bodies)."""
    alpha, beta, eta = rigid_body_k(p)
    ec2 = eta * math.cos(q2)
    return alpha + beta + 2.0 * ec2, beta + ec2, beta


@njit(cache=True)
def _coriolis_entries(p, q2, qd1, qd2):
    """(B11, B12, B21, B22) of B(q, q') per Eq. 3: ``h = -eta sin q2``,
    ``B = [[h q2', h (q1' + q2')], [-h q1', 0]]``."""
    _, _, eta = rigid_body_k(p)
    h = -eta * math.sin(q2)
    return h * qd2, h * (qd1 + qd2), -h * qd1, 0.0


@njit(cache=True)
def _gravity_entries(p, q1, q2):
    """(G1, G2): rigid-body gravity torques, theta1 from the horizontal."""
    g1, g2 = gravity_coefficients_k(p)
    c12 = g2 * math.cos(q1 + q2)
    return g1 * math.cos(q1) + c12, c12


@njit(cache=True)
def _sgn(x):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True)
def _friction(p, i, qd):
    """Joint friction torque on joint i: ``viscous_i q' + coulomb_i sgn(q')``."""
    return p[P_FV + i] * qd + p[P_FC + i] * _sgn(qd)


@njit(cache=True)
def _disturbance(dist, i, t):
    """u_r_i(t) = offset_i + amplitude_i sin(omega_i t) (Eq. 21's u_r, parametric form)."""
    return dist[i, 0] + dist[i, 1] * math.sin(dist[i, 2] * t)


# --- array helpers ------------------------------------------------------------------------

@njit(cache=True)
def mass_matrix_k(p, q, out):
    """Write D(q) (2x2, link inertia only, drives excluded) into ``out``."""
    d11, d12, d22 = _mass_entries(p, q[1])
    out[0, 0] = d11
    out[0, 1] = d12
    out[1, 0] = d12
    out[1, 1] = d22


@njit(cache=True)
def mass_matrices_k(p, q2, out):
    """Write D at each pose of ``q2`` (θ2; D depends on it alone) into ``out`` (n x 2 x 2)."""
    for i in range(q2.shape[0]):
        d11, d12, d22 = _mass_entries(p, q2[i])
        out[i, 0, 0] = d11
        out[i, 0, 1] = d12
        out[i, 1, 0] = d12
        out[i, 1, 1] = d22


@njit(cache=True)
def coriolis_k(p, q, qd, out):
    """Write B(q, q') of Eq. 1, built per Eq. 3, into ``out`` (2x2)."""
    b11, b12, b21, b22 = _coriolis_entries(p, q[1], qd[0], qd[1])
    out[0, 0] = b11
    out[0, 1] = b12
    out[1, 0] = b21
    out[1, 1] = b22


@njit(cache=True)
def gravity_k(p, q, out):
    """Write G(q) (2,) into ``out``."""
    g1, g2 = _gravity_entries(p, q[0], q[1])
    out[0] = g1
    out[1] = g2


@njit(cache=True)
def friction_k(p, qd, out):
    """Write the joint friction torques f(q') (2,) into ``out``."""
    out[0] = _friction(p, 0, qd[0])
    out[1] = _friction(p, 1, qd[1])


@njit(cache=True)
def disturbance_k(dist, t, out):
    """Write u_r(t) (2,) into ``out``."""
    out[0] = _disturbance(dist, 0, t)
    out[1] = _disturbance(dist, 1, t)


# --- the plant ----------------------------------------------------------------------------

@njit(cache=True)
def _link_accelerations(p, dist, t, x, tau1, tau2, dx):
    """Write [q', q''] into dx[:4] for the drive torques tau at zero drive acceleration."""
    dx[0] = x[2]
    dx[1] = x[3]
    dx[2], dx[3] = _accelerations(p, dist, t, x[0], x[1], x[2], x[3], tau1, tau2)


@njit(cache=True)
def _accelerations(p, dist, t, q1, q2, qd1, qd2, tau1, tau2):
    """q'' of the links for the drive torques tau (Eq. 21 with the drives' inertia)."""
    d11, d12, d22 = _mass_entries(p, q2)
    b11, b12, b21, b22 = _coriolis_entries(p, q2, qd1, qd2)
    g1, g2 = _gravity_entries(p, q1, q2)
    # Right-hand side: the drive torque minus the link's own terms.
    r1 = (tau1 - (b11 * qd1 + b12 * qd2) - g1
          - _friction(p, 0, qd1) - _disturbance(dist, 0, t))
    r2 = (tau2 - (b21 * qd1 + b22 * qd2) - g2
          - _friction(p, 1, qd2) - _disturbance(dist, 1, t))
    # The drive inertia h1/h3 adds to the diagonal; solve the 2x2 system by Cramer's rule.
    m11 = d11 + p[P_H1] / p[P_H3]
    m22 = d22 + p[P_H1 + 1] / p[P_H3 + 1]
    det = m11 * m22 - d12 * d12
    return (m22 * r1 - d12 * r2) / det, (m11 * r2 - d12 * r1) / det


@njit(cache=True)
def _voltage_accelerations(p, dist, t, q1, q2, qd1, qd2, v):
    """q'' for the volts v held (the drive torque of Eqs. 43-44)."""
    return _accelerations(p, dist, t, q1, q2, qd1, qd2, (v[0] - p[P_H2] * qd1) / p[P_H3],
                          (v[1] - p[P_H2 + 1] * qd2) / p[P_H3 + 1])


@njit(cache=True)
def derivatives(p, dist, t, x, v, dx):
    """Write x' = [q', q''] for state x, volts v held, at time t (Eqs. 21, 43-44)."""
    _link_accelerations(p, dist, t, x, (v[0] - p[P_H2] * x[2]) / p[P_H3],
                        (v[1] - p[P_H2 + 1] * x[3]) / p[P_H3 + 1], dx)


@njit(cache=True)
def _current_rate(p, i, current, v, qd):
    """di/dt of joint i's armature: ``(V_a - R i - Ke q') / L`` with the amplifier's output
    ``V_a = clip(gain v, +-amp_volts)``; zero at the current limit when it would push past it
    (the amplifier's current loop holds the limit)."""
    vmax = p[D_VMAX]
    va = min(max(p[D_GAIN + i] * v, -vmax), vmax)
    rate = (va - p[D_R + i] * current - p[D_KE + i] * qd) / p[D_L + i]
    imax = p[D_IMAX]
    if (current >= imax and rate > 0.0) or (current <= -imax and rate < 0.0):
        return 0.0
    return rate


@njit(cache=True)
def derivatives_electric(p, dist, t, x, v, dx):
    """Write x' = [q', q'', i'] for the six-entry state of the drive electrics
    (hostsim.drive): the drive torque is ``Kt N i``."""
    dx[4] = _current_rate(p, 0, x[4], v[0], x[2])
    dx[5] = _current_rate(p, 1, x[5], v[1], x[3])
    _link_accelerations(p, dist, t, x, p[D_KT] * x[4], p[D_KT + 1] * x[5], dx)


@njit(cache=True)
def _stage(p, dist, t, q1, q2, qd1, qd2, i1, i2, v, electric):
    """q'' and the currents' rates i' at one RK4 stage: the drive torque of Eqs. 43-44 for
    the volts v held, or with the drive electrics ``Kt N i`` (i' = 0 without them)."""
    if electric:
        a1, a2 = _accelerations(p, dist, t, q1, q2, qd1, qd2, p[D_KT] * i1, p[D_KT + 1] * i2)
        return a1, a2, _current_rate(p, 0, i1, v[0], qd1), _current_rate(p, 1, i2, v[1], qd2)
    a1, a2 = _voltage_accelerations(p, dist, t, q1, q2, qd1, qd2, v)
    return a1, a2, 0.0, 0.0


@njit(cache=True, inline="always")
def _rk4(p, dist, x, v, t0, t1, n, electric):
    """:func:`rk4_advance` on scalars (no work arrays: the loop calls it up to three times
    a sample).  Inlined with ``electric`` a constant, so each model's copy carries nothing
    of the other's: with the electrics the state carries the two armature currents, held
    within the current limit after every step (RK4's stages may overshoot its corner).
    Each stage's q' is the previous stage's speeds, as :func:`derivatives` writes it."""
    h = (t1 - t0) / n
    x0, x1, x2, x3 = x[0], x[1], x[2], x[3]
    i1, i2 = (x[4], x[5]) if electric else (0.0, 0.0)
    for k in range(n):
        t = t0 + k * h
        a1, a2, r1, r2 = _stage(p, dist, t, x0, x1, x2, x3, i1, i2, v, electric)
        s0, s1 = x0 + 0.5 * h * x2, x1 + 0.5 * h * x3
        s2, s3 = x2 + 0.5 * h * a1, x3 + 0.5 * h * a2
        j1, j2 = i1 + 0.5 * h * r1, i2 + 0.5 * h * r2
        b1, b2, m1, m2 = _stage(p, dist, t + 0.5 * h, s0, s1, s2, s3, j1, j2, v, electric)
        u0, u1 = x0 + 0.5 * h * s2, x1 + 0.5 * h * s3
        u2, u3 = x2 + 0.5 * h * b1, x3 + 0.5 * h * b2
        l1, l2 = i1 + 0.5 * h * m1, i2 + 0.5 * h * m2
        c1, c2, n1, n2 = _stage(p, dist, t + 0.5 * h, u0, u1, u2, u3, l1, l2, v, electric)
        w0, w1 = x0 + h * u2, x1 + h * u3
        w2, w3 = x2 + h * c1, x3 + h * c2
        o1, o2 = i1 + h * n1, i2 + h * n2
        d1, d2, e1, e2 = _stage(p, dist, t + h, w0, w1, w2, w3, o1, o2, v, electric)
        x0 += (h / 6.0) * (x2 + 2.0 * s2 + 2.0 * u2 + w2)
        x1 += (h / 6.0) * (x3 + 2.0 * s3 + 2.0 * u3 + w3)
        x2 += (h / 6.0) * (a1 + 2.0 * b1 + 2.0 * c1 + d1)
        x3 += (h / 6.0) * (a2 + 2.0 * b2 + 2.0 * c2 + d2)
        if electric:
            i1 += (h / 6.0) * (r1 + 2.0 * m1 + 2.0 * n1 + e1)
            i2 += (h / 6.0) * (r2 + 2.0 * m2 + 2.0 * n2 + e2)
            i1 = min(max(i1, -p[D_IMAX]), p[D_IMAX])
            i2 = min(max(i2, -p[D_IMAX]), p[D_IMAX])
    x[0], x[1], x[2], x[3] = x0, x1, x2, x3
    if electric:
        x[4], x[5] = i1, i2


@njit(cache=True)
def rk4_advance(p, dist, x, v, t0, t1, n):
    """Advance x in place from t0 to t1 by n classical RK4 steps of (t1 - t0) / n, v held.

    Step k starts at ``t0 + k h`` (computed, not accumulated, so a run's times do not drift).
    The state's length selects the model, once per call: four entries, Eqs. 43-44
    (:func:`derivatives`); six, the drive electrics (:func:`derivatives_electric`).  One
    integrator serves both, without allocation.
    """
    if x.shape[0] == N_STATE_ELECTRIC:
        _rk4(p, dist, x, v, t0, t1, n, True)
    else:
        _rk4(p, dist, x, v, t0, t1, n, False)


# --- public API ---------------------------------------------------------------------------

def no_disturbance() -> np.ndarray:
    """The (2, 3) disturbance array with u_r = 0."""
    return np.zeros((2, 3))


def _vector(name: str, value, size: int) -> np.ndarray:
    a = np.asarray(value, dtype=np.float64)
    require(a.shape == (size,), name, f"an array of shape ({size},)", getattr(value, "shape", value))
    return np.ascontiguousarray(a)


class TwoLinkArm:
    """The arm with its drives; SI units at the joint, v in volts at the amplifier input.

    ``disturbance`` is None (no u_r) or a (2, 3) array-like with rows (offset N m,
    amplitude N m, omega rad/s) for joints 1 and 2: ``u_r_i = offset_i + amplitude_i
    sin(omega_i t)``, standing with G on the left of Eq. 21.
    """

    def __init__(self, params: ArmParams = ArmParams(), disturbance=None):
        if not isinstance(params, ArmParams):
            raise ConfigError("params", "an ArmParams", params)
        dist = no_disturbance() if disturbance is None else np.array(disturbance, dtype=np.float64)
        require(dist.shape == (2, 3), "disturbance",
                "a (2, 3) array of rows (offset, amplitude, omega)", dist.shape)
        require(bool(np.all(np.isfinite(dist))), "disturbance", "finite", dist.tolist())
        self.params = params
        self.p = params.as_array()
        self.dist = np.ascontiguousarray(dist)

    def mass_matrix(self, q) -> np.ndarray:
        """D(q), the links' inertia matrix (drive inertia not included)."""
        out = np.empty((2, 2))
        mass_matrix_k(self.p, _vector("q", q, 2), out)
        return out

    def mass_matrices(self, q2) -> np.ndarray:
        """D at each pose θ2 of the array ``q2`` (n x 2 x 2; :meth:`mass_matrix` for each)."""
        q2 = np.ascontiguousarray(q2, dtype=np.float64)
        out = np.empty((q2.shape[0], 2, 2))
        mass_matrices_k(self.p, q2, out)
        return out

    def mass_matrix_dot(self, q, qd) -> np.ndarray:
        """dD/dt along q' (analytic): ``-eta sin q2 q2' [[2, 1], [1, 0]]``."""
        q = _vector("q", q, 2)
        qd = _vector("qd", qd, 2)
        _, _, eta = rigid_body_k(self.p)
        return -eta * math.sin(q[1]) * qd[1] * np.array([[2.0, 1.0], [1.0, 0.0]])

    def coriolis(self, q, qd) -> np.ndarray:
        """B(q, q') of Eq. 1 (built per Eq. 3); B q' is the Coriolis/centripetal torque."""
        out = np.empty((2, 2))
        coriolis_k(self.p, _vector("q", q, 2), _vector("qd", qd, 2), out)
        return out

    def gravity(self, q) -> np.ndarray:
        """G(q), rigid-body gravity torques."""
        out = np.empty(2)
        gravity_k(self.p, _vector("q", q, 2), out)
        return out

    def friction(self, qd) -> np.ndarray:
        """Joint friction torques ``viscous q' + coulomb sgn(q')``."""
        out = np.empty(2)
        friction_k(self.p, _vector("qd", qd, 2), out)
        return out

    def disturbance(self, t: float) -> np.ndarray:
        """u_r(t) of Eq. 21."""
        out = np.empty(2)
        disturbance_k(self.dist, float(t), out)
        return out

    def drive_inertia(self) -> np.ndarray:
        """diag(h1/h3), the drives' inertia reflected to the joints (Eqs. 43-44)."""
        pr = self.params
        return np.diag([pr.h1[0] / pr.h3[0], pr.h1[1] / pr.h3[1]])

    def acceleration(self, q, qd, v, t=0.0) -> np.ndarray:
        """q'' from Eqs. 21 and 43-44, assembled in NumPy from the matrices above."""
        q, qd, v = _vector("q", q, 2), _vector("qd", qd, 2), _vector("v", v, 2)
        pr = self.params
        h2 = np.array(pr.h2)
        h3 = np.array(pr.h3)
        rhs = ((v - h2 * qd) / h3 - self.coriolis(q, qd) @ qd - self.gravity(q)
               - self.friction(qd) - self.disturbance(t))
        return np.linalg.solve(self.mass_matrix(q) + self.drive_inertia(), rhs)

    def energy(self, q, qd) -> float:
        """Link kinetic energy + drive kinetic energy ``0.5 sum(h1/h3 q'^2)`` + potential.

        The potential is zero with both links horizontal (theta1 = theta2 = 0 at height 0).
        """
        q, qd = _vector("q", q, 2), _vector("qd", qd, 2)
        g1, g2 = gravity_coefficients_k(self.p)
        kinetic = 0.5 * qd @ (self.mass_matrix(q) + self.drive_inertia()) @ qd
        return float(kinetic + g1 * math.sin(q[0]) + g2 * math.sin(q[0] + q[1]))

    def advance(self, x, v, t0, t1, n) -> np.ndarray:
        """The state at t1 from x at t0, v held, by n RK4 steps (wraps :func:`rk4_advance`)."""
        x = _vector("x", x, 4).copy()
        v = _vector("v", v, 2)
        require(isinstance(n, numbers.Integral) and not isinstance(n, bool) and n >= 1,
                "n", "an integer >= 1", n)
        t0, t1 = float(t0), float(t1)
        require(math.isfinite(t0), "t0", "finite", t0)
        require(math.isfinite(t1) and t1 >= t0, "t1", "finite and >= t0", t1)
        rk4_advance(self.p, self.dist, x, v, t0, t1, int(n))
        return x
