"""Parameters of the paper's two-link arm and its drives (Tables I and III).

Units are SI at the joint: kg, m, kg m^2, s, rad; the drive constants of Eqs. 43-44 take volts at
the amplifier input, ``v_i = h1i theta_i'' + h2i theta_i' + h3i tau_i``.

:meth:`ArmParams.as_array` flattens the parameters into one float64 vector for the numba kernels;
its layout is given by the ``P_*`` index constants below (pairs occupy two slots, joint 1 first).
"""

from dataclasses import dataclass, fields, replace

import numpy as np
from numba import njit

from smc68k.emulator.errors import ConfigError, nonnegative, positive

__all__ = [
    "ArmParams", "rigid_body_parameters", "rigid_body_k", "gravity_coefficients_k",
    "P_I1", "P_I2", "P_M1", "P_M2", "P_L1", "P_L2", "P_LC1", "P_LC2", "P_MP", "P_G",
    "P_H1", "P_H2", "P_H3", "P_FV", "P_FC", "P_SIZE",
]

# Layout of ArmParams.as_array(). Pair entries: index is joint 1, index + 1 is joint 2.
P_I1, P_I2, P_M1, P_M2 = 0, 1, 2, 3
P_L1, P_L2, P_LC1, P_LC2 = 4, 5, 6, 7
P_MP, P_G = 8, 9
P_H1, P_H2, P_H3 = 10, 12, 14
P_FV, P_FC = 16, 18
P_SIZE = 20

_POSITIVE = ("I1", "I2", "m1", "m2", "L1", "L2", "lc1", "lc2", "g")
_NONNEGATIVE = ("payload_kg",)
_POSITIVE_PAIRS = ("h1", "h3")
_NONNEGATIVE_PAIRS = ("h2", "viscous", "coulomb")


def _pair(name: str, value, check) -> tuple:
    """Validate a per-joint pair and return it as a tuple of two floats."""
    try:
        items = tuple(value)
    except TypeError:
        raise ConfigError(name, "a pair of numbers (joint 1, joint 2)", value) from None
    if len(items) != 2:
        raise ConfigError(name, "a pair of numbers (joint 1, joint 2)", value)
    return tuple(check(f"{name}[{i}]", x) for i, x in enumerate(items))


@dataclass(frozen=True)
class ArmParams:
    """The two-link arm of Table I with the drives of Table III.

    Inertias ``I1, I2`` are about each link's centre of mass; ``lc1, lc2`` are the distances of
    the centres of mass from the joint axes. ``payload_kg`` is a point mass at the tip of link 2
    (the paper's removable 2-kg load). ``h1, h2, h3`` are the drive constants of Eqs. 43-44 per
    joint, already referred to the joint side of the harmonic drive, so the dynamics need no gear
    ratio; the ratio's one use is the encoder scale (the encoder is on the motor shaft), and it
    lives with that scale: ``emulator.peripherals.BoardConfig.gear``. ``viscous`` (N m s/rad)
    and ``coulomb`` (N m) are joint friction, zero by default (the paper counts them in u_r of
    Eq. 21).
    """

    I1: float = 0.09599
    I2: float = 0.04115
    m1: float = 12.3
    m2: float = 10.9
    L1: float = 0.36
    L2: float = 0.25
    lc1: float = 0.18
    lc2: float = 0.12
    payload_kg: float = 2.0
    g: float = 9.81
    h1: tuple = (0.042, 0.033)
    h2: tuple = (3.5, 3.04)
    h3: tuple = (0.027, 0.016)
    viscous: tuple = (0.0, 0.0)
    coulomb: tuple = (0.0, 0.0)

    def __post_init__(self):
        # Normalise to floats (and tuples) so that equal parameters compare and hash equal.
        for name in _POSITIVE:
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        for name in _NONNEGATIVE:
            object.__setattr__(self, name, nonnegative(name, getattr(self, name)))
        for name in _POSITIVE_PAIRS:
            object.__setattr__(self, name, _pair(name, getattr(self, name), positive))
        for name in _NONNEGATIVE_PAIRS:
            object.__setattr__(self, name, _pair(name, getattr(self, name), nonnegative))

    def with_payload(self, kg) -> "ArmParams":
        """The same arm carrying a point mass of ``kg`` at the tip of link 2."""
        return replace(self, payload_kg=kg)

    def as_array(self) -> np.ndarray:
        """Float64 vector for the kernels, laid out by the ``P_*`` constants."""
        p = np.empty(P_SIZE, dtype=np.float64)
        p[P_I1], p[P_I2], p[P_M1], p[P_M2] = self.I1, self.I2, self.m1, self.m2
        p[P_L1], p[P_L2], p[P_LC1], p[P_LC2] = self.L1, self.L2, self.lc1, self.lc2
        p[P_MP], p[P_G] = self.payload_kg, self.g
        for base, pair in ((P_H1, self.h1), (P_H2, self.h2), (P_H3, self.h3),
                           (P_FV, self.viscous), (P_FC, self.coulomb)):
            p[base], p[base + 1] = pair
        return p


assert len(fields(ArmParams)) == 15  # as_array covers every field


@njit(cache=True)
def rigid_body_k(p):
    """(alpha, beta, eta) of Eq. 45 for the true rigid bodies plus the tip payload.

    ``alpha = m1 lc1^2 + I1 + (m2 + mp) L1^2``, ``beta = m2 lc2^2 + I2 + mp L2^2``,
    ``eta = m2 L1 lc2 + mp L1 L2``; then ``D = [[alpha + beta + 2 eta c2, beta + eta c2],
    [beta + eta c2, beta]]`` exactly.
    """
    mp = p[P_MP]
    L1, L2 = p[P_L1], p[P_L2]
    alpha = p[P_M1] * p[P_LC1] * p[P_LC1] + p[P_I1] + (p[P_M2] + mp) * L1 * L1
    beta = p[P_M2] * p[P_LC2] * p[P_LC2] + p[P_I2] + mp * L2 * L2
    eta = p[P_M2] * L1 * p[P_LC2] + mp * L1 * L2
    return alpha, beta, eta


@njit(cache=True)
def gravity_coefficients_k(p):
    """(g1, g2) with rigid-body gravity ``G = [g1 cos q1 + g2 cos(q1+q2), g2 cos(q1+q2)]``.

    ``g1 = (m1 lc1 + (m2 + mp) L1) g``, ``g2 = (m2 lc2 + mp L2) g`` (not Eq. 45's point-mass
    column ``(alpha, eta) g / l1``, which the controller uses as its model).
    """
    mp = p[P_MP]
    g1 = (p[P_M1] * p[P_LC1] + (p[P_M2] + mp) * p[P_L1]) * p[P_G]
    g2 = (p[P_M2] * p[P_LC2] + mp * p[P_L2]) * p[P_G]
    return g1, g2


def rigid_body_parameters(params: ArmParams) -> tuple[float, float, float]:
    """(alpha, beta, eta) of Eq. 45, payload included (see :func:`rigid_body_k`)."""
    if not isinstance(params, ArmParams):
        raise ConfigError("params", "an ArmParams", params)
    alpha, beta, eta = rigid_body_k(params.as_array())
    return float(alpha), float(beta), float(eta)
