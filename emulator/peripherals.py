"""The board's ports: two encoder counters (16 bits on the paper's board), two D/A converters
(12 bits), the sample timer.

Pure functions with jitted kernels, so the closed loop (numba) and the
property tests use the same arithmetic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numba.extending import register_jitable

__all__ = ["BoardConfig", "CLOCK_HZ_RANGE", "PERIOD_S_RANGE", "MIN_COUNTS_PER_TURN", "GEAR_RANGE",
           "DAC_VOLTS_RANGE", "DAC_BITS", "ENCODER_BITS", "DAC_OFFSET_SHARE", "DAC_GAIN_ERROR_RANGE",
           "MAX_WAIT_STATES", "MAX_LOGGED", "PERIOD_TOLERANCE", "max_counts_per_turn", "encoder_port", "wrap_diff",
           "encoder_count", "count_difference", "dac_volts", "ideal_dac_volts", "nearest_dac_code",
           "next_tick", "periods_to_reach"]

from smc68k.emulator.errors import integer_within, require, within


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


def max_counts_per_turn(gear: float) -> int:
    """The most encoder counts per motor turn a board of ``gear`` takes: one joint turn
    (``counts_per_turn * gear`` counts) inside the firmware's signed 32-bit count."""
    return int(2**31 // gear)


# Gear: 1 (direct drive) to 1000 (beyond the largest harmonic-drive ratios, about 1:320).
GEAR_RANGE = (1.0, 1000.0)
# D/A full scale: the amplifier inputs of the time took from ±1 V to ±24 V.
DAC_VOLTS_RANGE = (1.0, 24.0)
# D/A width: every width from 8 to 16 bits (the firmware's offset-binary code and the
# clamp work for any); the converters of the time were 8, 10, 12, 14 and 16 bits.
DAC_BITS = tuple(range(8, 17))
# Encoder port width: an 8-bit counter (the narrowest the 68000 differences with SUB.B) to
# the 32-bit register of the firmware's count (emulator.costs.statements: the difference
# of each width).
ENCODER_BITS = (8, 32)
# The converter's errors, applied where the plant sees the D/A output: an offset of at most
# a tenth of half scale (the parts of the time: ±½ to a few LSB) and a gain error of ±10 %
# (data sheets: ±0.1 to ±1 % of full scale).
DAC_OFFSET_SHARE = 0.1
DAC_GAIN_ERROR_RANGE = (-0.1, 0.1)


# Bus wait states: a DTACK* delay of more than 15 clocks is no memory a board would use
# (the ISS's board, emulator.iss.target.Board, takes the same bound).
MAX_WAIT_STATES = 15
MAX_LOGGED = 64          # values logged per sample
# A time within this fraction of a period below a whole number of periods is at that
# number: t / T of a time written as k * T may round to just under k.
PERIOD_TOLERANCE = 1e-9


@dataclass(frozen=True)
class BoardConfig:
    """The MC68000 single-board computer of Fig. 3.

    ``counts_per_turn``: encoder counts per motor-shaft turn (500 lines in
    quadrature = 2000); ``gear``: the arm's harmonic-drive ratio (motor turns per
    joint turn, 1:60), the one value of it in the project (the arm's dynamics,
    hostsim.arm_params, are referred to the joint and need none; the encoder is on
    the motor shaft), so a joint turn is ``counts_per_turn * gear`` counts; ``dac_volts``: D/A full scale ±V;
    ``period_s``: sample timer period; ``clock_hz``: CPU clock; ``dac_bits``: D/A width;
    ``encoder_bits``: the encoder port's width (the counter wraps modulo 2^bits; the
    firmware's wrap-safe difference reads a motion of less than 2^(bits-1) counts a
    sample); ``dac_offset_lsb``, ``dac_gain_error``: the converter's offset (in codes) and
    relative gain error, in the voltage the plant receives (the firmware does not know
    them; 0 and 0: the ideal converter).  Each is refused outside the ranges above with a
    :class:`emulator.errors.ConfigError`.
    """
    clock_hz: float = 8e6
    period_s: float = 0.015
    counts_per_turn: int = 2000
    gear: float = 60.0
    dac_volts: float = 10.0
    dac_bits: int = 12
    encoder_bits: int = 16
    dac_offset_lsb: float = 0.0
    dac_gain_error: float = 0.0
    wait_states: int = 0            # bus wait states, 0..15 (emulator.overheads)
    interrupt: bool = False         # the step runs in the timer's interrupt handler
    logging: int = 0                # 32-bit values logged to RAM per sample (0: off)

    def __post_init__(self):
        within("clock_hz", self.clock_hz, *CLOCK_HZ_RANGE, "Hz")
        within("period_s", self.period_s, *PERIOD_S_RANGE, "s")
        within("gear", self.gear, *GEAR_RANGE)
        integer_within("counts_per_turn", self.counts_per_turn, MIN_COUNTS_PER_TURN,
                       max_counts_per_turn(self.gear))
        within("dac_volts", self.dac_volts, *DAC_VOLTS_RANGE, "V")
        integer_within("dac_bits", self.dac_bits, DAC_BITS[0], DAC_BITS[-1])
        integer_within("encoder_bits", self.encoder_bits, *ENCODER_BITS)
        most = DAC_OFFSET_SHARE * self.dac_mid
        within("dac_offset_lsb", self.dac_offset_lsb, -most, most,
               f"codes (a tenth of half scale at {self.dac_bits} bits)")
        within("dac_gain_error", self.dac_gain_error, *DAC_GAIN_ERROR_RANGE,
               "(relative: -0.1 is 10 % low)")
        integer_within("wait_states", self.wait_states, 0, MAX_WAIT_STATES)
        integer_within("logging", self.logging, 0, MAX_LOGGED)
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

    @property
    def port_half(self) -> int:
        """2^(encoder_bits - 1): the wrap-safe difference reads motions below this (counts)."""
        return 1 << (self.encoder_bits - 1)

    def volts(self, codes):
        """The voltage the plant receives for D/A ``codes`` (scalar or array), the converter's
        offset and gain error included (:func:`dac_volts`)."""
        return dac_volts(codes, self.dac_mid, self.dac_volts, self.dac_offset_lsb,
                         self.dac_gain_error)


@njit(cache=True)
def encoder_port(theta, theta_home, counts_per_rad, bits):
    """A ``bits``-wide port's reading: whole counts since home, modulo 2^bits (0 .. 2^bits - 1)."""
    return np.int64(math.floor((theta - theta_home) * counts_per_rad)) & ((np.int64(1) << bits) - 1)


@njit(cache=True)
def wrap_diff(new, old, bits):
    """(new − old) mod 2^bits as a signed ``bits``-bit number: exact while |motion| < 2^(bits-1)."""
    m = np.int64(1) << bits
    d = (new - old) & (m - 1)
    return d - m if d >= m >> 1 else d


@njit(cache=True)
def encoder_count(theta, theta_home, counts_per_rad):
    """The reading of the paper's port, 16 bits wide (:func:`encoder_port` for any width)."""
    return encoder_port(theta, theta_home, counts_per_rad, 16)


@njit(cache=True)
def count_difference(new, old):
    """The wrap-safe difference of two readings of the paper's 16-bit port
    (:func:`wrap_diff` for any width)."""
    return wrap_diff(new, old, 16)


@njit(cache=True)
def dac_volts(code, mid, volts_full, offset_lsb, gain_error):
    """Output voltage of an offset-binary D/A for ``code`` (code ``mid`` = 0 V ideally):
    ``(code − mid + offset_lsb) · (volts_full / mid) · (1 + gain_error)``.

    With no offset and no gain error, exactly ``(code − mid) · (volts_full / mid)`` (adding
    0.0 and multiplying by 1.0 change no bit)."""
    return (code - mid + offset_lsb) * (volts_full / mid) * (1.0 + gain_error)


@njit(cache=True)
def ideal_dac_volts(code, mid, volts_full):
    """Output voltage of an ideal offset-binary D/A for ``code`` (code ``mid`` = 0 V)."""
    return dac_volts(code, mid, volts_full, 0.0, 0.0)


@njit(cache=True)
def nearest_dac_code(volts, mid, code_max, volts_full):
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


@register_jitable
def periods_to_reach(t, period):
    """The fewest whole periods that reach time ``t``: ``ceil(t / period)``, a ``t`` within
    :data:`PERIOD_TOLERANCE` of a period below a multiple taken as that multiple.

    The timer tick at which a time lands (the first at or after it), the ticks of a run of
    ``t`` seconds, and the RK4 steps of at most ``period`` over an interval ``t`` long.
    Plain Python on the host (an integer of any size), compiled into the kernels that
    call it.
    """
    return math.ceil(t / period - PERIOD_TOLERANCE)
