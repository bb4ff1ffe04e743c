"""The 4-3-4 joint-interpolated desired trajectory (Fig. 4).

The coefficients are solved on the host when the firmware is built and sit in
ROM; the firmware evaluates the segment polynomial that the time falls in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smc68k.emulator.errors import ConfigError, positive, require
from smc68k.firmware.validate import finite as _finite
from smc68k.firmware.validate import pair as _pair

__all__ = ["Trajectory434", "coefficients", "joint_coefficients", "evaluate",
           "desired_from_rom", "desired"]


@dataclass(frozen=True)
class Trajectory434:
    """A 4-3-4 joint-interpolated move (Fig. 4), the same segment times for both joints.

    Per joint: ``start`` -> ``lift`` (4th-order lift-off, ``times[0]`` s) -> ``setdown``
    (3rd-order travel, ``times[1]`` s) -> ``final`` (4th-order set-down, ``times[2]`` s),
    then hold.  Angles in rad (θ1 from the horizontal, θ2 relative to link 1).
    Default: θ1 from −30° to +60°, θ2 from 0° to 90°, lift-off and set-down at
    10 % and 90 % of each joint's travel, 0.6 + 1.8 + 0.6 = 3.0 s.
    """
    start: tuple = (-0.5235987755982988, 0.0)
    lift: tuple = (-0.3665191429188092, 0.15707963267948966)
    setdown: tuple = (0.890117918517108, 1.413716694115407)
    final: tuple = (1.0471975511965976, 1.5707963267948966)
    times: tuple = (0.6, 1.8, 0.6)

    def __post_init__(self):
        for name in ("start", "lift", "setdown", "final"):
            object.__setattr__(self, name, _pair(f"trajectory.{name}", getattr(self, name), _finite))
        try:
            t = tuple(positive(f"trajectory.times[{i}]", x) for i, x in enumerate(self.times))
        except TypeError:
            raise ConfigError("trajectory.times", "three segment durations > 0", self.times) from None
        require(len(t) == 3, "trajectory.times", "three segment durations > 0", self.times)
        object.__setattr__(self, "times", t)
        for j in range(2):
            knots = (self.start[j], self.lift[j], self.setdown[j], self.final[j])
            up = all(a < b for a, b in zip(knots, knots[1:]))
            down = all(a > b for a, b in zip(knots, knots[1:]))
            still = len(set(knots)) == 1
            require(up or down or still, f"trajectory knots of joint {j + 1}",
                    "in order: start < lift < setdown < final (or all decreasing, or all equal)",
                    knots)

    @property
    def duration(self) -> float:
        return sum(self.times)


def coefficients(start, lift, setdown, final, times) -> np.ndarray:
    """Coefficients (3 segments x 5 powers, local time from each segment's start).

    Segment 1 (4th order) leaves ``start`` at rest, segment 2 (3rd order) runs
    ``lift`` -> ``setdown``, segment 3 (4th order) ends at ``final`` at rest;
    position, velocity and acceleration are continuous at both knots.
    """
    t1, t2, t3 = times
    # unknowns: a3 a4 | b1 b2 b3 | c1 c2 c3 c4   (a0=start, a1=a2=0, b0=lift, c0=setdown)
    A = np.zeros((9, 9))
    r = np.zeros(9)
    A[0, :2] = [t1**3, t1**4]; r[0] = lift - start                      # p1(T1) = lift
    A[1, :2] = [3 * t1**2, 4 * t1**3]; A[1, 2] = -1                      # p1'(T1) = p2'(0)
    A[2, :2] = [6 * t1, 12 * t1**2]; A[2, 3] = -2                        # p1''(T1) = p2''(0)
    A[3, 2:5] = [t2, t2**2, t2**3]; r[3] = setdown - lift                # p2(T2) = setdown
    A[4, 2:5] = [1, 2 * t2, 3 * t2**2]; A[4, 5] = -1                     # p2'(T2) = p3'(0)
    A[5, 3:5] = [2, 6 * t2]; A[5, 6] = -2                                # p2''(T2) = p3''(0)
    A[6, 5:9] = [t3, t3**2, t3**3, t3**4]; r[6] = final - setdown       # p3(T3) = final
    A[7, 5:9] = [1, 2 * t3, 3 * t3**2, 4 * t3**3]                        # p3'(T3) = 0
    A[8, 5:9] = [0, 2, 6 * t3, 12 * t3**2]                               # p3''(T3) = 0
    x = np.linalg.solve(A, r)
    c = np.zeros((3, 5))
    c[0] = [start, 0.0, 0.0, x[0], x[1]]
    c[1] = [lift, x[2], x[3], x[4], 0.0]
    c[2] = [setdown, x[5], x[6], x[7], x[8]]
    return c


def joint_coefficients(traj: Trajectory434) -> np.ndarray:
    """(2 joints, 3 segments, 5 powers)."""
    return np.array([coefficients(traj.start[j], traj.lift[j], traj.setdown[j], traj.final[j],
                                  traj.times) for j in range(2)])


def evaluate(traj: Trajectory434, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Host reference: (q_d, q_d', q_d'') of both joints at times ``t`` (held after the end)."""
    t = np.clip(np.asarray(t, dtype=float), 0.0, traj.duration)
    knots = np.cumsum((0.0,) + traj.times)
    seg = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, 2)
    tau = t - knots[seg]
    c = joint_coefficients(traj)[:, seg, :]                  # (2, n, 5)
    powers = tau[None, :, None] ** np.arange(5)
    k = np.arange(5)
    p = (c * powers).sum(-1)
    v = (c[..., 1:] * k[1:] * powers[..., :4]).sum(-1)
    a = (c[..., 2:] * (k[2:] * (k[2:] - 1)) * powers[..., :3]).sum(-1)
    return p, v, a


def desired_from_rom(fw, tick, traj: Trajectory434, period_s: float):
    """Firmware: (q_d, q_d', q_d'') per joint looked up by sample number in ROM tables.

    The tables hold the host's 4-3-4 values at every tick of the move, the last
    entry (the set-down at rest) standing for every later tick: an EPROM of
    6 x (duration / period + 1) REAL words in place of the polynomial evaluation.
    """
    n = int(math.floor(traj.duration / period_s + 1e-9)) + 1
    p, v, a = evaluate(traj, np.arange(n) * period_s)
    out = []
    for j in range(2):
        out.append(tuple(fw.lookup(fw.rom_table(table[j]), tick) for table in (p, v, a)))
    return out


def desired(fw, t, traj: Trajectory434):
    """Firmware: (q_d, q_d', q_d'') per joint at the sample time ``t`` (a REAL).

    The segment is chosen by comparisons and selects (no branch in the traced
    source); after the last knot the time is held at the end, so the set-down
    position is held at rest.
    """
    t1, t2, t3 = traj.times
    t_end = t1 + t2 + t3
    tc = fw.select(fw.lt(t, t_end), t, t_end)
    in1 = fw.lt(tc, t1)
    in2 = fw.lt(tc, t1 + t2)

    def pick(x1, x2, x3):
        return fw.select(in1, x1, fw.select(in2, x2, x3))

    tau = tc - pick(0.0, t1, t1 + t2)
    out = []
    for c in joint_coefficients(traj):
        k = [pick(*c[:, p]) for p in range(5)]                 # c_p of the active segment
        dk = [pick(*(p * c[:, p])) for p in range(1, 5)]       # p c_p
        ddk = [pick(*(p * (p - 1) * c[:, p])) for p in range(2, 5)]
        pos = (((k[4] * tau + k[3]) * tau + k[2]) * tau + k[1]) * tau + k[0]
        vel = ((dk[3] * tau + dk[2]) * tau + dk[1]) * tau + dk[0]
        acc = (ddk[2] * tau + ddk[1]) * tau + ddk[0]
        out.append((pos, vel, acc))
    return out
