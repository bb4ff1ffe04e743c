"""Sensor reading: 16-bit encoder counts -> joint angles and finite-difference speeds."""
from __future__ import annotations

__all__ = ["joint_angles_and_speeds"]


def joint_angles_and_speeds(fw, board, home, speed_from_ticks=False):
    """Per joint (θ, θ') from the motor-shaft encoder port.

    The port is a 16-bit counter that wraps; the difference of two readings
    taken modulo 2^16 is exact while the joint moves less than 2^15 counts in a
    sample.  A 32-bit software counter accumulates the differences; the speed is
    the backward difference over one nominal period (the firmware does not
    measure overruns).  At power-up the counter has counted from the home
    position (the trajectory's start): the software count starts at that
    reading, sign-extended, so an arm started off home is seen where it is.

    With ``speed_from_ticks`` the firmware reads the timer's tick count and
    divides by the ticks since the last sample (at least 1), so a step that
    overran is not taken for a faster motion (one conversion and one division
    more per sample).
    """
    rad_per_count = 1.0 / board.counts_per_rad
    scale = rad_per_count / board.period_s
    if speed_from_ticks:
        tick = fw.input("tick")
        last = fw.state_int(latch="tick")
        elapsed = fw.clamp(tick - last, 1, 2**31 - 1)
        fw.store(last, tick)
        scale = scale / fw.to_real(elapsed)
    out = []
    for j in range(2):
        name = f"encoder{j + 1}"
        count = fw.input(name)
        previous = fw.state_int(latch=name)
        position = fw.state_int(latch=name, signed_bits=16)   # counts from home at power-up
        step = fw.diff16(count, previous)
        fw.store(previous, count)
        total = position + step
        fw.store(position, total)
        theta = fw.to_real(total) * rad_per_count + home[j]
        omega = fw.to_real(step) * scale
        out.append((theta, omega))
    return out
