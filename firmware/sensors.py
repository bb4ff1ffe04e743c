"""Sensor reading: encoder port counts -> joint angles and speed estimates."""
from __future__ import annotations

from smc68k.emulator.errors import positive, require

__all__ = ["joint_angles_and_speeds", "SPEED_ESTIMATES", "filter_coefficient"]

# backward: (n_k - n_(k-1)) / T; filtered: that difference through a first-order low-pass;
# ticks: the difference over the timer ticks since the last sample
SPEED_ESTIMATES = ("backward", "filtered", "ticks")


def filter_coefficient(period_s: float, tau_s: float) -> float:
    """``a = T / (τ + T)`` of the filtered estimate ``ω_k = ω_(k-1) + a (w_k − ω_(k-1))``.

    The backward-Euler discretization of the low-pass ``τ ω' + ω = w`` at period T: its
    step response reaches ``1 − (1 − a)^k`` after k samples, its DC gain is 1, and a
    ramp in speed is followed with a lag of τ (``a → 1``, the backward difference, as
    τ → 0).
    """
    return period_s / (tau_s + period_s)


def joint_angles_and_speeds(fw, board, home, speed_from_ticks=False, speed_estimate=None,
                            speed_filter_s=None):
    """Per joint (θ, θ') from the motor-shaft encoder port.

    The port is a ``board.encoder_bits``-wide counter that wraps; the difference of two
    readings taken modulo 2^bits is exact while the joint moves less than 2^(bits-1)
    counts in a sample.  A 32-bit software counter accumulates the differences.  At
    power-up the counter has counted from the home position (the trajectory's start):
    the software count starts at that reading, sign-extended from the port's width, so
    an arm started off home is seen where it is.

    The speed (``speed_estimate``, one of :data:`SPEED_ESTIMATES`; default "backward",
    or "ticks" when ``speed_from_ticks``):

    - "backward": the backward difference over one nominal period (the firmware does
      not measure overruns);
    - "filtered": the backward difference through a first-order low-pass of time
      constant ``speed_filter_s`` (:func:`filter_coefficient`; one subtraction, one
      multiplication and one addition more per joint, a REAL state each, 0 at power-up);
    - "ticks": the firmware reads the timer's tick count and divides by the ticks
      since the last sample (at least 1), so a step that overran is not taken for a
      faster motion (one conversion and one division more per sample).
    """
    estimate = speed_estimate or ("ticks" if speed_from_ticks else "backward")
    require(estimate in SPEED_ESTIMATES, "speed_estimate", f"one of {', '.join(SPEED_ESTIMATES)}",
            estimate)
    if estimate == "filtered":
        positive("speed_filter_s", speed_filter_s)
    rad_per_count = 1.0 / board.counts_per_rad
    scale = rad_per_count / board.period_s
    if estimate == "ticks":
        tick = fw.input("tick")
        last = fw.state_int(latch="tick")
        elapsed = fw.clamp(tick - last, 1, 2**31 - 1)
        fw.store(last, tick)
        scale = scale / fw.to_real(elapsed)
    bits = board.encoder_bits
    out = []
    for j in range(2):
        name = f"encoder{j + 1}"
        count = fw.input(name)
        previous = fw.state_int(latch=name)
        position = fw.state_int(latch=name, signed_bits=bits)   # counts from home at power-up
        step = fw.diff(count, previous, bits)
        fw.store(previous, count)
        total = position + step
        fw.store(position, total)
        theta = fw.to_real(total) * rad_per_count + home[j]
        omega = fw.to_real(step) * scale
        if estimate == "filtered":
            smoothed = fw.state_real(0.0)
            omega = smoothed + filter_coefficient(board.period_s, speed_filter_s) * (omega - smoothed)
            fw.store(smoothed, omega)
        out.append((theta, omega))
    return out
