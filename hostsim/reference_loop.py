"""The paper's law and plant written by hand in plain numba float64: the speed limit and an oracle.

Nothing here runs the tracer or the executor.  :func:`law_step` is the controller of
:mod:`firmware.step` written again as straight numba code over host floats, in the
same operation order as the traced firmware (so that in float64 it gives the same
D/A codes bit for bit): the 16-bit encoder ports read by their wrap-safe difference,
angles from the 32-bit count, backward-difference speeds (Eq. 5 ff.), the 4-3-4
trajectory, Eqs. 5 and 8, the two-link regressor, Eq. 36 (or 16), Eq. 10, the drive
voltage of Eqs. 43-44 and the 12-bit D/A quantization.  :func:`reference_run` closes
the loop around it with the board's ports (:mod:`emulator.peripherals`) and the same
plant integration as :mod:`hostsim.loop_kernel` (RK4, the D/A write landing a given
number of clocks after the sample).

Two uses: ``smc68k bench`` times it as the cost per sample no executor can beat, and
``tests/test_reference_loop.py`` holds the traced firmware to it.  It knows one
firmware, :class:`firmware.config.FirmwareConfig` (the reason it reads the firmware's
configuration, not only its interface); a ROM trajectory is refused.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from smc68k.emulator.errors import ConfigError, require
from smc68k.emulator.peripherals import encoder_count, ideal_dac_volts, next_tick
from smc68k.firmware.config import FirmwareConfig
from smc68k.firmware.trajectory import joint_coefficients
from smc68k.hostsim.loop_kernel import DIVERGED, OK, advance, diverged

__all__ = ["LawConstants", "law_constants", "law_step", "power_up", "reference_codes",
           "ReferenceRun", "reference_run", "MEMORY"]

# the law's constants, one float64 vector (indices below)
(RAD_PER_COUNT, SPEED_SCALE, HOME1, HOME2, PERIOD, LAMBDA, E, SIGMA_D, BETA1, BETA2, BETA3,
 DELTA1, DELTA2, DELTA3, H2_1, H2_2, H3_1, H3_2, CODES_PER_VOLT, DAC_OFFSET, DAC_MAX, T1, T12,
 T_END, SIGN_LAW, FACTORED, FROM_TICKS, N_CONST) = range(28)
# the law's RAM: previous port reading and 32-bit count per joint, the last tick
PREV1, PREV2, POS1, POS2, LAST_TICK, MEMORY = range(6)

LawConstants = namedtuple("LawConstants", ["c", "k", "dk", "ddk"])
LawConstants.__doc__ = ("The law's scalars (``c``, indexed by this module's constants) and the "
                        "trajectory's coefficients per (joint, segment): c_p, p c_p, p (p-1) c_p.")


def law_constants(fw: FirmwareConfig, board) -> LawConstants:
    """The constants :func:`law_step` reads, computed on the host as the firmware's trace does."""
    require(isinstance(fw, FirmwareConfig), "firmware",
            "the paper's sliding-mode law (firmware.config.FirmwareConfig)", type(fw).__name__)
    if fw.trajectory_table:
        raise ConfigError("trajectory_table", "False (the reference loop evaluates the 4-3-4 "
                                              "polynomials)", fw.trajectory_table)
    # what it was written for: the 16-bit ports and the backward (or elapsed-ticks) speed
    require(board.encoder_bits == 16, "encoder_bits", "16 (the reference loop's ports)",
            board.encoder_bits)
    require(fw.speed_estimate in ("backward", "ticks"), "speed_estimate",
            "backward or ticks (the reference loop has no filtered estimate)", fw.speed_estimate)
    c = np.zeros(N_CONST)
    c[RAD_PER_COUNT] = 1.0 / board.counts_per_rad
    c[SPEED_SCALE] = c[RAD_PER_COUNT] / board.period_s
    c[HOME1], c[HOME2] = fw.trajectory.start
    c[PERIOD] = board.period_s
    c[LAMBDA], c[E], c[SIGMA_D] = fw.sigma_s, fw.g / fw.l1, fw.sigma_d
    c[BETA1:BETA3 + 1] = fw.beta_hat
    c[DELTA1:DELTA3 + 1] = fw.delta
    c[H2_1:H2_2 + 1] = fw.h2
    c[H3_1:H3_2 + 1] = fw.h3
    c[CODES_PER_VOLT], c[DAC_OFFSET], c[DAC_MAX] = (board.codes_per_volt, board.dac_mid + 0.5,
                                                    board.dac_max)
    t1, t2, t3 = fw.trajectory.times
    c[T1], c[T12], c[T_END] = t1, t1 + t2, t1 + t2 + t3
    c[SIGN_LAW], c[FACTORED] = fw.switching == "sign", fw.factored
    c[FROM_TICKS] = fw.speed_from_ticks
    coef = joint_coefficients(fw.trajectory)              # (joint, segment, power)
    p = np.arange(5)
    return LawConstants(c, coef.copy(), coef[:, :, 1:] * p[1:], coef[:, :, 2:] * (p[2:] * (p[2:] - 1)))


@njit(cache=True)
def _horner(coef, tau):
    acc = coef[-1]
    for i in range(coef.shape[0] - 2, -1, -1):
        acc = acc * tau + coef[i]
    return acc


@njit(cache=True)
def _to_int(a):
    """REAL -> integer: toward zero, saturated to 32 bits, NaN -> 0 (the firmware's F2I)."""
    if a != a:
        return np.int64(0)
    if a >= 2147483647.0:
        return np.int64(2147483647)
    if a <= -2147483648.0:
        return np.int64(-2147483648)
    return np.int64(math.trunc(a))


@njit(cache=True)
def power_up(mem, count1, count2, tick):
    """The board's initialisation: the previous readings are the first ones, the counts from
    home those readings sign-extended from 16 bits, the last tick this one."""
    for j, count in enumerate((count1, count2)):
        mem[PREV1 + j] = count
        mem[POS1 + j] = count - 0x10000 if count >= 0x8000 else count
    mem[LAST_TICK] = tick


@njit(cache=True)
def _joint_reading(c, mem, j, count, scale):
    """Joint ``j``'s angle and speed from its port reading (and the law's RAM updated)."""
    step = (count - mem[PREV1 + j]) & 0xFFFF                # wrap-safe 16-bit difference
    if step >= 0x8000:
        step -= 0x10000
    mem[PREV1 + j] = count
    total = ((mem[POS1 + j] + step + 0x80000000) & 0xFFFFFFFF) - 0x80000000
    mem[POS1 + j] = total
    return float(total) * c[RAD_PER_COUNT] + c[HOME1 + j], float(step) * scale


@njit(cache=True)
def _joint_errors(c, k, dk, ddk, j, seg, tau, theta, omega):
    """Joint ``j``'s tracking error e, the reference speed and acceleration (Eq. 5) and
    the sliding variable s (Eq. 8)."""
    lam = c[LAMBDA]
    qd = _horner(k[j, seg], tau)
    qd_dot = _horner(dk[j, seg], tau)
    qd_ddot = _horner(ddk[j, seg], tau)
    e = theta - qd
    e_dot = omega - qd_dot
    return qd_dot - lam * e, qd_ddot - lam * e_dot, e_dot + lam * e


@njit(cache=True)
def _switching(c, i, v):
    """Eq. 36 (or 16) on component ``i`` of φ = Φᵀ s."""
    b = c[BETA1 + i]
    if c[SIGN_LAW] != 0.0:
        return 0.0 if v == 0.0 else (-b if v < 0.0 else b)
    return b * v / (abs(v) + c[DELTA1 + i])


@njit(cache=True)
def _code(c, j, u, omega, codes, rounded):
    """The drive voltage of Eqs. 43-44 for joint ``j`` and its 12-bit D/A code."""
    volts = c[H3_1 + j] * u + c[H2_1 + j] * omega
    rounded[j] = volts * c[CODES_PER_VOLT] + c[DAC_OFFSET]
    codes[j] = min(max(_to_int(rounded[j]), 0), np.int64(c[DAC_MAX]))


@njit(cache=True)
def law_step(c, k, dk, ddk, mem, count1, count2, tick, codes, rounded):
    """One sample of the law: port readings and tick in, D/A codes out (``codes``), and the
    value each code was truncated from (``rounded``: ``v · codes/V + mid + ½``).  Scalars
    throughout: nothing is allocated per sample."""
    scale = c[SPEED_SCALE]
    if c[FROM_TICKS] != 0.0:
        elapsed = min(max(tick - mem[LAST_TICK], 1), 2**31 - 1)
        mem[LAST_TICK] = tick
        scale = scale / float(elapsed)
    theta1, omega1 = _joint_reading(c, mem, 0, count1, scale)
    theta2, omega2 = _joint_reading(c, mem, 1, count2, scale)
    # the 4-3-4 trajectory, time held at its end
    t = float(tick) * c[PERIOD]
    tc = t if t < c[T_END] else c[T_END]
    seg = 0 if tc < c[T1] else (1 if tc < c[T12] else 2)
    tau = tc - (0.0 if seg == 0 else (c[T1] if seg == 1 else c[T12]))
    qr_dot1, qr_ddot1, s1 = _joint_errors(c, k, dk, ddk, 0, seg, tau, theta1, omega1)
    qr_dot2, qr_ddot2, s2 = _joint_errors(c, k, dk, ddk, 1, seg, tau, theta2, omega2)
    # the regressor: the paper's Eq. 45 with its corrections (firmware.regressor lists them)
    if c[FACTORED] != 0.0:
        sn1, cs1 = math.sin(theta1), math.cos(theta1)
        sn2, cs2 = math.sin(theta2), math.cos(theta2)
        c12 = cs1 * cs2 - sn1 * sn2
    else:
        cs1, sn2, cs2 = math.cos(theta1), math.sin(theta2), math.cos(theta2)
        c12 = math.cos(theta1 + theta2)
    ee = c[E]
    e_c12 = ee * c12
    phi11 = qr_ddot1 + ee * cs1
    phi12 = qr_ddot1 + qr_ddot2
    phi13 = ((qr_ddot1 + qr_ddot1 + qr_ddot2) * cs2
             - (omega2 * qr_dot1 + (omega1 + omega2) * qr_dot2) * sn2 + e_c12)
    phi23 = omega1 * qr_dot1 * sn2 + qr_ddot1 * cs2 + e_c12
    # Eq. 36 (or 16) on φ = Φᵀ s
    psi1 = _switching(c, 0, phi11 * s1)
    psi2 = _switching(c, 1, phi12 * (s1 + s2))
    psi3 = _switching(c, 2, phi13 * s1 + phi23 * s2)
    # Eq. 10, the drive voltage (Eqs. 43-44) and the D/A code
    u1 = -(phi11 * psi1 + phi12 * psi2 + phi13 * psi3) - c[SIGMA_D] * s1
    u2 = -(phi12 * psi2 + phi23 * psi3) - c[SIGMA_D] * s2
    _code(c, 0, u1, omega1, codes, rounded)
    _code(c, 1, u2, omega2, codes, rounded)


@njit(cache=True)
def _codes_kernel(c, k, dk, ddk, counts, ticks, codes, rounded):
    mem = np.zeros(MEMORY, np.int64)
    for n in range(counts.shape[0]):
        if n == 0:
            power_up(mem, counts[0, 0], counts[0, 1], ticks[0])
        law_step(c, k, dk, ddk, mem, counts[n, 0], counts[n, 1], ticks[n], codes[n], rounded[n])


def reference_codes(fw: FirmwareConfig, board, counts, ticks):
    """The law's D/A codes on given port readings (``counts`` (n, 2), ``ticks`` (n,); the
    first row is the power-up reading).  Returns ``(codes, rounded)``, both (n, 2)."""
    lc = law_constants(fw, board)
    counts = np.ascontiguousarray(counts, np.int64)
    ticks = np.ascontiguousarray(ticks, np.int64)
    codes = np.zeros((len(counts), 2), np.int64)
    rounded = np.zeros((len(counts), 2))
    _codes_kernel(lc.c, lc.k, lc.dk, lc.ddk, counts, ticks, codes, rounded)
    return codes, rounded


@njit(cache=True)
def _loop_kernel(c, k, dk, ddk, p, dist, counts_per_rad, dac_mid, dac_volts, period_s,
                 budget_cycles, clock_hz, substeps, delay, x, n_ticks, o_t, o_ticks, o_x, o_counts,
                 o_codes):
    mem = np.zeros(MEMORY, np.int64)
    v = np.zeros(2)
    v_new = np.zeros(2)
    rounded = np.zeros(2)
    x_prev = x.copy()
    h = period_s / substeps
    step = next_tick(delay, budget_cycles)
    tick, n = 0, 0
    while tick < n_ticks:
        t_k = tick * period_s
        for j in range(2):
            o_counts[n, j] = encoder_count(x[j], c[HOME1 + j], counts_per_rad)
        if n == 0:
            power_up(mem, o_counts[0, 0], o_counts[0, 1], tick)
        law_step(c, k, dk, ddk, mem, o_counts[n, 0], o_counts[n, 1], tick, o_codes[n], rounded)
        for j in range(2):
            v_new[j] = ideal_dac_volts(o_codes[n, j], dac_mid, dac_volts)
        o_t[n] = t_k
        o_ticks[n] = tick
        o_x[n, :] = x
        t_write = t_k + delay / clock_hz
        t_next = (tick + step) * period_s
        x_prev[:] = x
        advance(p, dist, x, v, t_k, min(t_write, t_next), h)
        advance(p, dist, x, v_new, t_write, t_next, h)
        v[:] = v_new
        n += 1
        tick += step
        if diverged(x):
            x[:] = x_prev
            return n, DIVERGED
    return n, OK


ReferenceRun = namedtuple("ReferenceRun", ["t", "ticks", "x", "counts", "codes", "status"])
ReferenceRun.__doc__ = ("The hand-written loop's samples: times, tick numbers, plant states (at "
                        "the sample), port readings, D/A codes, and loop_kernel's OK or DIVERGED.")


def reference_run(cfg=None, delay_cycles: int = 0, substeps: int | None = None) -> ReferenceRun:
    """The closed loop of ``cfg`` (a :class:`hostsim.config.Config`, default the paper's) with
    the hand-written law, the D/A write ``delay_cycles`` clocks after each sample.

    ``substeps``: RK4 steps per period (default: what :func:`hostsim.simulate.simulate`
    takes for ``cfg``).  One payload for the whole run (no ``payload_changes``).  The
    plant, its start and the run's samples are :func:`hostsim.simulate.plant_setup`'s,
    as the emulator's run sets them up.
    """
    from smc68k.hostsim.config import Config
    from smc68k.hostsim.simulate import MAX_DELAY_PERIODS, plant_setup

    cfg = Config() if cfg is None else cfg
    board, sc = cfg.board, cfg.scenario
    require(not sc.payload_changes, "payload_changes", "none (the reference loop has one plant)",
            sc.payload_changes)
    require(board.dac_offset_lsb == 0 and board.dac_gain_error == 0, "dac_offset_lsb / "
            "dac_gain_error", "0 (the reference loop's D/A is ideal)",
            (board.dac_offset_lsb, board.dac_gain_error))
    require(not cfg.drive.electrics and cfg.controller() == cfg.firmware, "drive / model",
            "the rigid plant of Eqs. 43-44 and the controller's model equal to it",
            cfg.world())
    most = MAX_DELAY_PERIODS * board.budget_cycles
    require(isinstance(delay_cycles, (int, np.integer)) and 0 <= delay_cycles <= most,
            "delay_cycles", f"an integer from 0 to {most}", delay_cycles)
    lc = law_constants(cfg.firmware, board)
    plant = plant_setup(cfg)
    (p,), _, dist = plant.world                        # one phase: no payload changes
    n_ticks = plant.n_samples
    x = plant.x0.copy()
    o_t, o_ticks, o_x = np.zeros(n_ticks), np.zeros(n_ticks, np.int64), np.zeros((n_ticks, 4))
    o_counts, o_codes = np.zeros((n_ticks, 2), np.int64), np.zeros((n_ticks, 2), np.int64)
    n, status = _loop_kernel(
        lc.c, lc.k, lc.dk, lc.ddk, p, dist, float(board.counts_per_rad),
        np.int64(board.dac_mid), float(board.dac_volts), float(board.period_s),
        np.int64(board.budget_cycles), float(board.clock_hz),
        np.int64(plant.substeps if substeps is None else substeps), np.int64(delay_cycles), x,
        np.int64(n_ticks), o_t, o_ticks, o_x, o_counts, o_codes)
    return ReferenceRun(o_t[:n], o_ticks[:n], o_x[:n], o_counts[:n], o_codes[:n], int(status))
