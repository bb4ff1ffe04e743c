"""A PD controller with gravity compensation: the classical baseline beside the sliding-mode law.

    τ = −Kp q̃ − Kd q̃' + Ĝ(q),        v_i = h3i τ_i + h2i θ̇_i   (the drive of Eqs. 43-44)

with the tracking error q̃ = q − q_d of the same 4-3-4 path, speeds by the same
finite difference, and the rigid-body gravity of the *unloaded* arm (Table I):

    Ĝ1 = k1 cos θ1 + k2 cos(θ1 + θ2),    Ĝ2 = k2 cos(θ1 + θ2),
    k1 = (m1 lc1 + m2 L1) g = 60.2 N·m,   k2 = m2 lc2 g = 12.8 N·m.

The 2-kg payload is then what it is for an engineer who tuned on the bare arm:
an unmodelled load (its gravity, 2 kg · 9.81 · (L1 cos θ1 + L2 cos(θ1+θ2)) at
most 12 N·m on joint 1, is left to the PD terms).

Gains: each joint as a second-order loop of natural frequency ωn = 10 rad/s,
critically damped, on the inertia the drive sees at rest, J = D_ii + h1i/h3i
(Table I with the arm stretched out, Table III): J1 ≈ 3.0 + 1.56 = 4.5 kg·m²,
J2 ≈ 0.20 + 2.06 = 2.3 kg·m²; Kp = J ωn², Kd = 2 J ωn.  ωn T = 0.15 at 15 ms,
slow enough that the sample period and the computation delay cost little phase.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from smc68k.firmware import output, sensors, trajectory
from smc68k.firmware.trajectory import Trajectory434
from smc68k.firmware.validate import finite as _finite
from smc68k.firmware.validate import pair as _pair
from smc68k.firmware.law import drive_voltage
from smc68k.firmware.runtime import mathlib

__all__ = ["PDConfig", "control_step", "GRAVITY_UNLOADED"]

# Table I, without the payload: (m1 lc1 + m2 L1) g and m2 lc2 g
_G = 9.81
GRAVITY_UNLOADED = ((12.3 * 0.18 + 10.9 * 0.36) * _G, 10.9 * 0.12 * _G)


def control_step(fw, cfg: "PDConfig", board) -> None:
    """One sample of the PD law with gravity compensation."""
    traj = cfg.trajectory
    with fw.block("sensors"):
        (th1, om1), (th2, om2) = sensors.joint_angles_and_speeds(fw, board, traj.start)
    with fw.block("trajectory"):
        t = fw.to_real(fw.input("tick")) * board.period_s
        (qd1, qd1_dot, _), (qd2, qd2_dot, _) = trajectory.desired(fw, t, traj)
    with fw.block("law"):
        e = (th1 - qd1, th2 - qd2)                          # q~ = q - q_d
        e_dot = (om1 - qd1_dot, om2 - qd2_dot)
        k1, k2 = cfg.gravity
        _, c1 = mathlib.sincos(fw, th1)           # the runtime's routine, or the firmware's
        _, c12 = mathlib.sincos(fw, th1 + th2)
        g2 = k2 * c12
        gravity = (k1 * c1 + g2, g2)
        tau = tuple(gravity[j] - cfg.kp[j] * e[j] - cfg.kd[j] * e_dot[j] for j in range(2))
        v = drive_voltage(tau, (om1, om2), cfg.h2, cfg.h3)
    with fw.block("output"):
        for j in range(2):
            fw.output(f"dac{j + 1}", output.dac_code(fw, v[j], board))
    for name, value in (("theta1", th1), ("theta2", th2), ("omega1", om1), ("omega2", om2),
                        ("qd1", qd1), ("qd2", qd2), ("e1", e[0]), ("e2", e[1]),
                        ("u1", tau[0]), ("u2", tau[1]), ("v1", v[0]), ("v2", v[1])):
        fw.probe(name, value)


@dataclass(frozen=True)
class PDConfig:
    """Gains and model of the PD law (see the module docstring for how they were chosen).

    ``kp`` (N·m/rad) and ``kd`` (N·m·s/rad) per joint; ``gravity``: (k1, k2) in N·m of
    Ĝ; ``h2``, ``h3``: the drive constants of Table III; ``trajectory``: the path.
    """
    kp: tuple = (450.0, 230.0)
    kd: tuple = (90.0, 46.0)
    gravity: tuple = GRAVITY_UNLOADED
    h2: tuple = (3.5, 3.04)
    h3: tuple = (0.027, 0.016)
    trajectory: Trajectory434 = field(default_factory=Trajectory434)

    name = "pd"

    def __post_init__(self):
        for attr in ("kp", "kd", "gravity", "h2", "h3"):
            object.__setattr__(self, attr, _pair(attr, getattr(self, attr), _finite))
        for attr in ("kp", "kd", "h3"):
            if min(getattr(self, attr)) <= 0:
                from smc68k.emulator.errors import ConfigError
                raise ConfigError(attr, "two numbers > 0", getattr(self, attr))

    @property
    def home(self) -> tuple:
        return self.trajectory.start

    def trace(self, fw, board) -> None:
        control_step(fw, self, board)
