"""The regressor Φ (2×3) of the two-link arm (Eq. 45), the paper's misprint in Φ11 corrected.

With parameters (α, β, η) and e = g/l1 (the standard sign: the paper's Eq. 12 defines Φ
with a minus, D q̈r + B q̇r + G = −Φ α):
    Φ11 = q̈r1 + e cos θ1          (the paper prints cos θ2)
    Φ12 = Φ22 = q̈r1 + q̈r2,  Φ21 = 0
    Φ13 = (2 q̈r1 + q̈r2) cos θ2 − (θ̇2 q̇r1 + (θ̇1 + θ̇2) q̇r2) sin θ2 + e cos(θ1+θ2)
    Φ23 = θ̇1 q̇r1 sin θ2 + q̈r1 cos θ2 + e cos(θ1+θ2)
so that Φ (α, β, η)ᵀ = D q̈r + B q̇r + G of Eq. 45.
"""
from __future__ import annotations

from smc68k.firmware.runtime import mathlib

__all__ = ["trig", "regressor"]


def trig(fw, theta1, theta2, factored: bool):
    """(cos θ1, sin θ2, cos θ2, cos(θ1+θ2)) as the regressor needs them.

    Plain: one runtime call per function, as the formulas read.  Factored: one
    sin/cos call per angle and cos(θ1+θ2) = cos θ1 cos θ2 − sin θ1 sin θ2.
    """
    if factored:
        s1, c1 = mathlib.sincos(fw, theta1)
        s2, c2 = mathlib.sincos(fw, theta2)
        return c1, s2, c2, c1 * c2 - s1 * s2
    return (mathlib.cos(fw, theta1), mathlib.sin(fw, theta2), mathlib.cos(fw, theta2),
            mathlib.cos(fw, theta1 + theta2))


def regressor(fw, theta, omega, qr_dot, qr_ddot, e, factored=False):
    """Φ11, Φ12 (= Φ22), Φ13, Φ23 (Φ21 = 0)."""
    c1, s2, c2, c12 = trig(fw, theta[0], theta[1], factored)
    e_c12 = e * c12
    phi11 = qr_ddot[0] + e * c1
    phi12 = qr_ddot[0] + qr_ddot[1]
    phi13 = ((qr_ddot[0] + qr_ddot[0] + qr_ddot[1]) * c2
             - (omega[1] * qr_dot[0] + (omega[0] + omega[1]) * qr_dot[1]) * s2 + e_c12)
    phi23 = omega[0] * qr_dot[0] * s2 + qr_ddot[0] * c2 + e_c12
    return phi11, phi12, phi13, phi23
