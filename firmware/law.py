"""Switching functions (Eqs. 16, 36), the control law (Eq. 10) and the drive voltage (Eq. 43-44)."""
from __future__ import annotations

__all__ = ["phi_transpose_s", "switching", "control", "drive_voltage"]


def phi_transpose_s(phi, s):
    """φ = Φᵀ s (the argument of the switching functions, Eq. 36)."""
    phi11, phi12, phi13, phi23 = phi
    return (phi11 * s[0], phi12 * (s[0] + s[1]), phi13 * s[0] + phi23 * s[1])


def switching(fw, varphi, beta_hat, delta, law="smooth"):
    """ψ_i = β̂_i φ_i / (|φ_i| + δ_i) (Eq. 36) or β̂_i sgn φ_i (Eq. 16).

    Φ is the standard regressor, Φ (α, β, η)ᵀ = D q̈r + B q̇r + G (the paper's Eq. 12 defines
    it with the opposite sign), so the law reads u = −Φψ − Kd s.
    """
    psi = []
    for v, b, d in zip(varphi, beta_hat, delta):
        if law == "smooth":
            psi.append(b * v / (abs(v) + d))
        else:
            c = fw.cmp(v, 0.0)
            psi.append(fw.select(fw.is_zero(c), 0.0, fw.select(fw.negative(c), -b, b)))
    return psi


def control(phi, psi, s, sigma_d):
    """u = −Φψ − Kd s with Kd = σd I (Eq. 10)."""
    phi11, phi12, phi13, phi23 = phi
    u1 = -(phi11 * psi[0] + phi12 * psi[1] + phi13 * psi[2]) - sigma_d * s[0]
    u2 = -(phi12 * psi[1] + phi23 * psi[2]) - sigma_d * s[1]
    return u1, u2


def drive_voltage(u, omega, h2, h3):
    """v_i = h3i u_i + h2i θ̇_i: the amplifier input for joint torque u (Eqs. 43-45)."""
    return tuple(h3[i] * u[i] + h2[i] * omega[i] for i in range(2))
