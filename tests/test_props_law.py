"""The smoothed law's Lyapunov derivative (Eq. 38) outside the boundary layer, on arbitrary states.

With ``V = ½ sᵀ D s`` and the arm's model ``D q'' + B q' + G = u`` (Eq. 45: its D and B,
the plant's own, ``hostsim.plant.TwoLinkArm``; G the regressor's gravity column
``(α cos θ1 + η cos(θ1+θ2), η cos(θ1+θ2)) g / l1``), along the motion

    V' = sᵀ (u − D q̈r − B q̇r − G) + ½ sᵀ (Ḋ − 2B) s,

and with ``Φ (α, β, η)ᵀ = D q̈r + B q̇r + G``, ``Ḋ − 2B`` skew and ``u = −Φψ − Kd s``:
``V' = −sᵀ Kd s − Σ φ_i (ψ_i + α_i)`` (also written ``+ Σ φ_i (−ψ_i − α_i)``, the same
sum).  For ``|φ_i| ≥ ε_i`` the smoothed ψ_i of Eq. 36 has
``φ_i ψ_i = β̂_i φ_i² / (|φ_i| + δ_i) ≥ β̂_i |φ_i| ε_i / (ε_i + δ_i) ≥ |α_i| |φ_i|`` by
Eq. 37, so every term of the sum is ≤ 0 and ``V' ≤ −sᵀ Kd s``.  The plant's true
rigid-body gravity differs from G (Eq. 45's gravity column is a point-mass simplification;
the plant's gravity is the links' own): that difference is unmodelled dynamics (Eq. 21's
u_r), outside this theorem, and not used here.
"""
import math

import numpy as np
from hypothesis import assume, given, strategies as st

from smc68k.emulator.evaluate import evaluate
from smc68k.emulator.testing import arm_states, eq37_arms, eq37_firmwares
from smc68k.firmware import law, regressor
from smc68k.hostsim.arm_params import rigid_body_parameters
from smc68k.hostsim.plant import TwoLinkArm

GAINS = st.floats(0.5, 20.0)
CASES = eq37_arms().flatmap(lambda arm: st.tuples(
    st.just(arm), eq37_firmwares(arm, sigma_s=GAINS, sigma_d=GAINS), arm_states(arm),
    arm_states(arm), st.tuples(st.floats(-20.0, 20.0), st.floats(-20.0, 20.0))))


def firmware_law(cfg, theta, omega, qr_dot, qr_ddot, s):
    """(φ, ψ, u) of the firmware's regressor and smoothed law, traced and run in float64."""
    def step(fw, *a):
        phi = regressor.regressor(fw, a[0:2], a[2:4], a[4:6], a[6:8], cfg.g / cfg.l1)
        varphi = law.phi_transpose_s(phi, a[8:10])
        psi = law.switching(fw, varphi, cfg.beta_hat, cfg.delta, "smooth")
        return varphi, psi, law.control(phi, psi, a[8:10], cfg.sigma_d)
    out, _ = evaluate(step, [*theta, *omega, *qr_dot, *qr_ddot, *s])
    return np.array(out[0:3]), np.array(out[3:6]), np.array(out[6:8])


@given(CASES)
def test_lyapunov_derivative_outside_the_boundary_layer(case):
    arm, cfg, x, xd, qd_ddot = case
    assert math.isclose(cfg.g / cfg.l1, arm.g / arm.L1)       # the model's e is the arm's
    q, q_dot, qd, qd_dot = x[:2], x[2:], xd[:2], xd[2:]
    lam = cfg.sigma_s
    e, e_dot = q - qd, q_dot - qd_dot
    qr_dot, qr_ddot = qd_dot - lam * e, np.array(qd_ddot) - lam * e_dot      # Eq. 5
    s = e_dot + lam * e                                                       # Eq. 8
    varphi, psi, u = firmware_law(cfg, q, q_dot, qr_dot, qr_ddot, s)
    assume(np.all(np.abs(varphi) >= np.array(cfg.epsilon)))

    plant = TwoLinkArm(arm)
    a = np.array(rigid_body_parameters(arm))                                  # (α, β, η)
    D, D_dot, B = plant.mass_matrix(q), plant.mass_matrix_dot(q, q_dot), plant.coriolis(q, q_dot)
    c12 = math.cos(q[0] + q[1])
    G = cfg.g / cfg.l1 * np.array([a[0] * math.cos(q[0]) + a[2] * c12, a[2] * c12])
    model = u - D @ qr_ddot - B @ qr_dot - G
    v_dot = s @ model + 0.5 * s @ (D_dot - 2.0 * B) @ s
    kd_term = cfg.sigma_d * (s @ s)
    scale = 1.0 + np.abs(s) @ (np.abs(u) + np.abs(D) @ np.abs(qr_ddot) + np.abs(B) @ np.abs(qr_dot)
                               + np.abs(G)) + np.abs(s) @ (np.abs(D_dot) + 2 * np.abs(B)) @ np.abs(s)
    tol = 1e-10 * scale
    assert v_dot <= -kd_term + tol, (v_dot, -kd_term, varphi, psi)
    assert math.isclose(v_dot, -kd_term - varphi @ (psi + a), abs_tol=tol)
