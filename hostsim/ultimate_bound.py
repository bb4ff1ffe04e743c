"""Theorem 4.3's ultimate bound on the sliding variable s, and the measured ‖s‖ beside it.

The smoothed law (Eq. 36) with β̂ of Eq. 37 drives s into ``S(δ) = {‖s‖ < sqrt(ε̄ / 2γ̄)}``:
``ε̄ = Σ_i |α_i| δ_i`` (α_i the arm's parameters (α, β, η) of Eq. 12, its payload included)
and ``γ̄ = γ_min[D^(-T/2) Kd D^(-1/2)]``.  With ``Kd = σd I`` the eigenvalues of
``D^(-1/2) Kd D^(-1/2)`` are ``σd / λ(D)``, so ``γ̄ = σd / λ_max(D)``; the theorem's bound is
uniform in time, so λ_max is taken over every pose (D depends on θ2 alone).  D is the
links' inertia matrix of the manipulator (1) (:meth:`hostsim.plant.TwoLinkArm.mass_matrix`):
the drives' inertia h1 and the rigid-body gravity the regressor does not model are outside
the theorem, as is the sampling; the bound is the paper's reference, not a guarantee for
the emulated loop.
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator.errors import ConfigError
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.arm_params import ArmParams, rigid_body_parameters
from smc68k.hostsim.plant import TwoLinkArm

__all__ = ["epsilon_bar", "gamma_bar", "s_bound", "run_s_bound", "s_max", "POSES"]

#: θ2 poses λ_max(D) is taken over: one turn in half-degree steps (θ2 = 0, where the links
#: are stretched out and D is largest, included exactly).
POSES = np.linspace(-math.pi, math.pi, 721)


def _checked(arm, firmware):
    if not isinstance(arm, ArmParams):
        raise ConfigError("arm", "an ArmParams", type(arm).__name__)
    if not isinstance(firmware, FirmwareConfig):
        raise ConfigError("firmware", "a FirmwareConfig (the law of Eq. 36)",
                          type(firmware).__name__)


def epsilon_bar(arm: ArmParams, firmware: FirmwareConfig) -> float:
    """ε̄ = Σ |α_i| δ_i of Theorem 4.3, with (α, β, η) of ``arm`` (payload included)."""
    _checked(arm, firmware)
    return float(sum(abs(a) * d for a, d in zip(rigid_body_parameters(arm), firmware.delta)))


def gamma_bar(arm: ArmParams, firmware: FirmwareConfig) -> float:
    """γ̄ = σd / max over :data:`POSES` of λ_max(D(q)) (1/s)."""
    _checked(arm, firmware)
    # one stacked call: LAPACK's routine matrix by matrix, as a call per pose would run it
    top = float(np.linalg.eigvalsh(TwoLinkArm(arm).mass_matrices(POSES))[:, -1].max())
    return firmware.sigma_d / top


def s_bound(arm: ArmParams, firmware: FirmwareConfig) -> float:
    """Theorem 4.3's ultimate bound on ‖s‖, ``sqrt(ε̄ / 2γ̄)`` (rad/s).

    Parameters
    ----------
    arm : ArmParams
        The plant's arm with its payload.
    firmware : FirmwareConfig
        The law's σd (Kd = σd I) and δ.

    Returns
    -------
    float

    Examples
    --------
    >>> round(s_bound(ArmParams(), FirmwareConfig()), 3)     # the paper's point, 2 kg
    0.252
    """
    return math.sqrt(epsilon_bar(arm, firmware) / (2.0 * gamma_bar(arm, firmware)))


def run_s_bound(cfg) -> float:
    """:func:`s_bound` of a run's :class:`hostsim.config.Config`: the arm with the largest
    payload it carries during the run; NaN for a law other than Eq. 36's (``switching`` not
    ``"smooth"``, or not a :class:`FirmwareConfig`)."""
    fw = cfg.firmware
    if not isinstance(fw, FirmwareConfig) or fw.switching != "smooth":
        return math.nan
    kg = max([cfg.scenario.payload_kg] + [k for _, k in cfg.scenario.payload_changes])
    return s_bound(cfg.arm.with_payload(kg), fw)


def s_max(trace) -> float:
    """max ‖s‖ (Euclidean, both joints) after the run's transient, from the firmware's
    probes ``s1``, ``s2`` (the s the law computed from its port readings); NaN when the law
    has no such probes or no sample lies after the transient."""
    if "s1" not in trace.probes or "s2" not in trace.probes:
        return math.nan
    after = trace.t >= trace.meta.get("transient_s", 0.5)
    if not after.any():
        return math.nan
    s = trace.s[after]
    return float(np.max(np.hypot(s[:, 0], s[:, 1])))
