"""The firmware step compiled to 68000 code (emulator/codegen.py) against the executor.

The code generator is checked on its own (placeholders, local labels, refusals);
on the instruction-level 68000 (skipped when it is not installed) the step must
reproduce the executor's words and codes bit for bit and its clocks exactly in
every operation (ffp), and a deliberately wrong statement must be caught.
"""
import re
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator import ops as O
from smc68k.emulator import formats
from smc68k.emulator.costs import inline
from smc68k.emulator.executor import initial_words
from smc68k.emulator import codegen
from smc68k.emulator.iss import toolchain
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import program_for, simulate
from smc68k.tools.checks import verify_step as V
from smc68k.emulator.costs.statements import INLINE

M32 = 0xFFFFFFFF
REASON_FFP = toolchain.missing(libgcc=False)
REASON_IEEE = toolchain.missing()
needs_ffp = pytest.mark.skipif(REASON_FFP is not None, reason=f"needs the ISS: {REASON_FFP}")
needs_ieee = pytest.mark.skipif(REASON_IEEE is not None, reason=f"needs the ISS: {REASON_IEEE}")


def _program(arith="ffp", **fw):
    cfg = Config()
    return program_for(FirmwareConfig(**fw), cfg.board, formats.get(arith).capabilities)


# --- code generation, no ISS needed ---------------------------------------------------------
def test_ieee32_call_statements_are_the_lb1sf68_calls():
    st = formats.get("ieee32").call_statements()
    assert set(st) == set(O.RUNTIME_OPS) - {O.SINCOS}
    for op, text in st.items():
        assert "sf_" not in text and "in_a" in text and text.endswith("in_r")
        assert "rts" not in text
    assert "jsr __addsf3" in st[O.ADD] and "addq.l #8,sp" in st[O.ADD]


@pytest.mark.parametrize("arith,fw", [("ffp", {}), ("ffp", {"trajectory_table": True}),
                                      ("ffp", {"factored": True}), ("ieee32", {})])
def test_step_source_has_every_operation_and_no_placeholder(arith, fw):
    prog = _program(arith, **fw)
    src = codegen.step_source(prog, arith, V.statements(arith))
    labels = re.findall(r"^op_(\d+):", src, re.M)
    assert [int(k) for k in labels] == list(range(prog.n_ops))
    assert not re.search(r"\bin_(a|b|c|r|s|tab)\b", src)
    assert not re.search(r"^\s*\d+:", src, re.M), "numeric local labels left"
    assert not re.search(r"(?<![\w.$])\d+[fb]\b", src), "numeric local references left"
    words = re.findall(r"^slot_r(\d+):\t\.long (0x[0-9a-f]+)", src, re.M)
    assert len(words) == len(prog.real_init)
    rw = initial_words(formats.get(arith), prog) & M32
    assert [int(w, 16) for _, w in words] == [int(x) for x in rw]
    if fw.get("trajectory_table"):
        n = sum(1 for row in prog.code if row[0] == O.RLOAD)
        assert n and len(re.findall(r"^rload_n\d+:", src, re.M)) == n


def test_local_labels_stay_inside_their_statement():
    out = codegen._localize(["1: moveq #0,d0", "bra.s 1b", "beq.s 1f", "1: nop", "bra 2f",
                             "2:"], 7)
    assert out == [".Lop7_1_0:", "moveq #0,d0", "bra.s .Lop7_1_0", "beq.s .Lop7_1_1",
                   ".Lop7_1_1:", "nop", "bra .Lop7_2_2", ".Lop7_2_2:"]
    with pytest.raises(ValueError, match="local label 3f"):
        codegen._localize(["bra 3f"], 0)


def test_float64_and_native_sincos_ieee32_are_refused():
    prog = _program("ffp")
    with pytest.raises(ValueError, match="float64"):
        V.statements("float64")
    with pytest.raises(ValueError, match="float64"):
        codegen.step_source(prog, "float64", V.statements("ffp"))
    with pytest.raises(ValueError, match="sincos"):
        codegen.step_source(prog, "ieee32", V.statements("ieee32"))    # traced with SINCOS


def test_inline_path_names_the_calibration_paths():
    """The paths chosen for calibrate's own example operands are the ones it measured."""
    signed = lambda x: x - (1 << 32) if x & 0x80000000 else x  # noqa: E731
    clocks = {e["opcode"]: {p["path"] for p in e["paths"]}
              for e in inline.load_json()["ops"].values()}
    for op, (_, paths) in INLINE.items():
        for label, a, b, c in paths:
            assert inline.path_label(op, signed(a), signed(b), signed(c)) == label
            assert label in clocks[op]


def test_missing_iss_exits_2_with_the_reason(monkeypatch, capsys):
    monkeypatch.setattr(toolchain, "missing", lambda **kw: "machine68k is not installed (x)")
    from smc68k.tools.cli.entry import main
    assert main(["verify-step", "--samples", "2"]) == 2
    assert "machine68k is not installed" in capsys.readouterr().err
    assert main(["verify-step", "--arith", "float64"]) == 2
    assert "a format with a 68000 form" in capsys.readouterr().err


# --- on the instruction-level 68000 ---------------------------------------------------------
@pytest.fixture(scope="module")
def ffp_run():
    cfg = Config(scenario=Scenario(duration_s=10 * Config().board.period_s))
    trace = simulate(cfg)
    prog = trace.program
    inputs = V.inputs_from_trace(prog, trace)
    return "ffp", trace, prog, inputs, V.run_executor(prog, "ffp", inputs)


@needs_ffp
def test_ffp_step_on_the_68000_equals_the_executor(ffp_run):
    ar, trace, prog, inputs, exe = ffp_run
    compiled = codegen.compile_step(prog, "ffp", V.statements("ffp"))
    iss = V.run_iss(compiled, inputs)
    r = V.compare(prog, ar, exe, iss, trace=trace)
    assert r["samples"] == 10 and r["ok"], r["examples"]
    assert r["code_mismatches"] == r["real_word_mismatches"] == r["int_word_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0 and r["executor_rerun_mismatches"] == 0
    np.testing.assert_array_equal(iss["op_cycles"], exe["op_cycles"])   # every operation
    np.testing.assert_array_equal(exe["total"], iss["body"])
    np.testing.assert_array_equal(iss["step"] - iss["body"], 16)     # the final RTS
    assert r["cycles"]["musashi_total"] != r["cycles"]["iss_step_with_rts_total"]
    np.testing.assert_array_equal(iss["int"][:, [prog.outputs["dac1"], prog.outputs["dac2"]]],
                                  trace.codes & M32)


@needs_ffp
def test_a_wrong_statement_is_caught_at_its_operation(ffp_run):
    ar, trace, prog, inputs, exe = ffp_run
    st = V.statements("ffp")
    st[O.ADD] = st[O.ADD].replace("ffp_add", "ffp_sub")
    exe2 = {k: (v[:2] if isinstance(v, np.ndarray) else v) for k, v in exe.items()}
    r = V.compare(prog, ar, exe2, V.run_iss(codegen.compile_step(prog, "ffp", st), inputs[:2]))
    assert not r["ok"] and r["real_word_mismatches"] > 0
    first_add = int(np.flatnonzero(prog.code[:, 0] == O.ADD)[0])
    assert r["examples"][0]["where"].startswith(f"op {first_add} add ")


@needs_ffp
def test_a_slower_statement_is_caught_in_the_clocks(ffp_run):
    ar, trace, prog, inputs, exe = ffp_run
    st = V.statements("ffp")
    st[O.IMOV] = st[O.IMOV] + "; nop"
    exe2 = {k: (v[:2] if isinstance(v, np.ndarray) else v) for k, v in exe.items()}
    r = V.compare(prog, ar, exe2, V.run_iss(codegen.compile_step(prog, "ffp", st), inputs[:2]))
    n_imov = int((prog.code[:, 0] == O.IMOV).sum())
    assert r["real_word_mismatches"] == r["int_word_mismatches"] == 0
    assert r["inline_op_cycle_mismatches"] == 2 * n_imov and r["runtime_op_cycle_mismatches"] == 0
    assert not r["ok"]


@needs_ieee
def test_ieee32_step_on_the_68000():
    cfg = Config(scenario=Scenario(arith="ieee32"))
    r = V.verify(cfg, samples=5)
    assert r["samples"] == 5
    assert r["code_mismatches"] == r["real_word_mismatches"] == r["int_word_mismatches"] == 0
    assert r["executor_rerun_mismatches"] == 0 and r["inline_op_cycle_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0      # the routines replayed
    assert r["cycles"]["executor_rel_error_max"] == 0
    assert r["cycles"]["wcet_bounds_every_step"] and r["ok"]
    assert r["cycles"]["musashi_over_exact"] < 1.0


@needs_ffp
def test_report_renders(ffp_run):
    cfg = replace(Config(), scenario=Scenario(duration_s=1.0))
    r = V.verify(cfg, samples=3)
    text = V.report(r).render("text")
    assert "3 samples" in text and "OK" in text
    assert V.report(r).render("json").startswith("{")


@pytest.mark.parametrize("wait_states", [2, 3])
@pytest.mark.parametrize("arith", [pytest.param("ffp", marks=needs_ffp),
                                   pytest.param("ieee32", marks=needs_ieee)])
def test_wait_states_are_priced_as_the_68000_runs_them(arith, wait_states):
    """Every operation's clocks at 2 and 3 wait states, the statements' bus cycles and the
    routines' alike: at 0 and 1 a sum of bus cycles added once cannot be told from their
    product with the wait states."""
    c = Config(scenario=Scenario(arith=arith))
    r = V.verify(replace(c, board=replace(c.board, wait_states=wait_states)), samples=8)
    assert r["op_cycle_mismatches"] == r["inline_op_cycle_mismatches"] == 0, r["examples"]
    assert r["ok"]
