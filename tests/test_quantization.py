"""What the ports' quantization does to tracking: coarse encoders and D/As, any payload."""
import numpy as np
from hypothesis import given, settings, strategies as st

from smc68k.emulator.peripherals import BoardConfig
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import simulate


@settings(max_examples=12, deadline=None)
@given(st.sampled_from([250, 500, 1000, 2000, 4000, 16000]), st.floats(0.0, 2.5),
       st.sampled_from([10, 12, 14, 16]))
def test_tracking_survives_port_quantization(counts_per_turn, payload, dac_bits):
    """Measured across these: max |e| after the transient 0.029-0.05 rad (float64)."""
    board = BoardConfig(counts_per_turn=counts_per_turn, dac_bits=dac_bits)
    tr = simulate(Config(board=board), arith="float64", payload_kg=payload)
    s = tr.summary()
    assert tr.status == "ok"
    assert max(s["max_error_rad"]) < 0.1
    codes = tr.codes
    assert codes.min() >= 0 and codes.max() <= board.dac_max


@settings(max_examples=6, deadline=None)
@given(st.sampled_from([250, 500, 2000, 16000]), st.floats(0.0, 2.5))
def test_firmware_angle_is_the_floor_count(counts_per_turn, payload):
    """The angle the firmware sees is home + whole counts / counts-per-rad, never more than a count off."""
    board = BoardConfig(counts_per_turn=counts_per_turn)
    tr = simulate(Config(board=board), arith="float64", duration_s=1.0, payload_kg=payload)
    err = tr.q - tr.theta_fw
    assert np.all(err >= -1e-12) and np.all(err < 1.0 / board.counts_per_rad + 1e-12)


@settings(max_examples=8, deadline=None)
@given(st.floats(0.0, 2.5), st.floats(-20.0, 20.0), st.floats(0.0, 30.0))
def test_number_formats_move_the_dac_codes_by_at_most_one(payload, offset, omega):
    """On the same port readings, the firmware in FFP and in ieee32 writes float64's D/A
    codes to within one code (measured on the paper's runs: 1 write of 534 differs, by 1)."""
    from smc68k.emulator.evaluate import run_steps
    from smc68k.hostsim.config import Scenario
    from smc68k.hostsim.simulate import program_for
    cfg = Config(scenario=Scenario(payload_kg=payload, disturbance=((offset, 5.0, omega),
                                                                    (0.0, 0.0, 0.0))))
    ref = simulate(cfg, arith="float64")
    readings = {"encoder1": ref.counts[:, 0], "encoder2": ref.counts[:, 1], "tick": ref.ticks}
    for arith, native in (("ffp", frozenset({"sincos"})), ("ieee32", frozenset())):
        out, cycles = run_steps(program_for(cfg.firmware, cfg.board, native), arith, readings)
        codes = np.stack([out["dac1"], out["dac2"]], axis=1)
        assert np.max(np.abs(codes - ref.codes)) <= 1, arith
        assert np.all(cycles > 0)
