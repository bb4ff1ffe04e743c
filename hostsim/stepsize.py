"""How many RK4 steps a sample period needs: the plant's fastest pole against RK4's stability.

The drives make the arm stiff. Linearised at rest, the velocity block of the plant
(hostsim/plant.py) is ``q'' = -M(q2)^-1 C q' + ...`` with

    M(q2) = D(q2) + diag(h1/h3)      (links plus the drives' inertia, Eqs. 21, 43-44)
    C     = diag(h2/h3 + viscous)    (the drives' back-EMF/viscous term plus joint friction)

M and C are symmetric positive definite, so the poles ``-lambda`` of that block are real,
the roots of ``det(C - lambda M) = 0``. The largest, ``max_x x'Cx / x'Mx``, is largest where
x'Mx is smallest; M is affine in cos q2, so the maximum over every arm configuration is at
cos q2 = +1 or -1, and :func:`fastest_pole` evaluates exactly those two.

Classical RK4 is stable on the negative real axis for ``lambda h <= RK4_REAL_LIMIT`` (2.785,
the real root of ``x^3 - 4 x^2 + 12 x - 24``, where its amplification factor, below 1 in
between, comes back to 1).
:func:`stable_substeps` keeps ``lambda h`` within ``RK4_REAL_LIMIT / SAFETY``. The factor 2
covers what the rest-state velocity block leaves out: the slow gravity poles, the Coriolis
terms at speed (``B q'`` is quadratic in q', so its Jacobian grows with the speed: about 10 %
of ``h2/h3`` at 10 rad/s for Table I/III) and the configuration-dependent inertia under a
held voltage; tests/test_stepsize.py holds the full numerical linearisation inside it.
Coulomb friction (``sgn q'``) has no linearisation; fixed-step RK4 over it chatters by a
bounded amount (hostsim/plant.py), it does not diverge.

With the drive electrics on (hostsim.drive) the block is ``(q', i)``: ``M q'' = Kt_j i -
viscous q'``, ``L i' = -Ke q' - R i``.  Its poles are computed (numpy) on a grid of cos q2
from -1 to 1, and their largest modulus, near 1 / tau_e, takes the place of ``lambda``: the
poles may be complex, and RK4's stability region holds the left half-disc of radius
``RK4_REAL_LIMIT / SAFETY`` (tests/test_drive.py checks it on the disc's boundary).
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator.errors import ConfigError, positive, require
from smc68k.hostsim.arm_params import ArmParams, rigid_body_parameters

__all__ = ["RK4_REAL_LIMIT", "SAFETY", "fastest_pole", "stable_substeps", "step_margin",
           "numerical_instability"]

# RK4's amplification factor at -x is 1 - x + x^2/2 - x^3/6 + x^4/24; it is 1 again at the
# positive real root of x^3 - 4x^2 + 12x - 24, since R(-x) - 1 = x (x^3 - 4x^2 + 12x - 24) / 24.
RK4_REAL_LIMIT = float(max(r.real for r in np.roots([1.0, -4.0, 12.0, -24.0]) if abs(r.imag) < 1e-9))
SAFETY = 2.0


def _check_params(params) -> ArmParams:
    if not isinstance(params, ArmParams):
        raise ConfigError("params", "an ArmParams", type(params).__name__)
    return params


def _payloads(params: ArmParams, payloads_kg) -> list:
    if payloads_kg is None:
        return [params]
    kgs = list(payloads_kg)
    require(len(kgs) > 0, "payloads_kg", "a non-empty list of masses (kg)", payloads_kg)
    return [params.with_payload(kg) for kg in kgs]


def _electric_fastest(params: ArmParams, payloads_kg, drive, gear) -> float:
    """The largest pole modulus of the (q', i) block with the drive electrics (module doc)."""
    from smc68k.hostsim.drive import derived
    fastest = 0.0
    for pr in _payloads(params, payloads_kg):
        alpha, beta, eta = rigid_body_parameters(pr)
        d = derived(pr, drive, gear)
        for cos_q2 in np.linspace(-1.0, 1.0, 9):
            m = np.array([[alpha + beta + 2.0 * eta * cos_q2 + pr.h1[0] / pr.h3[0],
                           beta + eta * cos_q2],
                          [beta + eta * cos_q2, beta + pr.h1[1] / pr.h3[1]]])
            m_inv = np.linalg.inv(m)
            a = np.zeros((4, 4))
            a[:2, :2] = -m_inv @ np.diag(pr.viscous)
            a[:2, 2:] = m_inv @ np.diag(d["kt_joint"])
            a[2:, :2] = -np.diag(d["ke_joint"] / d["L"])
            a[2:, 2:] = -np.diag(d["R"] / d["L"])
            fastest = max(fastest, float(np.max(np.abs(np.linalg.eigvals(a)))))
    return fastest


def fastest_pole(params: ArmParams, payloads_kg=None, drive=None, gear=None) -> float:
    """The largest ``lambda`` (1/s) of the drives' pole pair, over all arm configurations.

    Parameters
    ----------
    params : ArmParams
        The arm and its drives.
    payloads_kg : sequence of float, optional
        Tip masses to take the maximum over (the payloads a run goes through);
        default ``params.payload_kg``.
    drive : hostsim.drive.DriveParams, optional
        With the electrics on: the poles of the (q', i) block instead (module docstring).
    gear : float, optional
        The harmonic drive's ratio (``BoardConfig.gear``), with ``drive``.

    Returns
    -------
    float
        ``max over cos q2 = +-1`` of the largest root of ``det(C - lambda M(q2)) = 0``
        (module docstring); 0 when the drives have no damping at all.
    """
    _check_params(params)
    if drive is not None and drive.electrics:
        return _electric_fastest(params, payloads_kg, drive, gear)
    fastest = 0.0
    for pr in _payloads(params, payloads_kg):
        alpha, beta, eta = rigid_body_parameters(pr)
        c1 = pr.h2[0] / pr.h3[0] + pr.viscous[0]
        c2 = pr.h2[1] / pr.h3[1] + pr.viscous[1]
        for cos_q2 in (-1.0, 1.0):
            m11 = alpha + beta + 2.0 * eta * cos_q2 + pr.h1[0] / pr.h3[0]
            m12 = beta + eta * cos_q2
            m22 = beta + pr.h1[1] / pr.h3[1]
            det = m11 * m22 - m12 * m12
            b = c1 * m22 + c2 * m11
            disc = max(b * b - 4.0 * det * c1 * c2, 0.0)   # >= 0 in exact arithmetic
            fastest = max(fastest, (b + math.sqrt(disc)) / (2.0 * det))
    return fastest


def stable_substeps(params: ArmParams, period_s: float, payloads_kg=None, drive=None,
                    gear=None) -> int:
    """RK4 steps per sample period that keep the plant's fastest pole stable with margin.

    Parameters
    ----------
    params : ArmParams
        The arm and its drives.
    period_s : float
        The sample period (s); the loop never takes a step longer than
        ``period_s / substeps`` (it splits the period at the D/A write).
    payloads_kg : sequence of float, optional
        Every payload the run carries (initial and changes); default ``params.payload_kg``.
    drive, gear : optional
        The drives' electrics and the gear, as for :func:`fastest_pole`.

    Returns
    -------
    int
        The least ``n >= 1`` with ``fastest_pole * period_s / n <= RK4_REAL_LIMIT / SAFETY``.
        Table I/III with 15 ms: 1 (so ``max(8, n)`` leaves the default runs unchanged).
    """
    period_s = positive("period_s", period_s)
    lam = fastest_pole(params, payloads_kg, drive, gear)
    return max(1, math.ceil(lam * period_s * SAFETY / RK4_REAL_LIMIT - 1e-12))


def step_margin(params: ArmParams, period_s: float, substeps: int, payloads_kg=None,
                drive=None, gear=None) -> float:
    """``lambda h / RK4_REAL_LIMIT`` for ``h = period_s / substeps``: above 1, RK4 diverges.

    Parameters
    ----------
    params, period_s, payloads_kg, drive, gear
        As for :func:`stable_substeps`.
    substeps : int
        RK4 steps per period.

    Returns
    -------
    float
        The fraction of RK4's real-axis stability limit the fastest pole uses.
    """
    period_s = positive("period_s", period_s)
    require(isinstance(substeps, (int, np.integer)) and not isinstance(substeps, bool)
            and substeps >= 1, "substeps", "an integer >= 1", substeps)
    return (fastest_pole(params, payloads_kg, drive, gear) * period_s / int(substeps)
            / RK4_REAL_LIMIT)


def numerical_instability(params: ArmParams, period_s: float, substeps: int,
                          payloads_kg=None, drive=None, gear=None) -> str | None:
    """Why a diverged run is the integrator's fault, or None if the step was stable.

    A cheap verdict from the model, no re-run: with ``lambda h`` beyond RK4's limit the
    divergence is numerical (the arm itself is not unstable at that step size's scale).

    Parameters
    ----------
    params, period_s, substeps, payloads_kg, drive, gear
        As for :func:`step_margin`.

    Returns
    -------
    str or None
        One line naming the step, the limit and the substeps to set; None when the step
        is within RK4's limit (a divergence then comes from the loop, not from RK4).
    """
    margin = step_margin(params, period_s, substeps, payloads_kg, drive, gear)
    if margin <= 1.0:
        return None
    need = stable_substeps(params, period_s, payloads_kg, drive, gear)
    lam = fastest_pole(params, payloads_kg, drive, gear)
    return (f"numerical: RK4 step {period_s / substeps * 1e3:.3g} ms against the plant's "
            f"fastest pole {lam:.4g}/s is {margin:.2f}x its stability limit "
            f"({RK4_REAL_LIMIT:.3f}); set substeps to at least {need}")
