"""The board's ports: two 16-bit encoder counters, two 12-bit D/A converters, the sample timer.

Pure functions with jitted kernels, so the closed loop (numba) and the
property tests use the same arithmetic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

__all__ = ["BoardConfig", "CLOCK_HZ_RANGE", "PERIOD_S_RANGE", "MIN_COUNTS_PER_TURN", "GEAR_RANGE",
           "DAC_VOLTS_RANGE", "DAC_BITS", "encoder16", "diff16", "dac12_volts", "dac12_code",
           "next_tick"]

from emulator.errors import integer_within, require, within


# Allowed ranges of the board's numbers, each with what it means physically.
# Clock: the slowest 68000s ran at 4 MHz; 100 kHz leaves room to slow the board down, and
# with the shortest period it still gives one cycle per period.  1e13 Hz is far past any
# part: the README's "no computation delay" runs use 1e12 (a step then takes nanoseconds).
CLOCK_HZ_RANGE = (1e5, 1e13)
# Period: 10 us (100 kHz sampling, beyond what the ports and the plant's time constants
# need) to 1 s (one sample per second is no longer a controller for a 3-s move).
PERIOD_S_RANGE = (1e-5, 1.0)
# Encoder counts per motor turn: at least one line in quadrature (4 counts); at most what
# keeps one joint turn (counts_per_turn * gear) inside the firmware's signed 32-bit count.
MIN_COUNTS_PER_TURN = 4
# Gear: 1 (direct drive) to 1000 (beyond the largest harmonic-drive ratios, about 1:320).
GEAR_RANGE = (1.0, 1000.0)
# D/A full scale: the amplifier inputs of the time took from ±1 V to ±24 V.
DAC_VOLTS_RANGE = (1.0, 24.0)
DAC_BITS = (8, 10, 12, 14, 16)


@dataclass(frozen=True)
class BoardConfig:
    """The MC68000 single-board computer of Fig. 3.

    ``counts_per_turn``: encoder counts per motor-shaft turn (500 lines in
    quadrature = 2000); ``gear``: the arm's harmonic-drive ratio (motor turns per
    joint turn, 1:60), the one value of it in the project (the arm's dynamics,
    hostsim.arm_params, are referred to the joint and need none; the encoder is on
    the motor shaft), so a joint turn is ``counts_per_turn * gear`` counts; ``dac_volts``: D/A full scale ±V;
    ``period_s``: sample timer period; ``clock_hz``: CPU clock.  Each is refused
    outside the ranges above with a :class:`emulator.errors.ConfigError`.
    """
    clock_hz: float = 8e6
    period_s: float = 0.015
    counts_per_turn: int = 2000
    gear: float = 60.0
    dac_volts: float = 10.0
    dac_bits: int = 12

    def __post_init__(self):
        within("clock_hz", self.clock_hz, *CLOCK_HZ_RANGE, "Hz")
        within("period_s", self.period_s, *PERIOD_S_RANGE, "s")
        within("gear", self.gear, *GEAR_RANGE)
        integer_within("counts_per_turn", self.counts_per_turn, MIN_COUNTS_PER_TURN,
                       int(2**31 // self.gear))
        within("dac_volts", self.dac_volts, *DAC_VOLTS_RANGE, "V")
        require(self.dac_bits in DAC_BITS, "dac_bits", f"one of {', '.join(map(str, DAC_BITS))}",
                self.dac_bits)
        # implied by the two lower bounds; kept so that a change of range cannot divide by 0
        require(self.budget_cycles >= 1, "clock_hz * period_s", "at least one clock cycle per period",
                self.clock_hz * self.period_s)

    @property
    def budget_cycles(self) -> int:
        """Clock cycles in one sample period (15 ms at 8 MHz: 120,000)."""
        return int(round(self.clock_hz * self.period_s))

    @property
    def counts_per_rad(self) -> float:
        """Encoder counts per radian of joint motion."""
        return self.counts_per_turn * self.gear / (2.0 * math.pi)

    @property
    def dac_mid(self) -> int:
        """Offset-binary code of 0 V (2048 for 12 bits)."""
        return 1 << (self.dac_bits - 1)

    @property
    def dac_max(self) -> int:
        return (1 << self.dac_bits) - 1

    @property
    def codes_per_volt(self) -> float:
        return self.dac_mid / self.dac_volts


@njit(cache=True)
def encoder16(theta, theta_home, counts_per_rad):
    """The 16-bit port's reading: whole counts since home, modulo 2^16 (0..65535)."""
    return np.int64(math.floor((theta - theta_home) * counts_per_rad)) & 0xFFFF


@njit(cache=True)
def diff16(new, old):
    """(new − old) mod 2^16 as a signed 16-bit number: exact while |motion| < 2^15 counts."""
    d = (new - old) & 0xFFFF
    return d - 0x10000 if d >= 0x8000 else d


@njit(cache=True)
def dac12_volts(code, mid, volts_full):
    """Output voltage of an offset-binary D/A for ``code`` (code ``mid`` = 0 V)."""
    return (code - mid) * (volts_full / mid)


@njit(cache=True)
def dac12_code(volts, mid, code_max, volts_full):
    """Nearest code for ``volts``, saturated to [0, code_max] (host-side reference quantizer)."""
    c = math.floor(volts * (mid / volts_full) + mid + 0.5)
    if c < 0:
        return np.int64(0)
    if c > code_max:
        return np.int64(code_max)
    return np.int64(c)


@njit(cache=True)
def next_tick(cycles, budget_cycles):
    """Ticks from this sample to the next: 1 if the step fits, else the first tick after it ends."""
    if cycles <= budget_cycles:
        return np.int64(1)
    return np.int64((cycles + budget_cycles - 1) // budget_cycles)
