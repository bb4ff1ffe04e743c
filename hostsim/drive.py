"""The drives' electrics (optional): armature current as a first-order lag, amplifier limits.

Off by default: the plant is then Eqs. 43-44, torque following the amplifier input at once.
On (``DriveParams(electrics=True)``), each joint's DC motor has its armature circuit,

    L di/dt = V_a - R i - Ke q'          V_a = clip(gain v, -amp_volts, +amp_volts)
    tau     = Kt_j i                     (the drive's torque at the joint)

with ``Ke = Kb N`` and ``Kt_j = Kt N`` (N the harmonic drive's ratio, ``BoardConfig.gear``),
and the amplifier's current loop holding ``|i| <= current_limit_a``. The drive inertia stays
the plant's ``h1/h3`` (hostsim.plant).

Table II, in SI (1 oz·in = 0.028349523125 kg · 9.80665 m/s² · 0.0254 m = 7.0615518e-3 N m;
1 kr/min = 1000 · 2π / 60 rad/s = 104.72 rad/s):

- torque constant 43 oz·in/A = 43 · 7.0615518e-3 = 0.30365 N m/A (:data:`KT`);
- voltage constant 32 V/(kr/min) = 32 / 104.72 = 0.30558 V s/rad (:data:`KB`; in SI it
  should equal Kt: the two agree to 0.6 %);
- armature inertia 0.03 oz·in·s² = 0.03 · 7.0615518e-3 = 2.1185e-4 kg m² (:data:`JM`);
- electrical time constant L/R = 3.1 ms (:data:`TAU_E`), mechanical R Jm / (Kt Kb) = 15 ms
  (:data:`TAU_M`), so R = TAU_M Kt Kb / Jm = 6.57 Ω (:data:`R_TABLE_II`);
- rated voltage 120 V (:data:`RATED_VOLTS`; the no-load speed, 3750 r/min at 32 V per
  kr/min, is exactly that); the tachometer (30 V per kr/min) is not used: the firmware differentiates the
  encoder.

The relation to Table III. With L -> 0 the current is ``i = (V_a - Ke q') / R`` and the motor
shaft's inertia is ``Jm`` (reflected ``Jm N^2`` at the joint), so at the joint

    v = h1 q'' + h2 q' + h3 tau,   h1 = R Jm N / (Kt gain),  h2 = Kb N / gain,
                                   h3 = R / (Kt N gain)                  (Eqs. 43-44)

whatever the amplifier's gain: ``h1/h2 = R Jm / (Kt Kb) = TAU_M``, ``h1/h3 = Jm N^2`` and
``h2/h3 = Kt Kb N^2 / R``. Table III does not quite follow Table II (:func:`table_agreement`
gives the ratios; tests/test_drive.py holds them). So that the model reduces to Eqs. 43-44
with Table III's own constants, the electrics take Kt, Kb and L/R from Table II and derive
the rest from the plant's h (:func:`derived`):

    gain = Kb N / h2          (armature volts per D/A volt: 5.24 and 6.03)
    R    = Kt Kb N^2 h3 / h2  (2.58 and 1.76 Ω)        L = TAU_E R
    Jm N^2 = h1 / h3          (the plant's drive inertia, as with the electrics off)

Then ``Kt_j gain / R = 1 / h3`` and ``Kt_j Ke / R = h2 / h3``: in torque units the model
is ``TAU_E d tau/dt = (v - h2 q') / h3 - tau``, Eqs. 43-44 through a first-order lag, which
the limits clip. The default current limit is Table II's own stall current at rated
voltage, ``RATED_VOLTS / R_TABLE_II`` = 18.3 A (:data:`STALL_AMPS`); full D/A voltage at
standstill would ask 20 and 34 A of Table III's drives.

PWM was left out: the amplifier's output is its average over a carrier period (a carrier of
several kHz is far faster than the 3.1 ms lag), so the model has no current ripple.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smc68k.emulator.errors import ConfigError, require, within
from smc68k.hostsim.arm_params import P_SIZE, ArmParams

__all__ = ["DriveParams", "derived", "plant_vector", "table_agreement", "KT", "KB", "JM",
           "TAU_E", "TAU_M", "RATED_VOLTS", "R_TABLE_II", "STALL_AMPS", "OZ_IN", "KRPM",
           "D_KT", "D_KE", "D_R", "D_L", "D_GAIN", "D_VMAX", "D_IMAX", "D_SIZE", "RANGES",
           "N_STATE_ELECTRIC"]

OZ_IN = 0.028349523125 * 9.80665 * 0.0254    # N m per oz·in (avoirdupois ounce-force, inch)
KRPM = 1000.0 * 2.0 * math.pi / 60.0         # rad/s per kr/min
KT = 43.0 * OZ_IN                            # N m/A at the motor shaft
KB = 32.0 / KRPM                             # V s/rad at the motor shaft
JM = 0.03 * OZ_IN                            # kg m^2 (oz·in·s^2)
TAU_E = 3.1e-3                               # s, L/R
TAU_M = 15e-3                                # s, R Jm / (Kt Kb)
RATED_VOLTS = 120.0
R_TABLE_II = TAU_M * KT * KB / JM            # Ω
STALL_AMPS = RATED_VOLTS / R_TABLE_II        # A

# Allowed ranges of the options (a run checks them; sweeps go through the same checks).
RANGES = {"tau_e_s": (1e-5, 0.1), "amp_volts": (1.0, 1000.0), "current_limit_a": (0.01, 1000.0),
          "kt": (1e-4, 100.0), "kb": (1e-4, 100.0)}

# Layout of the drive block the plant vector carries after ArmParams.as_array() (pairs:
# joint 1 at the index, joint 2 after it).
D_KT, D_KE, D_R, D_L, D_GAIN = P_SIZE, P_SIZE + 2, P_SIZE + 4, P_SIZE + 6, P_SIZE + 8
D_VMAX, D_IMAX = P_SIZE + 10, P_SIZE + 11
D_SIZE = P_SIZE + 12
N_STATE_ELECTRIC = 6     # [q1, q2, q1', q2', i1, i2]: the state length selects the model


@dataclass(frozen=True)
class DriveParams:
    """The drives' electrics of Table II; ``electrics=False`` (default) is Eqs. 43-44.

    ``tau_e_s``: the armature's L/R (s); ``amp_volts``: the amplifier's output limit (V,
    default the rated 120 V); ``current_limit_a``: the amplifier's current limit (A, default
    Table II's stall current at rated voltage); ``kt`` (N m/A), ``kb`` (V s/rad): the
    motor's torque and voltage constants at its shaft.  Ranges: :data:`RANGES`.
    """

    electrics: bool = False
    tau_e_s: float = TAU_E
    amp_volts: float = RATED_VOLTS
    current_limit_a: float = STALL_AMPS
    kt: float = KT
    kb: float = KB

    def __post_init__(self):
        require(isinstance(self.electrics, (bool, np.bool_)), "electrics", "True or False",
                self.electrics)
        object.__setattr__(self, "electrics", bool(self.electrics))
        units = {"tau_e_s": "s", "amp_volts": "V", "current_limit_a": "A", "kt": "N m/A",
                 "kb": "V s/rad"}
        for name, (lo, hi) in RANGES.items():
            object.__setattr__(self, name, within(name, getattr(self, name), lo, hi, units[name]))

    def world(self) -> dict:
        """What the run's metadata says of the drives."""
        return {"electrics": self.electrics, "tau_e_s": self.tau_e_s,
                "amp_volts": self.amp_volts, "current_limit_a": self.current_limit_a}


def _check(arm, drive, gear):
    if not isinstance(arm, ArmParams):
        raise ConfigError("arm", "an ArmParams", type(arm).__name__)
    if not isinstance(drive, DriveParams):
        raise ConfigError("drive", "a DriveParams", type(drive).__name__)
    require(isinstance(gear, (int, float)) and gear > 0, "gear", "a number > 0", gear)
    require(min(arm.h2) > 0, "arm.h2", "two numbers > 0 with the drive electrics on (the "
                                       "amplifier gain is Kb N / h2)", arm.h2)


def derived(arm: ArmParams, drive: DriveParams, gear: float) -> dict:
    """The per-joint constants of the armature circuit that reproduce ``arm``'s h.

    Parameters
    ----------
    arm : ArmParams
        The plant, whose ``h2``, ``h3`` fix the amplifier gain and the resistance.
    drive : DriveParams
        Kt, Kb and L/R.
    gear : float
        The harmonic drive's ratio N (``BoardConfig.gear``).

    Returns
    -------
    dict
        ``kt_joint`` (N m/A), ``ke_joint`` (V s/rad), ``gain`` (V/V), ``R`` (Ω), ``L`` (H):
        arrays of two, joint 1 first (formulas in the module docstring).
    """
    _check(arm, drive, gear)
    h2, h3 = np.asarray(arm.h2), np.asarray(arm.h3)
    kt_joint = np.full(2, drive.kt * gear)
    ke_joint = np.full(2, drive.kb * gear)
    r = kt_joint * ke_joint * h3 / h2
    return {"kt_joint": kt_joint, "ke_joint": ke_joint, "gain": ke_joint / h2, "R": r,
            "L": drive.tau_e_s * r}


def plant_vector(arm: ArmParams, drive: DriveParams, gear: float) -> np.ndarray:
    """The plant's parameter vector: ``arm.as_array()``, and the drive block when on.

    With the electrics off it is ``arm.as_array()`` itself, so the plant and its traces are
    today's; on, ``D_SIZE`` entries laid out by the ``D_*`` constants.
    """
    p = arm.as_array()
    if not drive.electrics:
        return p
    d = derived(arm, drive, gear)
    out = np.empty(D_SIZE)
    out[:P_SIZE] = p
    for base, key in ((D_KT, "kt_joint"), (D_KE, "ke_joint"), (D_R, "R"), (D_L, "L"),
                      (D_GAIN, "gain")):
        out[base:base + 2] = d[key]
    out[D_VMAX] = drive.amp_volts
    out[D_IMAX] = drive.current_limit_a
    return out


def table_agreement(arm: ArmParams = ArmParams(), gear: float = 60.0) -> dict:
    """Table III's h against what Table II implies, as ratios Table III / Table II per joint.

    ``mechanical_time_constant``: h1/h2 against TAU_M; ``reflected_inertia``: h1/h3
    against Jm N^2; ``damping``: h2/h3 against Kt Kb N^2 / R (R of Table II).

    Returns
    -------
    dict
        name -> [joint 1, joint 2] ratios (1.0 would be full agreement).
    """
    h1, h2, h3 = (np.asarray(x) for x in (arm.h1, arm.h2, arm.h3))
    implied = {"mechanical_time_constant": (h1 / h2, TAU_M),
               "reflected_inertia": (h1 / h3, JM * gear**2),
               "damping": (h2 / h3, KT * KB * gear**2 / R_TABLE_II)}
    return {name: [float(x) for x in table / ii] for name, (table, ii) in implied.items()}
