"""What the firmware is built from: Table IV gains, the known constants, the trajectory.

Everything a user may change is here, validated at the door: a bad value raises
:class:`emulator.errors.ConfigError` naming the parameter and its allowed range.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

from smc68k.emulator.errors import ConfigError, positive, require, within
from smc68k.firmware.sensors import SPEED_ESTIMATES
from smc68k.firmware.trajectory import Trajectory434
from smc68k.firmware.validate import finite as _finite
from smc68k.firmware.validate import pair as _pair

__all__ = ["FirmwareConfig", "ModelMismatch", "Trajectory434", "SWITCHING_LAWS", "SCALE_RANGE",
           "SPEED_ESTIMATES", "SPEED_FILTER_S", "SPEED_FILTER_S_RANGE"]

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
        from smc68k.firmware.step import control_step
        control_step(fw, self, board)

    def eq37_holds(self, alpha_beta_eta) -> bool:
        """Eq. 37: β̂_i >= (1 + δ_i/ε_i) |α_i| for the given (α, β, η)."""
        return all(b >= (1.0 + d / e) * abs(a) for b, d, e, a in
                   zip(self.beta_hat, self.delta, self.epsilon, alpha_beta_eta))


# A model off by more than a factor of ten is no longer a mismatch study.
SCALE_RANGE = (0.1, 10.0)


@dataclass(frozen=True)
class ModelMismatch:
    """The controller's model apart from the plant: a factor on each known constant.

    The firmware's ``h2``, ``h3``, ``l1`` and ``g`` are the plant's nominal values (Table III,
    Table I's L1, 9.81 m/s²: :class:`FirmwareConfig`'s defaults are
    :class:`hostsim.arm_params.ArmParams`'s); the run's controller computes with each times its
    scale (``h2_scale = 1.1``: the controller believes the back-EMF term 10 % larger than the
    plant's; both joints alike).  All 1 (default): the firmware as given, untouched.  Ranges:
    :data:`SCALE_RANGE`.
    """
    h2_scale: float = 1.0
    h3_scale: float = 1.0
    l1_scale: float = 1.0
    g_scale: float = 1.0

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, within(f"model.{f.name}", getattr(self, f.name),
                                                    *SCALE_RANGE))

    def scales(self) -> dict:
        """``{constant: scale}`` for every constant (what a run's metadata records)."""
        return {f.name[:-len("_scale")]: getattr(self, f.name) for f in fields(self)}

    def applied_to(self, firmware):
        """``firmware`` with its model constants scaled (itself when every scale is 1).

        A constant scaled away from 1 must be one of the firmware's dataclass fields (a
        :class:`ConfigError` names the scale otherwise); pairs are scaled per joint.
        """
        changed = {name: k for name, k in self.scales().items() if k != 1.0}
        if not changed:
            return firmware
        have = {f.name for f in fields(firmware)} if hasattr(firmware, "__dataclass_fields__") else set()
        values = {}
        for name, k in changed.items():
            if name not in have:
                raise ConfigError(f"model.{name}_scale", f"1 (firmware "
                                  f"{getattr(firmware, 'name', firmware)!s} has no {name})", k)
            value = getattr(firmware, name)
            values[name] = (tuple(k * x for x in value) if isinstance(value, tuple)
                            else k * value)
        return replace(firmware, **values)
