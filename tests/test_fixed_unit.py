"""The fixed-point format unit: scaling from range logs, the closed loop, overflows by value, costs.

Figures measured on the paper's experiment (4 s, the default proposal: 16-bit words
but for the sensor readings, margin 2 bits, nearest, saturate where the margin does not
rule overflow out): 0 overflows with and without the load; tracking RMS after the
transient within 0.02 rad of float64's run with the same computation delay
(``delay_of``: the step takes about 21,000 clocks, 2.6 ms); static worst case about a
fifth of FFP's (0.21).  On the same port readings 32-bit native words give D/A codes
within 5 codes of float64's (the exact code within 1); 16-bit words differ by up to a
few hundred codes in a few samples, where the smoothed switching law turns a small
difference in s into a large one in u.
"""
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator import formats
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats.fixed.scaling import Scaling, propose
from smc68k.emulator.formats.fixed.unit import FixedFormat
from smc68k.hostsim import scaling as hs
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import program_for, simulate

DURATION = 4.0
# max |D/A code difference| to float64 on the same readings, per code (5 and 1 measured)
DAC_CODES = {"native": 8, "exact": 1}
WCET_SHARE = 0.3       # fixed static worst case over FFP's (0.21 measured)
RMS_MARGIN_RAD = 0.02  # fixed's tracking RMS minus float64's, per joint


def _cfg(kg):
    c = Config()
    return replace(c, scenario=replace(c.scenario, duration_s=DURATION, payload_kg=kg))


@pytest.fixture(scope="module")
def proposal():
    return hs.propose_scaling(_cfg(2.0), FixedFormat())


def _rms(tr):
    keep = tr.t >= tr.meta["transient_s"]
    return np.sqrt(np.mean(tr.error[keep] ** 2, axis=0))


@pytest.mark.parametrize("kg", [2.0, 0.0])
def test_closed_loop_no_overflow_and_tracking_near_float64(proposal, kg):
    sc = proposal[0]
    unit = FixedFormat(scaling=sc)
    tr = simulate(_cfg(kg), arith=unit)
    ref = simulate(_cfg(kg), arith="float64", delay_of=unit)      # the same delay
    assert tr.status == "ok"
    assert int(tr.op_flags.sum()) == 0
    assert np.all(_rms(tr) <= _rms(ref) + RMS_MARGIN_RAD), (_rms(tr), _rms(ref))


def test_default_unit_takes_the_scaling_from_range_logs():
    tr = simulate(_cfg(2.0), arith="fixed")
    assert tr.meta["arith"] == "fixed" and int(tr.op_flags.sum()) == 0


@pytest.mark.parametrize("code", ["native", "exact"])
@pytest.mark.parametrize("kg", [2.0, 0.0])
def test_dac_codes_on_the_same_readings(kg, code):
    unit = FixedFormat(32, code=code)
    sc, program, _, traces = hs.propose_scaling(_cfg(2.0), unit)
    ref = traces[hs.DEFAULT_PAYLOADS.index(kg)]
    inputs = {"encoder1": ref.counts[:, 0], "encoder2": ref.counts[:, 1], "tick": ref.ticks}
    inputs = {k: v for k, v in inputs.items() if k in program.inputs}
    err, c64, cfx, m = hs.open_loop_errors(program, unit.with_scaling(sc), inputs)
    for name in program.outputs:
        assert np.abs(cfx[name] - c64[name]).max() <= DAC_CODES[code]
    assert int(m.acc.op_flags.sum()) == 0


def test_the_proposal_gives_the_sensor_readings_32_bits(proposal):
    sc, program = proposal[0], proposal[1]
    names = {program.slot_name("real", s) for s, w in enumerate(sc.words) if w == 32}
    assert {"theta1", "theta2"} <= names
    assert sc.words.count(16) > 0.9 * len(sc.words)
    assert all(sc.why)


def test_too_fine_a_scaling_names_the_overflowing_values(proposal):
    sc, program, _, _ = proposal
    from smc68k.emulator import ops as O
    trig = {int(v) for row in program.code if row[0] == O.SINCOS for v in (row[1], row[4])}
    fine = Scaling(sc.words, tuple(f + (0 if program.real_is_const[s] or s in trig else 4)
                                   for s, f in enumerate(sc.frac)), sc.fingerprint)
    tr = simulate(_cfg(2.0), arith=FixedFormat(scaling=fine))
    per_op = tr.op_flags[:, 0]
    assert per_op.sum() > 0
    names = {program.slot_name("real", int(program.code[k, 1])) for k in np.nonzero(per_op)[0]}
    assert names & {"u1", "u2", "theta1", "theta2", "v1", "v2"}, names


def test_no_scaling_is_a_config_error():
    c = Config()
    prog = program_for(c.firmware, c.board, formats.get("fixed").capabilities)
    with pytest.raises(ConfigError, match="smc68k scale"):
        FixedFormat().prepare(prog)


def test_scaling_of_another_program_is_refused(proposal):
    sc = proposal[0]
    other = Scaling(sc.words, sc.frac, "0" * 16)
    with pytest.raises(ConfigError, match="fingerprint"):
        FixedFormat(scaling=other).prepare(proposal[1])


def test_words_round_trip_per_slot(proposal):
    sc, program, max_abs, _ = proposal
    unit = FixedFormat(scaling=sc)
    t = unit.prepare(program)
    slots = np.arange(len(program.real_init))
    x = np.where(program.real_is_const, program.real_init, 0.5 * max_abs)
    back = unit.decode_slots(t, slots, unit.encode_slots(t, slots, x))
    lsb = 2.0 ** -np.asarray(sc.frac, float)
    assert np.all(np.abs(back - x) <= lsb / 2)


def test_copies_share_a_format(proposal):
    from smc68k.emulator import ops as O
    sc, program = proposal[0], proposal[1]
    for op, d, a, b, c in program.code[:, :5]:
        if op == O.RMOV:
            assert sc.frac[d] == sc.frac[a]
        if op == O.RSEL:
            for s in (b, c):
                if not (program.real_is_const[s] and program.real_init[s] == 0.0):
                    assert sc.frac[d] == sc.frac[s]


def test_static_worst_case_below_ffp(proposal):
    sc, program = proposal[0], proposal[1]
    fixed = FixedFormat(scaling=sc).op_wcet(program).sum()
    ffp = formats.get("ffp").op_wcet(program).sum()
    assert fixed < WCET_SHARE * ffp, (fixed, ffp)


def test_propose_rejects_bad_margins(proposal):
    program, max_abs = proposal[1], proposal[2]
    with pytest.raises(ConfigError, match="margin_bits"):
        propose(program, max_abs, 16, 15)
    with pytest.raises(ConfigError, match="word_bits"):
        FixedFormat(word_bits=24)


def test_a_scaling_file_carries_every_value_and_old_files_load(proposal, tmp_path):
    import json
    sc = proposal[0]
    doc = sc.to_json()
    assert len(doc["words"]) == len(doc["frac"]) == len(doc["why"]) == len(doc["saturates"])
    assert Scaling.from_json(json.loads(json.dumps(doc))) == sc
    old = {"word_bits": 32, "frac": list(sc.frac), "fingerprint": sc.fingerprint}
    assert Scaling.from_json(old).words == (32,) * len(sc.frac)
    bad = dict(doc, words=[24] * len(sc.frac))
    with pytest.raises(ConfigError, match="words"):
        Scaling.from_json(bad)


def test_the_variants_are_units_of_their_word_length():
    assert formats.get("fixed16").word_bits == 16 and formats.get("fixed32").word_bits == 32
    assert formats.get("fixed16") is formats.get("fixed16")
    assert formats.variant_names() == {"fixed16": "fixed", "fixed32": "fixed"}
    with pytest.raises(ConfigError, match="fixed16"):
        formats.get("fixed24")


def test_scale_refuses_a_scaling_file(capsys):
    from smc68k.tools.cli.entry import main
    assert main(["scale", "--scaling", "x.json", "--duration", "0.1"]) == 2
    assert "--scaling" in capsys.readouterr().err
