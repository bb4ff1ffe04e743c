"""Quantization at the board's ports: 16-bit encoder counters, 12-bit D/A converters."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st

from smc68k.emulator.evaluate import evaluate
from smc68k.emulator.executor import machine
from smc68k.emulator.peripherals import (BoardConfig, count_difference, encoder_count, ideal_dac_volts,
                                         nearest_dac_code)
from smc68k.emulator.program import Tracer, latched
from smc68k.firmware import output, sensors

BOARD = BoardConfig()


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 0xFFFF), st.lists(st.integers(-(2**15) + 1, 2**15 - 1), min_size=1, max_size=50))
def test_wrap_safe_difference_reconstructs_motion_exactly(start, steps):
    """Any motion of fewer than 2^15 counts per sample survives the 16-bit wrap, through the firmware
    (which starts from the power-up reading, sign-extended: counts from home)."""
    fw = Tracer()
    (th1, om1), (th2, om2) = sensors.joint_angles_and_speeds(fw, BOARD, (0.0, 0.0))
    fw.probe("th1", th1)
    prog = fw.program()
    m = machine(prog, "float64")
    rf, iv = m.rw, m.iv
    iv[prog.inputs["encoder1"]] = start
    prog.power_up(iv)
    true = 0
    for d in steps:
        true += d
        iv[prog.inputs["encoder1"]] = (start + true) & 0xFFFF
        m.step()
        slot = prog.probes["th1"][1]
        assert rf[slot] == (latched(start, 16) + true) * (1.0 / BOARD.counts_per_rad)
        assert count_difference((start + true) & 0xFFFF, (start + true - d) & 0xFFFF) == d


@given(st.floats(-20.0, 20.0), st.floats(-3.0, 3.0))
def test_encoder_counts_whole_counts_modulo_2_16(theta, home):
    c = encoder_count(theta, home, BOARD.counts_per_rad)
    assert 0 <= c <= 0xFFFF
    assert c == math.floor((theta - home) * BOARD.counts_per_rad) % 65536


@settings(max_examples=500)
@given(st.floats(-30.0, 30.0), st.floats(-30.0, 30.0))
def test_dac_is_monotone_and_saturates(v1, v2):
    mid, top, fs = BOARD.dac_mid, BOARD.dac_max, BOARD.dac_volts
    c1, c2 = nearest_dac_code(v1, mid, top, fs), nearest_dac_code(v2, mid, top, fs)
    assert 0 <= c1 <= top
    if v1 <= v2:
        assert c1 <= c2
    if v1 >= fs:
        assert c1 == top
    if v1 <= -fs:
        assert c1 == 0


@settings(max_examples=500)
@given(st.floats(-10.0, 10.0 - 10.0 / 2048))
def test_dac_quantization_error_at_most_half_a_code(v):
    mid, top, fs = BOARD.dac_mid, BOARD.dac_max, BOARD.dac_volts
    c = nearest_dac_code(v, mid, top, fs)
    lsb = fs / mid
    assert abs(ideal_dac_volts(c, mid, fs) - v) <= 0.5 * lsb + 1e-12


@settings(max_examples=300, deadline=None)
@given(st.floats(-15.0, 15.0))
def test_firmware_dac_code_equals_the_reference_quantizer(v):
    fw_code = int(evaluate_code(v))
    assert fw_code == nearest_dac_code(v, BOARD.dac_mid, BOARD.dac_max, BOARD.dac_volts)


def evaluate_code(v):
    fw = Tracer()
    x = fw.state_real(v)
    code = output.dac_code(fw, x, BOARD)
    prog = fw.program()
    m = machine(prog, "float64")
    m.step()
    return m.iv[code.slot]
