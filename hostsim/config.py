"""One configuration object for a run: the arm, the board, the firmware, the scenario."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from emulator.errors import ConfigError, nonnegative, positive, require
from emulator import formats
from emulator.firmware_api import is_firmware
from emulator.peripherals import BoardConfig
from firmware.config import FirmwareConfig
from hostsim.arm_params import ArmParams

DEFAULT_ARITH = "ffp"    # the board's own REAL: Motorola Fast Floating Point


@dataclass(frozen=True)
class Scenario:
    """What happens during a run.

    ``payload_kg`` at the start; ``payload_changes``: ((time_s, kg), ...) applied at
    the first tick at or after each time (a load put on or taken off mid-run);
    ``disturbance``: ((offset, amplitude, omega), (…)) per joint, u_r of Eq. 21 in N m;
    ``initial_offset``: the arm's start minus the trajectory's start (rad);
    ``substeps``: RK4 steps per sample period (a step is split at the D/A write);
    ``transient_s``: the summary's "after the transient" starts here.
    """
    duration_s: float = 4.0
    payload_kg: float = 2.0
    payload_changes: tuple = ()
    disturbance: tuple = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    initial_offset: tuple = (0.0, 0.0)
    substeps: int = 8
    transient_s: float = 0.5
    arith: str = DEFAULT_ARITH

    def __post_init__(self):
        positive("duration_s", self.duration_s)
        nonnegative("payload_kg", self.payload_kg)
        changes = []
        for i, change in enumerate(self.payload_changes):
            try:
                t, kg = change
            except (TypeError, ValueError):
                raise ConfigError(f"payload_changes[{i}]", "a pair (time_s, kg)", change) from None
            changes.append((nonnegative(f"payload_changes[{i}].time_s", t),
                            nonnegative(f"payload_changes[{i}].kg", kg)))
        require(all(a[0] <= b[0] for a, b in zip(changes, changes[1:])), "payload_changes",
                "in order of time", self.payload_changes)
        object.__setattr__(self, "payload_changes", tuple(changes))
        d = np.asarray(self.disturbance, dtype=float)
        require(d.shape == (2, 3) and bool(np.all(np.isfinite(d))), "disturbance",
                "two finite rows (offset N m, amplitude N m, omega rad/s)", self.disturbance)
        off = np.asarray(self.initial_offset, dtype=float)
        require(off.shape == (2,) and bool(np.all(np.abs(off) < 3.2)), "initial_offset",
                "two angles within ±3.2 rad", self.initial_offset)
        require(isinstance(self.substeps, (int, np.integer)) and 1 <= self.substeps <= 10000,
                "substeps", "an integer from 1 to 10000", self.substeps)
        nonnegative("transient_s", self.transient_s)
        formats.get(self.arith)          # a registered format (ConfigError naming them if not)


@dataclass(frozen=True)
class Config:
    """Everything a run depends on; the same Config gives a bit-identical trace.

    ``firmware``: any firmware (emulator.firmware_api); the default is the paper's
    sliding-mode law with Table IV (:class:`firmware.config.FirmwareConfig`).
    """
    arm: ArmParams = field(default_factory=ArmParams)
    board: BoardConfig = field(default_factory=BoardConfig)
    firmware: FirmwareConfig = field(default_factory=FirmwareConfig)
    scenario: Scenario = field(default_factory=Scenario)

    def __post_init__(self):
        for name, kind in (("arm", ArmParams), ("board", BoardConfig), ("scenario", Scenario)):
            require(isinstance(getattr(self, name), kind), name, f"a {kind.__name__}",
                    type(getattr(self, name)).__name__)
        require(is_firmware(self.firmware), "firmware",
                "a firmware (emulator.firmware_api: name, home, trace(fw, board))",
                type(self.firmware).__name__)
