"""What the firmware is built from: Table IV gains, the known constants, the trajectory.

Everything a user may change is here, validated at the door: a bad value raises
:class:`emulator.errors.ConfigError` naming the parameter and its allowed range.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from emulator.errors import positive, require, within
from firmware.sensors import SPEED_ESTIMATES
from firmware.trajectory import Trajectory434
from firmware.validate import finite as _finite
from firmware.validate import pair as _pair

__all__ = ["FirmwareConfig", "Trajectory434", "SWITCHING_LAWS", "SPEED_ESTIMATES", "SPEED_FILTER_S",
           "SPEED_FILTER_S_RANGE"]

SWITCHING_LAWS = ("smooth", "sign")
# The filtered speed estimate's time constant: one period of the paper's board by default
# (a = 1/2 at 15 ms); from 10 us (no filtering at any period allowed) to 10 s (longer than
# the 3-s move: the estimate would follow nothing).
SPEED_FILTER_S = 0.015
SPEED_FILTER_S_RANGE = (1e-5, 10.0)


@dataclass(frozen=True)
class FirmwareConfig:
    """The controller of Eqs. 10, 36 (or 16) with Table IV's parameters.

    ``sigma_s``: Λ = σs I (Eq. 5);  ``sigma_d``: Kd = σd I (Eq. 10);
    ``delta``: δ_i of Eq. 36;  ``epsilon``: ε_i of Eq. 37 (used only to check Eq. 37);
    ``beta_hat``: β̂_i;  ``switching``: "smooth" (Eq. 36) or "sign" (Eq. 16);
    ``h2``, ``h3``: the known actuator constants of Table III used in
    v = h3 u + h2 θ';  ``l1``, ``g``: e = g / l1 of the regressor;
    ``factored``: one sin/cos call per angle and cos(θ1+θ2) by the addition
    theorem, instead of one runtime call per sin/cos in Φ;
    ``trajectory_table``: the desired path precomputed per tick in ROM tables
    instead of evaluated from the 4-3-4 polynomials each sample;
    ``speed_from_ticks``: the speed divides by the timer ticks since the last
    sample instead of assuming one period (matters when steps overrun);
    ``speed_estimate``: "backward" (the difference over one period), "filtered" (that
    difference through a first-order low-pass of time constant ``speed_filter_s``,
    firmware.sensors) or "ticks" (the same as ``speed_from_ticks=True``: either sets
    the other).
    """
    sigma_s: float = 5.0
    sigma_d: float = 5.0
    delta: tuple = (0.05, 0.05, 0.05)
    epsilon: tuple = (0.1, 0.1, 0.1)
    beta_hat: tuple = (4.0, 1.0, 1.0)
    switching: str = "smooth"
    h2: tuple = (3.5, 3.04)
    h3: tuple = (0.027, 0.016)
    l1: float = 0.36
    g: float = 9.81
    factored: bool = False
    trajectory_table: bool = False
    speed_from_ticks: bool = False
    trajectory: Trajectory434 = field(default_factory=Trajectory434)
    speed_estimate: str = "backward"
    speed_filter_s: float = SPEED_FILTER_S

    def __post_init__(self):
        positive("sigma_s", self.sigma_s)
        positive("sigma_d", self.sigma_d)
        for name in ("delta", "epsilon", "beta_hat"):
            v = tuple(getattr(self, name))
            require(len(v) == 3, name, "three numbers (one per parameter α, β, η)", v)
            object.__setattr__(self, name, tuple(positive(f"{name}[{i}]", x) for i, x in enumerate(v)))
        require(self.switching in SWITCHING_LAWS, "switching", f"one of {SWITCHING_LAWS}", self.switching)
        object.__setattr__(self, "h2", _pair("h2", self.h2, lambda n, x: float(_finite(n, x))))
        require(min(self.h2) >= 0, "h2", "two numbers >= 0", self.h2)
        object.__setattr__(self, "h3", _pair("h3", self.h3, positive))
        positive("l1", self.l1)
        positive("g", self.g)
        self._speed_estimate()

    def _speed_estimate(self):
        """``speed_from_ticks`` and ``speed_estimate="ticks"`` are one choice: set both."""
        require(self.speed_estimate in SPEED_ESTIMATES, "speed_estimate",
                f"one of {', '.join(SPEED_ESTIMATES)}", self.speed_estimate)
        require(not (self.speed_from_ticks and self.speed_estimate == "filtered"), "speed_from_ticks",
                "False with speed_estimate 'filtered' (one speed estimate)", self.speed_from_ticks)
        ticks = bool(self.speed_from_ticks) or self.speed_estimate == "ticks"
        object.__setattr__(self, "speed_from_ticks", ticks)
        object.__setattr__(self, "speed_estimate", "ticks" if ticks else self.speed_estimate)
        within("speed_filter_s", self.speed_filter_s, *SPEED_FILTER_S_RANGE, "s")

    # -- the firmware interface (emulator.firmware_api) ---------------------------
    name = "smc"

    @property
    def home(self) -> tuple:
        """The joint angles at power-up: the trajectory's start."""
        return self.trajectory.start

    def trace(self, fw, board) -> None:
        """One sample of the sliding-mode controller (firmware.step.control_step)."""
        from firmware.step import control_step
        control_step(fw, self, board)

    def eq37_holds(self, alpha_beta_eta) -> bool:
        """Eq. 37: β̂_i >= (1 + δ_i/ε_i) |α_i| for the given (α, β, η)."""
        return all(b >= (1.0 + d / e) * abs(a) for b, d, e, a in
                   zip(self.beta_hat, self.delta, self.epsilon, alpha_beta_eta))
