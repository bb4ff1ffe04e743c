"""One configuration object for a run: the arm, the board, the firmware, the scenario.

Validated at the door: each field on its own in its class, and in :class:`Config` what
needs two of them (a payload the drives can hold, a trace that fits memory).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from smc68k.emulator.errors import ConfigError, nonnegative, positive, require
from smc68k.emulator import formats
from smc68k.emulator.firmware_api import is_firmware
from smc68k.emulator.peripherals import PERIOD_S_RANGE, BoardConfig, periods_to_reach
from smc68k.firmware.config import FirmwareConfig, ModelMismatch
from smc68k.hostsim.arm_params import ArmParams, gravity_coefficients_k
from smc68k.hostsim.drive import DriveParams, derived

__all__ = ["Scenario", "Config", "DEFAULT_ARITH", "holding_payload_kg", "PROBE_COLUMNS",
           "TRACE_BYTES_PER_SAMPLE", "TRACE_LIMIT_BYTES", "ADDRESS_SPACE_BYTES", "SUBSTEPS",
           "LONGEST_RUN_S"]

DEFAULT_ARITH = "ffp"    # the board's own REAL: Motorola Fast Floating Point

# Upper bound of the memory a run holds per sample: the loop's output columns (4 plant
# states, 2 counts, 2 codes, cycles, t, ticks) and its probes, each kept as a float64 and an
# int64 word (the paper's law has 17; 20 leaves room; simulate checks a firmware with more
# against its own count), all 8 bytes; then as much again for the Trace built from them.
PROBE_COLUMNS = 20
TRACE_BYTES_PER_SAMPLE = 2 * 8 * (11 + 2 * PROBE_COLUMNS)
# A fixed limit, not a share of the memory found, so that a configuration is accepted or
# refused alike on every host: 8 GiB lets three runs share 24 GiB of memory (27 h of
# simulated time at 15 ms).
TRACE_LIMIT_BYTES = 8 * 2**30
# The longest run any configuration allows (the most samples at the longest period): a
# payload change later than this can land in no run.
LONGEST_RUN_S = (TRACE_LIMIT_BYTES // TRACE_BYTES_PER_SAMPLE) * PERIOD_S_RANGE[1]
# RK4 steps per sample period: 1 (the period is far below the arm's time constants) to
# 10,000 (past any step size the tests of convergence need, tests/test_stepsize.py).
SUBSTEPS = (1, 10_000)
# The 68000's 24-bit address bus: every ROM table must fit in 16 MiB.
ADDRESS_SPACE_BYTES = 2**24


def _size(n_bytes: float) -> str:
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n_bytes >= scale:
            return f"{n_bytes / scale:.3g} {unit}"
    return f"{n_bytes:.0f} B"


@functools.lru_cache(maxsize=1024)      # every Config asks, and most share arm, board, drive
def holding_payload_kg(arm: ArmParams, board: BoardConfig, drive: DriveParams | None = None
                       ) -> float:
    """The largest tip payload whose gravity torque the drives can hold at full D/A voltage.

    With the arm stretched out horizontally the joints carry the most gravity torque,
    ``G = (g1 + g2, g2)`` (:func:`hostsim.arm_params.gravity_coefficients_k`).  At rest a
    drive holds ``board.dac_volts / h3_i`` (Eqs. 43-44); with the drive electrics on
    (``drive.electrics``) it holds ``Kt N i`` with the armature current at rest
    ``i = min(gain v, amp_volts) / R``, at most ``current_limit_a``
    (:func:`hostsim.drive.derived`; without a limit binding, the same torque).  G is
    linear in the payload, so its slope is the difference of two evaluations.
    """
    def torques(kg):
        g1, g2 = gravity_coefficients_k(arm.with_payload(kg).as_array())
        return np.array([g1 + g2, g2])

    held = board.dac_volts / np.asarray(arm.h3)
    if drive is not None and drive.electrics:
        k = derived(arm, drive, board.gear)
        amps = np.minimum(np.minimum(k["gain"] * board.dac_volts, drive.amp_volts) / k["R"],
                          drive.current_limit_a)
        held = k["kt_joint"] * amps
    empty = torques(0.0)
    per_kg = torques(1.0) - empty
    limits = (held - empty) / per_kg
    return max(0.0, float(limits.min()))


def _number_or_as_given(value, otherwise=None):
    """``value`` as a float when it is a number, else ``otherwise`` (default: ``value``
    itself, for :class:`Config` to refuse with the whole range)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return value if otherwise is None else otherwise


@dataclass(frozen=True)
class Scenario:
    """What happens during a run.

    ``payload_kg`` at the start; ``payload_changes``: ((time_s, kg), ...) applied at
    the first tick at or after each time (a load put on or taken off mid-run); each
    payload from 0 to what the drives hold, checked by :class:`Config`;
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
    code: str = "gcc"             # the code profile the step is priced as (emulator.costs.profiles)
    range_checks: object = None   # pascal's {$R+}/{$R-}: True/False, "on"/"off", None its default

    def __post_init__(self):
        positive("duration_s", self.duration_s)
        # the payloads' range (0 to what the drives hold) needs the arm, the board and the
        # drives: Config checks it, so that every bad payload is told the whole range
        changes = []
        for i, change in enumerate(self.payload_changes):
            try:
                t, kg = change
            except (TypeError, ValueError):
                raise ConfigError(f"payload_changes[{i}]", "a pair (time_s, kg)", change) from None
            require(nonnegative(f"payload_changes[{i}].time_s", t) <= LONGEST_RUN_S,
                    f"payload_changes[{i}].time_s",
                    f"from 0 to {LONGEST_RUN_S:.3g} s (the longest run allowed)", t)
            changes.append((float(t), _number_or_as_given(kg)))
        require(all(a[0] <= b[0] for a, b in zip(changes, changes[1:])), "payload_changes",
                "in order of time", self.payload_changes)
        object.__setattr__(self, "payload_changes", tuple(changes))
        d = np.asarray(self.disturbance, dtype=float)
        require(d.shape == (2, 3) and bool(np.all(np.isfinite(d))), "disturbance",
                "two finite rows (offset N m, amplitude N m, omega rad/s)", self.disturbance)
        off = np.asarray(self.initial_offset, dtype=float)
        require(off.shape == (2,) and bool(np.all(np.abs(off) < 3.2)), "initial_offset",
                "two angles within ±3.2 rad", self.initial_offset)
        require(isinstance(self.substeps, (int, np.integer)) and not isinstance(self.substeps, bool)
                and SUBSTEPS[0] <= self.substeps <= SUBSTEPS[1],
                "substeps", f"an integer from {SUBSTEPS[0]:,} to {SUBSTEPS[1]:,}", self.substeps)
        require(bool(np.all(d[:, 2] >= 0)), "disturbance omega", "a frequency >= 0 rad/s",
                self.disturbance)
        nonnegative("transient_s", self.transient_s)
        formats.get(self.arith)          # a registered format (ConfigError naming them if not)
        self.code_profile                # a known code profile (ConfigError naming them if not)

    @property
    def code_profile(self):
        """The code profile (emulator.costs.profiles.CodeProfile) of ``code``/``range_checks``."""
        from smc68k.emulator.costs import profiles
        return profiles.get(self.code, self.range_checks)


@dataclass(frozen=True)
class Config:
    """Everything a run depends on; the same Config gives a bit-identical trace.

    ``firmware``: any firmware (emulator.firmware_api); the default is the paper's
    sliding-mode law with Table IV (:class:`firmware.config.FirmwareConfig`).
    ``drive``: the drives' electrics (:class:`hostsim.drive.DriveParams`, off by default);
    ``model``: the controller's model constants apart from the plant's
    (:class:`firmware.config.ModelMismatch`, none by default).
    """
    arm: ArmParams = field(default_factory=ArmParams)
    board: BoardConfig = field(default_factory=BoardConfig)
    firmware: FirmwareConfig = field(default_factory=FirmwareConfig)
    scenario: Scenario = field(default_factory=Scenario)
    drive: DriveParams = field(default_factory=DriveParams)
    model: ModelMismatch = field(default_factory=ModelMismatch)

    def __post_init__(self):
        for name, kind in (("arm", ArmParams), ("board", BoardConfig), ("scenario", Scenario),
                           ("drive", DriveParams), ("model", ModelMismatch)):
            require(isinstance(getattr(self, name), kind), name, f"a {kind.__name__}",
                    type(getattr(self, name)).__name__)
        require(is_firmware(self.firmware), "firmware",
                "a firmware (emulator.firmware_api: name, home, trace(fw, board))",
                type(self.firmware).__name__)
        self.model.applied_to(self.firmware)     # a scaled constant the firmware has
        if self.drive.electrics:
            require(min(self.arm.h2) > 0, "arm.h2", "two numbers > 0 with the drive electrics "
                                                    "on (the amplifier gain is Kb N / h2)",
                    self.arm.h2)
        sc = self.scenario
        limit = holding_payload_kg(self.arm, self.board, self.drive)
        limits = (f"±{self.board.dac_volts:g} V" if not self.drive.electrics else
                  f"±{self.board.dac_volts:g} V, the amplifier's {self.drive.amp_volts:g} V "
                  f"and {self.drive.current_limit_a:g} A")
        for name, kg in [("payload_kg", sc.payload_kg)] + [
                (f"payload_changes[{i}].kg", c[1]) for i, c in enumerate(sc.payload_changes)]:
            require(0 <= _number_or_as_given(kg, math.nan) <= limit, name,
                    f"from 0 to {limit:.1f} kg (beyond, the drives cannot hold the arm "
                    f"against gravity at {limits})", kg)
        if getattr(self.firmware, "trajectory_table", False):
            # firmware.trajectory.desired_from_rom: 6 tables of one 32-bit REAL per tick
            ticks = math.floor(self.firmware.trajectory.duration / self.board.period_s + 1e-9) + 1
            require(6 * 4 * ticks <= ADDRESS_SPACE_BYTES, "trajectory.times / period_s",
                    f"a ROM trajectory of at most {ADDRESS_SPACE_BYTES // 24:,} ticks "
                    f"(6 tables of 32-bit words in the 68000's 16 MiB)", f"{ticks:,} ticks")
        # the firmware counts from home by sign-extending its power-up reading from the
        # port's width (firmware.sensors): a start beyond 2^(bits-1) counts from home is
        # read a turn of the port away
        bits = self.board.encoder_bits
        reach = self.board.port_half / self.board.counts_per_rad
        require(bool(np.all(np.abs(np.asarray(sc.initial_offset)) < reach)), "initial_offset",
                f"two angles within ±{reach:.4g} rad (2^{bits - 1} counts of the {bits}-bit "
                f"port from home, what the firmware's power-up reading covers)",
                sc.initial_offset)
        require(self.n_samples() >= 1, "duration_s",
                f"at least one sample period ({self.board.period_s:g} s)", sc.duration_s)
        need = self.trace_bytes()
        if need > TRACE_LIMIT_BYTES:
            most = TRACE_LIMIT_BYTES // TRACE_BYTES_PER_SAMPLE
            raise ConfigError(
                "duration_s / period_s",
                f"at most {most:,} samples ({_size(TRACE_LIMIT_BYTES)} of trace at "
                f"{TRACE_BYTES_PER_SAMPLE} B a sample); this run would need "
                f"{self.n_samples():,} samples, {_size(need)}")

    def controller(self):
        """The firmware the run executes: ``firmware`` with ``model``'s scales applied."""
        return self.model.applied_to(self.firmware)

    def world(self) -> dict:
        """Which world the run is in: the drives' electrics and limits, the model's scales."""
        return dict(self.drive.world(), model_scales=self.model.scales())

    def n_samples(self) -> int:
        """Timer ticks in the run: the most samples its trace can hold (overruns take fewer)."""
        return periods_to_reach(self.scenario.duration_s, self.board.period_s)

    def trace_bytes(self, n_probes: int = PROBE_COLUMNS) -> int:
        """Upper bound of the memory the run's trace takes (see ``TRACE_BYTES_PER_SAMPLE``)."""
        return self.n_samples() * 2 * 8 * (11 + 2 * max(n_probes, PROBE_COLUMNS))

    def check_trace_memory(self, n_probes: int) -> None:
        """Refuse a run whose firmware probes so many values that its trace exceeds the limit."""
        need = self.trace_bytes(n_probes)
        if need > TRACE_LIMIT_BYTES:
            raise ConfigError("duration_s / period_s", f"a trace of at most "
                              f"{_size(TRACE_LIMIT_BYTES)} ({n_probes} probes); this run would "
                              f"need {self.n_samples():,} samples, {_size(need)}")
