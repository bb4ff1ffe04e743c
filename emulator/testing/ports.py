"""Strategies for the board's ports: board configurations, encoder readings and motions, D/A codes."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from hypothesis import strategies as st

from smc68k.emulator.errors import integer_within, positive, require, within
from smc68k.emulator.peripherals import (CLOCK_HZ_RANGE, DAC_BITS, DAC_GAIN_ERROR_RANGE, DAC_OFFSET_SHARE,
                                         DAC_VOLTS_RANGE, ENCODER_BITS, GEAR_RANGE, MIN_COUNTS_PER_TURN,
                                         PERIOD_S_RANGE, BoardConfig)

__all__ = ["boards", "encoder_counts", "joint_motions", "Motion", "dac_codes", "drive_volts",
           "PORT_MOD", "PORT_HALF", "port_speed_limit"]

#: The paper's encoder port counts modulo 2^16; the firmware's difference is exact below
#: 2^15 counts (a port of n bits: 2^n and 2^(n-1), ``BoardConfig.port_half``).
PORT_MOD = 1 << 16
PORT_HALF = 1 << 15
_BOARD_FIELDS = tuple(f.name for f in fields(BoardConfig))
_TRAVEL = 1 << 30        # counts: half the range of the firmware's signed 32-bit count


def _log_floats(lo: float, hi: float):
    """Floats spread evenly in log scale over [lo, hi], with both ends drawn too."""
    inner = st.floats(math.log(lo), math.log(hi)).map(lambda x: min(hi, max(lo, math.exp(x))))
    return st.one_of(st.sampled_from([lo, hi]), inner)


def _strategy(x):
    return x if isinstance(x, st.SearchStrategy) else st.just(x)


def boards(**given):
    """Board configurations with every field drawn within its validated range.

    Parameters
    ----------
    **given
        A :class:`emulator.peripherals.BoardConfig` field name with a value (fixed) or a
        strategy (narrowed), e.g. ``period_s=0.015``; the other fields are drawn:
        ``clock_hz``, ``period_s``, ``gear`` log-uniformly over their ranges (ends
        included), ``counts_per_turn`` from 4 up to the most a signed 32-bit joint count
        holds at that gear, ``dac_volts`` uniformly, ``dac_bits`` from ``DAC_BITS``,
        ``encoder_bits`` from 8 to 32 (8, 16 and 32 favoured), ``dac_offset_lsb`` and
        ``dac_gain_error`` 0 (the ideal converter) or uniformly within their ranges.

    Returns
    -------
    SearchStrategy of BoardConfig

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(boards(dac_bits=12))
    ... def test_mid_code_is_zero_volts(board):
    ...     assert board.dac_mid == 2048
    >>> test_mid_code_is_zero_volts()
    """
    unknown = sorted(set(given) - set(_BOARD_FIELDS))
    require(not unknown, ", ".join(unknown), f"BoardConfig fields ({', '.join(_BOARD_FIELDS)})")
    draw_field = {"clock_hz": _log_floats(*CLOCK_HZ_RANGE),
                  "period_s": _log_floats(*PERIOD_S_RANGE),
                  "gear": _log_floats(*GEAR_RANGE),
                  "dac_volts": st.floats(*DAC_VOLTS_RANGE),
                  "dac_bits": st.sampled_from(DAC_BITS),
                  "encoder_bits": st.one_of(st.sampled_from([8, 16, 32]),
                                            st.integers(*ENCODER_BITS)),
                  "dac_gain_error": st.one_of(st.just(0.0), st.floats(*DAC_GAIN_ERROR_RANGE))}
    offset_given = "dac_offset_lsb" in given
    draw_field.update({k: _strategy(v) for k, v in given.items()
                       if k not in ("counts_per_turn", "dac_offset_lsb")})

    @st.composite
    def build(draw):
        kw = {name: draw(s) for name, s in draw_field.items()}
        if "counts_per_turn" in given:
            kw["counts_per_turn"] = draw(_strategy(given["counts_per_turn"]))
        else:      # the upper bound depends on the gear (BoardConfig's own rule)
            kw["counts_per_turn"] = draw(st.integers(MIN_COUNTS_PER_TURN,
                                                     int(2**31 // kw["gear"])))
        if offset_given:
            kw["dac_offset_lsb"] = draw(_strategy(given["dac_offset_lsb"]))
        else:      # the range is a share of half scale (BoardConfig's own rule)
            most = DAC_OFFSET_SHARE * (1 << (kw["dac_bits"] - 1))
            kw["dac_offset_lsb"] = draw(st.one_of(st.just(0.0), st.floats(-most, most)))
        return BoardConfig(**kw)

    return build()


def encoder_counts(max_step: int | None = None, min_size: int = 2, max_size: int = 64,
                   joints: int = 1, bits: int = 16):
    """Sequences of ``bits``-wide encoder port readings that wrap, with a bounded motion per sample.

    Each reading is in 0 .. 2^bits - 1 (65535 for the paper's 16 bits); from one sample to
    the next the count moves by at most ``max_step`` counts (either way), modulo 2^bits, so
    the firmware's wrap-safe difference (:func:`emulator.peripherals.wrap_diff`) reads the
    motion exactly when ``max_step < 2^(bits-1)``.  Starts near the wrap points (0,
    2^bits - 1, 2^(bits-1)) are favoured.

    Parameters
    ----------
    max_step : int, optional
        Largest motion per sample in counts, 0 .. 2^(bits-1) - 1 (the default).
    min_size, max_size : int
        Number of readings (samples), 1 <= min_size <= max_size <= 10000.
    joints : int
        1: a list of ints; more: a list of tuples, one reading per joint.
    bits : int
        The port's width, 8 to 32.

    Returns
    -------
    SearchStrategy of list

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.emulator.peripherals import count_difference
    >>> count_difference(0, 0xFFFF)           # one count forward, across the wrap
    1
    >>> @given(encoder_counts(max_step=100))
    ... def test_steps_are_small(readings):
    ...     assert all(abs(count_difference(b, a)) <= 100 for a, b in zip(readings, readings[1:]))
    >>> test_steps_are_small()
    """
    integer_within("bits", bits, *ENCODER_BITS)
    mod, half = 1 << bits, 1 << (bits - 1)
    max_step = half - 1 if max_step is None else max_step
    integer_within("max_step", max_step, 0, half - 1)
    integer_within("max_size", max_size, 1, 10000)
    integer_within("min_size", min_size, 1, max_size)
    integer_within("joints", joints, 1, 16)
    near_wrap = st.sampled_from([0, mod - 1, half - 1, half]).flatmap(
        lambda c: st.integers(-max_step, max_step).map(lambda d: (c + d) % mod))
    start = st.one_of(near_wrap, st.integers(0, mod - 1))
    step = st.integers(-max_step, max_step)

    def walk(first, steps):
        out = [first]
        for d in steps:
            out.append((out[-1] + d) % mod)
        return out

    @st.composite
    def build(draw):
        n = draw(st.integers(min_size, max_size))
        per_joint = [walk(draw(start), draw(st.lists(step, min_size=n - 1, max_size=n - 1)))
                     for _ in range(joints)]
        return per_joint[0] if joints == 1 else [tuple(r) for r in zip(*per_joint)]

    return build()


@dataclass(frozen=True)
class Motion:
    """A joint motion sampled at the board's period: what the shaft did, exactly.

    ``theta[k]``, ``omega[k]``: angle (rad) and speed (rad/s) at ``t_k = k * period_s``;
    ``accel[k]``: the constant acceleration (rad/s^2) between ``t_k`` and ``t_(k+1)``;
    ``max_accel``: max |accel| (the bound a finite difference's error depends on);
    ``home``: the angle at which the port reads 0 (the firmware's ``home``).  Arrays
    have one column per joint.
    """
    period_s: float
    home: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    accel: np.ndarray
    max_accel: float


def port_speed_limit(board: BoardConfig) -> float:
    """Fastest joint speed (rad/s) whose motion per sample the port's difference reads exactly.

    A motion of ``|omega| T`` rad moves the floored count by less than ``|omega| T c + 1``;
    that must stay below 2^(bits-1) counts (2^15 on the paper's 16-bit port).
    """
    return (board.port_half - 2) / (board.period_s * board.counts_per_rad)


def joint_motions(board: BoardConfig, max_accel: float = 100.0, max_speed: float | None = None,
                  min_samples: int = 3, max_samples: int = 40, joints: int = 2):
    """Joint motions of bounded acceleration and speed, sampled at ``board.period_s``.

    The acceleration is constant within each sample interval, drawn in
    ``[-max_accel, max_accel]`` and clipped so that the speed stays within
    ``max_speed`` (so its max |acceleration| is at most ``max_accel``); angle and speed at
    the samples are exact to float64 rounding (``theta += omega T + a T^2 / 2``).  Any
    motion of bounded acceleration is such a motion at the sample instants up to the
    acceleration's variation within a period.  The start is within the counts of home the
    firmware's power-up assumes (|count| < 2^(bits-1)), starts at home favoured so the port
    wraps through 0; ``home`` is drawn within ±π.

    Parameters
    ----------
    board : BoardConfig
        Gives the period and the counts per radian.
    max_accel : float
        Largest |acceleration|, rad/s^2, >= 0.
    max_speed : float, optional
        Largest |speed|, rad/s; default and upper limit :func:`port_speed_limit`, or less
        where ``max_samples`` samples at that speed would travel 2^30 counts (the
        firmware's 32-bit count holds the start and the travel).
    min_samples, max_samples : int
        Samples per motion, 2 <= min_samples <= max_samples <= 10000.
    joints : int
        Columns of the arrays (1 to 16).

    Returns
    -------
    SearchStrategy of Motion

    Examples
    --------
    >>> from hypothesis import given
    >>> import numpy as np
    >>> from smc68k.emulator.peripherals import BoardConfig
    >>> @given(joint_motions(BoardConfig(), max_accel=5.0))
    ... def test_speed_changes_slowly(m):
    ...     assert (abs(np.diff(m.omega, axis=0)) <= 5.0 * m.period_s + 1e-12).all()
    >>> test_speed_changes_slowly()
    """
    require(isinstance(board, BoardConfig), "board", "a BoardConfig", type(board).__name__)
    integer_within("max_samples", max_samples, 2, 10000)
    T, c = board.period_s, board.counts_per_rad
    # the firmware's count is a signed 32-bit number: the start and the whole travel each
    # stay below 2^30 counts (a limit only for ports wider than 16 bits or long motions)
    limit = min(port_speed_limit(board), (_TRAVEL - 2) / ((max_samples - 1) * T * c))
    max_speed = limit if max_speed is None else within("max_speed", max_speed, 0.0, limit, "rad/s")
    max_accel = within("max_accel", max_accel, 0.0, 1e12, "rad/s^2")
    integer_within("min_samples", min_samples, 2, max_samples)
    integer_within("joints", joints, 1, 16)
    reach = (min(board.port_half, _TRAVEL) - 2) / c   # |theta0 - home| the power-up count allows
    unit = st.floats(-1.0, 1.0)

    @st.composite
    def build(draw):
        n = draw(st.integers(min_samples, max_samples))
        home = np.array([draw(st.floats(-math.pi, math.pi)) for _ in range(joints)])
        theta = np.empty((n, joints))
        omega = np.empty((n, joints))
        accel = np.empty((n - 1, joints))
        for j in range(joints):
            offset = draw(st.one_of(st.just(0.0), st.floats(-1.0, 1.0).map(lambda u: u * reach),
                                    st.floats(-3.0, 3.0).map(lambda u: u / c)))
            theta[0, j] = home[j] + offset
            omega[0, j] = draw(unit) * max_speed
            for k in range(n - 1):
                a = draw(unit) * max_accel
                # keep the speed at the next sample inside the limit (the interval holds 0)
                a = min(max(a, (-max_speed - omega[k, j]) / T), (max_speed - omega[k, j]) / T)
                accel[k, j] = a
                theta[k + 1, j] = theta[k, j] + omega[k, j] * T + 0.5 * a * T * T
                omega[k + 1, j] = omega[k, j] + a * T
        peak = float(np.max(np.abs(accel))) if accel.size else 0.0
        return Motion(T, home, theta, omega, accel, peak)

    return build()


def dac_codes(board: BoardConfig | None = None):
    """D/A codes of the board's converter: 0 .. ``dac_max`` (ends and mid-scale favoured).

    Parameters
    ----------
    board : BoardConfig, optional
        Default: the paper's board (12 bits).

    Returns
    -------
    SearchStrategy of int

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(dac_codes())
    ... def test_in_range(code):
    ...     assert 0 <= code <= 4095
    >>> test_in_range()
    """
    board = BoardConfig() if board is None else board
    ends = st.sampled_from([0, 1, board.dac_mid - 1, board.dac_mid, board.dac_mid + 1,
                            board.dac_max - 1, board.dac_max])
    return st.one_of(ends, st.integers(0, board.dac_max))


def drive_volts(board: BoardConfig | None = None, beyond: float = 1.5):
    """Amplifier voltages the firmware may compute: within ``±beyond · dac_volts``.

    Besides uniform draws: exactly ±full scale, and the voltages halfway between two codes
    (where rounding decides) and next to them.

    Parameters
    ----------
    board : BoardConfig, optional
        Default: the paper's board (±10 V).
    beyond : float
        The range as a multiple of full scale (> 0; above 1 reaches saturation).

    Returns
    -------
    SearchStrategy of float

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(drive_volts(beyond=1.0))
    ... def test_within_full_scale(v):
    ...     assert abs(v) <= 10.0
    >>> test_within_full_scale()
    """
    board = BoardConfig() if board is None else board
    positive("beyond", beyond)
    full = beyond * board.dac_volts
    half_code = st.integers(-board.dac_mid - 2, board.dac_mid + 1).map(
        lambda k: (k + 0.5) / board.codes_per_volt)
    near = st.tuples(half_code, st.sampled_from([-1, 0, 1])).map(lambda hv: np.nextafter(
        hv[0], math.inf * hv[1]) if hv[1] else hv[0]).map(float)
    return st.one_of(st.floats(-full, full), st.sampled_from([-board.dac_volts, board.dac_volts]),
                     near.filter(lambda v: abs(v) <= full))
