"""Each firmware function of the control law, traced and run in float64, against numpy.

The closed loop holds the law only to its tracking tolerance; here every function is held
to its own equation on drawn inputs, written plainly in numpy (Φ as a 2×3 matrix), so an
index or sign slip inside one function fails here even when the loop would still track.
"""
import math

import numpy as np
from hypothesis import given, settings, strategies as st

from smc68k.emulator.evaluate import evaluate
from smc68k.emulator.executor import machine
from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.program import Tracer
from smc68k.firmware import law, output, sensors

value = st.floats(-50.0, 50.0)
gain = st.floats(0.01, 20.0)
phis = st.tuples(value, value, value, value)        # Φ11, Φ12 (= Φ22), Φ13, Φ23
pairs = st.tuples(value, value)
triples = st.tuples(value, value, value)
SETTINGS = settings(max_examples=200, deadline=None)


def phi_matrix(phi):
    """Φ of Eq. 45 as a matrix: [[Φ11, Φ12, Φ13], [0, Φ12, Φ23]]."""
    p11, p12, p13, p23 = phi
    return np.array([[p11, p12, p13], [0.0, p12, p23]])


def close(got, want):
    np.testing.assert_allclose(np.asarray(got), np.asarray(want), rtol=1e-12, atol=1e-12)


@SETTINGS
@given(phis, pairs)
def test_phi_transpose_s_is_phi_transpose_times_s(phi, s):
    got, _ = evaluate(lambda fw, *a: law.phi_transpose_s(a[0:4], a[4:6]), [*phi, *s])
    close(got, phi_matrix(phi).T @ np.array(s))


@SETTINGS
@given(phis, triples, pairs, gain)
def test_control_is_eq10(phi, psi, s, sigma_d):
    """u = −Φψ − Kd s, Kd = σd I."""
    got, _ = evaluate(lambda fw, *a: law.control(a[0:4], a[4:7], a[7:9], a[9]),
                      [*phi, *psi, *s, sigma_d])
    close(got, -phi_matrix(phi) @ np.array(psi) - sigma_d * np.array(s))


@SETTINGS
@given(pairs, pairs, st.tuples(gain, gain), st.tuples(gain, gain))
def test_drive_voltage_is_eqs43_44(u, omega, h2, h3):
    """v = h3 u + h2 θ' per joint (diagonal h2, h3)."""
    got, _ = evaluate(lambda fw, *a: law.drive_voltage(a[0:2], a[2:4], h2, h3), [*u, *omega])
    close(got, np.diag(h3) @ np.array(u) + np.diag(h2) @ np.array(omega))


@SETTINGS
@given(triples, st.tuples(gain, gain, gain), st.tuples(gain, gain, gain))
def test_smooth_switching_is_eq36(varphi, beta, delta):
    """ψ_i = β̂_i φ_i / (|φ_i| + δ_i)."""
    got, _ = evaluate(lambda fw, *v: law.switching(fw, v, beta, delta, "smooth"), list(varphi))
    v, b, d = np.array(varphi), np.array(beta), np.array(delta)
    close(got, b * v / (np.abs(v) + d))


@SETTINGS
@given(st.tuples(*[st.one_of(st.just(0.0), st.just(-0.0), value)] * 3),
       st.tuples(gain, gain, gain))
def test_sign_switching_is_eq16(varphi, beta):
    """ψ_i = β̂_i sgn φ_i, sgn 0 = 0 (δ is not used)."""
    got, _ = evaluate(lambda fw, *v: law.switching(fw, v, beta, (1.0, 1.0, 1.0), "sign"),
                      list(varphi))
    assert np.array_equal(got, np.array(beta) * np.sign(varphi))


boards = st.builds(BoardConfig, dac_volts=st.floats(1.0, 20.0),
                   dac_bits=st.sampled_from([8, 10, 12, 14, 16]))


@settings(max_examples=300, deadline=None)
@given(boards, st.floats(-1.5, 1.5))
def test_dac_code_is_the_nearest_code_saturated(board, fraction):
    """code = clip(round(v · mid / full + mid), 0, max), at and beyond full scale too."""
    volts = fraction * board.dac_volts
    (code,), _ = evaluate(lambda fw, v: output.dac_code(fw, v, board), [volts])
    want = np.clip(np.floor(volts * board.dac_mid / board.dac_volts + board.dac_mid + 0.5),
                   0, board.dac_max)
    assert code == want


def sensor_run(board, home, speed_from_ticks, readings, ticks):
    """(θ, θ') per joint per sample, from the firmware's sensors on port readings."""
    fw = Tracer()
    (th1, om1), (th2, om2) = sensors.joint_angles_and_speeds(fw, board, home, speed_from_ticks)
    for name, v in (("th1", th1), ("om1", om1), ("th2", th2), ("om2", om2)):
        fw.probe(name, v)
    prog = fw.program()
    m = machine(prog, "float64")
    rf, iv = m.rw, m.iv
    out = []
    for k, ((c1, c2), tick) in enumerate(zip(readings, ticks)):
        iv[prog.inputs["encoder1"]], iv[prog.inputs["encoder2"]] = c1, c2
        if speed_from_ticks:
            iv[prog.inputs["tick"]] = tick
        if k == 0:
            prog.power_up(iv)
        m.step()
        out.append([rf[prog.probes[n][1]] for n in ("th1", "th2", "om1", "om2")])
    return np.array(out)


def sensors_reference(board, home, speed_from_ticks, readings, ticks):
    """θ = counts from home / (counts per rad) + home; θ' = Δcounts / (counts per rad · T · Δticks)."""
    c = np.array(readings, np.int64)
    start = np.where(c[0] >= 0x8000, c[0] - 0x10000, c[0])        # counts from home at power-up
    step = (np.diff(c, axis=0, prepend=c[:1]) + 0x8000) % 0x10000 - 0x8000
    theta = (start + np.cumsum(step, axis=0)) / board.counts_per_rad + np.array(home)
    elapsed = np.ones(len(c))
    if speed_from_ticks:
        t = np.array(ticks)
        elapsed = np.maximum(np.diff(t, prepend=t[0]), 1)
    omega = step / board.counts_per_rad / board.period_s / elapsed[:, None]
    return np.column_stack([theta, omega])


@settings(max_examples=100, deadline=None)
@given(st.sampled_from([500, 2000, 4096]), st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
       st.booleans(), st.tuples(st.integers(0, 0xFFFF), st.integers(0, 0xFFFF)),
       st.lists(st.tuples(st.integers(-30000, 30000), st.integers(-30000, 30000),
                          st.integers(1, 4)), min_size=1, max_size=12))
def test_sensors_are_counts_over_scale_and_backward_differences(cpt, home, from_ticks, start,
                                                                moves):
    board = BoardConfig(counts_per_turn=cpt)
    readings, ticks = [start], [0]
    for d1, d2, dt in moves:
        last = readings[-1]
        readings.append(((last[0] + d1) & 0xFFFF, (last[1] + d2) & 0xFFFF))
        ticks.append(ticks[-1] + dt)
    got = sensor_run(board, home, from_ticks, readings, ticks)
    want = sensors_reference(board, home, from_ticks, readings, ticks)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert math.isclose(got[0, 2], 0.0, abs_tol=0.0)             # no motion before the first sample
