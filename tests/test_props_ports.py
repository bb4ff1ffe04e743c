"""Quantization of the ports as properties: the encoder angle, the finite-difference speed, the D/A.

The firmware is the paper's own code (``firmware.sensors``, ``firmware.output``), traced
and run in float64 on port readings made by ``emulator.peripherals`` from exact motions
(``emulator.testing``); the bounds are derived below, not measured.
"""
from fractions import Fraction

import numpy as np
from hypothesis import given, strategies as st

from smc68k.emulator import peripherals
from smc68k.emulator.evaluate import evaluate
from smc68k.emulator.executor import machine
from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.program import Tracer
from smc68k.emulator.testing import boards, dac_codes, drive_volts, encoder_counts, joint_motions
from smc68k.firmware import output, sensors

# Float64 rounding of angle * counts_per_rad (a few 1e-7 counts at 3.4e8 counts/rad): the
# port's floor and the firmware's count/scale are computed in float64.
COUNT_ROUNDING = 1e-6
# The paper's board, and boards drawn over every validated range (a coarse encoder, a 1-s
# period, a 2^31-count joint turn).
ANY_BOARD = st.one_of(st.just(BoardConfig()), boards())


def firmware_sensors(board, home, readings):
    """(θ, θ') per sample (arrays n x 2) of ``firmware.sensors`` run in float64 on readings."""
    fw = Tracer()
    (th1, om1), (th2, om2) = sensors.joint_angles_and_speeds(fw, board, tuple(home))
    for name, v in (("th1", th1), ("th2", th2), ("om1", om1), ("om2", om2)):
        fw.probe(name, v)
    prog = fw.program()
    m = machine(prog, "float64")
    out = []
    for k, (c1, c2) in enumerate(readings):
        m.iv[prog.inputs["encoder1"]], m.iv[prog.inputs["encoder2"]] = c1, c2
        if k == 0:
            prog.power_up(m.iv)                 # the port counted from home until now
        m.step()
        out.append([m.rw[prog.probes[n][1]] for n in ("th1", "th2", "om1", "om2")])
    out = np.array(out)
    return out[:, :2], out[:, 2:]


def port_readings(board, motion):
    return [tuple(int(peripherals.encoder_port(th, h, board.counts_per_rad, board.encoder_bits))
                  for th, h in zip(row, motion.home)) for row in motion.theta]


@given(ANY_BOARD.flatmap(lambda b: st.tuples(st.just(b), joint_motions(b))))
def test_encoder_angle_is_floored_to_one_count(case):
    """θ − θ_fw ∈ [0, 1) count at every sample.

    The port holds ``floor((θ − home) · c) mod 2^16`` (c counts per radian, a whole count
    is reached only when the shaft passes it); the firmware unwraps the 16-bit readings
    into a 32-bit count (exact while a sample moves less than 2^15 counts) and reads
    ``home + count / c``.  So the firmware never sees the joint ahead of where it is, and
    at most one count behind, through every wrap of the port.
    """
    board, motion = case
    theta_fw, _ = firmware_sensors(board, motion.home, port_readings(board, motion))
    behind = (motion.theta - theta_fw) * board.counts_per_rad       # in counts
    assert np.all(behind >= -COUNT_ROUNDING), behind.min()
    assert np.all(behind < 1.0 + COUNT_ROUNDING), behind.max()


@given(ANY_BOARD.flatmap(lambda b: st.tuples(st.just(b), joint_motions(b, max_accel=200.0))))
def test_backward_difference_speed_error_bound(case):
    """|ω_est(t_k) − ω(t_k)| ≤ 1 / (T c) + (T / 2) · max|θ''|, for every k ≥ 1.

    The firmware's estimate is ``ω_est = (n_k − n_(k−1)) / (c T)`` with ``n_k`` the floored
    count at ``t_k``.  Write ``n_k = c θ(t_k) − f_k``, ``f_k ∈ [0, 1)``; then

        ω_est = (θ(t_k) − θ(t_(k−1))) / T − (f_k − f_(k−1)) / (c T),

    and ``|f_k − f_(k−1)| < 1``: quantization adds less than one count per period,
    ``1 / (T c)`` rad/s.  By Taylor's theorem with the integral remainder,
    ``θ(t_(k−1)) = θ(t_k) − T ω(t_k) + ∫ (t − t_(k−1)) θ''(t) dt`` over one period, so
    ``|(θ(t_k) − θ(t_(k−1))) / T − ω(t_k)| ≤ (1/T) max|θ''| T²/2 = (T/2) max|θ''|``: the
    backward difference estimates the speed half a period late.  The motions here have
    piecewise-constant acceleration, for which the second term is met with equality.
    """
    board, motion = case
    _, omega_fw = firmware_sensors(board, motion.home, port_readings(board, motion))
    T, c = board.period_s, board.counts_per_rad
    bound = 1.0 / (T * c) + 0.5 * T * motion.max_accel
    err = np.abs(omega_fw[1:] - motion.omega[1:])
    slack = 1e-9 * (bound + np.abs(motion.omega[1:]))          # float64 rounding of ω_est
    assert np.all(err <= bound + slack), (float(err.max()), bound)


@given(encoder_counts(joints=2, max_size=40))
def test_wrap_safe_difference_reads_the_motion(readings):
    """Summed, the firmware's per-sample differences (count_difference) land on the last reading
    modulo 2^16, each step read as the shortest way round (|step| < 2^15)."""
    c = np.array(readings)
    steps = np.array([[peripherals.count_difference(b, a) for a, b in zip(r0, r1)]
                      for r0, r1 in zip(c[:-1], c[1:])]).reshape(-1, 2)
    assert np.all(np.abs(steps) < 1 << 15)
    assert np.array_equal((c[0] + steps.sum(axis=0)) % (1 << 16), c[-1])
    assert np.all(((steps + c[:-1]) % (1 << 16)) == c[1:])


def firmware_code(board, volts):
    (code,), _ = evaluate(lambda fw, v: output.dac_code(fw, v, board), [volts])
    return int(code)


@given(ANY_BOARD.flatmap(lambda b: st.tuples(st.just(b), drive_volts(b))))
def test_dac_error_is_half_a_code_in_range_and_saturates_outside(case):
    """The firmware's code (``firmware.output.dac_code`` in float64) is within ½ code of
    the exact ``x = v · mid / full + mid`` when that rounds into [0, max], else the end code;
    and it is the host's reference quantizer's code (``nearest_dac_code``).

    "Within ½" up to the float64 rounding of the sum ``x + ½`` that both take the floor of
    (half an ulp of 2^(bits+1), below 1e-11 code): a voltage a hair below a half code
    (0.0024414062499999996 V on the paper's board, x = 2048.4999999999999998) rounds to
    2048.5 first and gives 2049; the exact nearest code is 2048.
    """
    board, volts = case
    code = firmware_code(board, volts)
    exact = Fraction(volts) * board.dac_mid / Fraction(board.dac_volts) + board.dac_mid
    if exact < Fraction(-1, 2):
        assert code == 0
    elif exact >= board.dac_max + Fraction(1, 2):
        assert code == board.dac_max
    else:
        sum_rounding = Fraction(2.0 ** (board.dac_bits + 1 - 53))
        assert abs(code - exact) <= Fraction(1, 2) + sum_rounding, (code, float(exact))
    assert code == peripherals.nearest_dac_code(volts, board.dac_mid, board.dac_max,
                                                board.dac_volts)


@given(ANY_BOARD.flatmap(lambda b: st.tuples(st.just(b), dac_codes(b))))
def test_every_code_is_reached_by_its_own_voltage(case):
    """The D/A's voltage for a code (``ideal_dac_volts``) brings the firmware back to that code."""
    board, code = case
    volts = peripherals.ideal_dac_volts(code, board.dac_mid, board.dac_volts)
    assert firmware_code(board, volts) == code
