"""Code profiles (emulator/costs/profiles.py): gcc as before, pascal priced, compiled and run.

- ``gcc`` (the default) leaves every cost a program gets as it was: the gcc tables, no
  frame column, no procedure clocks;
- ``pascal`` costs more than gcc in every runtime call and in every format's step;
  its range checks add clocks on the ROM table lookups (RLOAD) and nowhere else;
- ``verify-step --code pascal`` compiles the step in that profile and runs it on the
  instruction-level 68000: 0 word and 0 clock mismatches (skipped without the ISS);
- ``listing --asm`` shows the texts; a bad ``--code`` is one line and exit status 2.
"""
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator import formats
from smc68k.emulator import ops as O
from smc68k.emulator.costs import inline, profiles
from smc68k.emulator.executor import machine
from smc68k.emulator.formats.ffp import costs as ffp_costs
from smc68k.emulator.formats.ieee32 import costs as ieee32_costs
from smc68k.emulator.iss import toolchain
from smc68k.emulator.program import C_BLOCK, C_OP
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import ranged_program
from smc68k.hostsim.simulate import program_for
from smc68k.tools.cli.entry import main

PASCAL = profiles.get("pascal", True)
UNCHECKED = profiles.get("pascal", False)
REASON = toolchain.missing()
needs_iss = pytest.mark.skipif(REASON is not None, reason=f"needs the ISS: {REASON}")


def _program(arith="ffp", profile=None, **firmware):
    unit = formats.get(arith)
    cfg = Config() if not firmware else replace(Config(), firmware=FirmwareConfig(**firmware))
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
    return unit, (prog if profile is None else profiles.attach(prog, profile))


def test_the_default_is_gcc_and_leaves_a_program_as_it_was():
    assert Scenario().code_profile == profiles.get() == profiles.get("gcc")
    unit, prog = _program()
    assert prog.code_profile == "gcc" and profiles.attach(prog, profiles.get()) is prog
    m = machine(prog, unit)
    assert m.code.shape == prog.code.shape and np.array_equal(m.code, prog.code)
    assert np.array_equal(m.inline_cost, inline.load_paths(str(inline.INLINE_PATH)))
    assert np.array_equal(m.table[:-1], ffp_costs.load_table(str(ffp_costs.TABLE_PATH)))
    assert m.table[-1] == 0                          # the board's wait states
    assert not profiles.frame_cycles(prog).any()
    # the static worst case from the gcc tables, put together here
    want = inline.worst_paths(prog.code, inline.load_paths(str(inline.INLINE_PATH)))
    runtime = O.IS_RUNTIME[prog.code[:, C_OP]]
    want[runtime] = [unit.wcet(m.table, int(op)) for op in prog.code[runtime, C_OP]]
    assert np.array_equal(unit.op_wcet(prog), want)


def test_pascal_costs_more_than_gcc_in_every_call_and_every_step():
    gcc_ffp, pas_ffp = ffp_costs.load_table(), ffp_costs.load_table(profile=PASCAL)
    for op in ffp_costs.CALLS:
        assert pas_ffp[op] > gcc_ffp[op], O.NAMES[op]
    gcc_ie, pas_ie = ieee32_costs.load_table(), ieee32_costs.load_table(profile=PASCAL)
    meta, W = ieee32_costs.meta, ieee32_costs.WRAPPER
    for op in (O.ADD, O.SUB, O.MUL, O.DIV, O.CMP, O.I2F, O.F2I):
        assert meta(pas_ie, op, W) > meta(gcc_ie, op, W)
        assert (meta(pas_ie, op, ieee32_costs.WCET) - meta(gcc_ie, op, ieee32_costs.WCET)
                == meta(pas_ie, op, W) - meta(gcc_ie, op, W))
    for arith in ("ffp", "ieee32", "fixed"):
        unit, gcc = _program(arith)
        _, pas = _program(arith, PASCAL)
        assert unit.op_wcet(pas).sum() > unit.op_wcet(gcc).sum(), arith


def test_a_host_format_costs_nothing_in_any_profile():
    unit, prog = _program("float64", PASCAL)
    m = machine(prog, unit)
    assert m.code.shape == prog.code.shape and not unit.op_wcet(prog).any()
    assert m.step() == 0


def test_every_block_is_one_procedure_and_the_frame_clocks_sit_on_its_ends():
    unit, prog = _program("ffp", PASCAL)
    procs = profiles.procedures(prog)
    names = [n for n, _, _ in procs]
    assert len(names) == len(set(names)) and "runtime" not in names
    assert procs[0][1] == 0 and procs[-1][2] == prog.n_ops - 1
    assert all(a[2] + 1 == b[1] for a, b in zip(procs, procs[1:]))      # contiguous
    frame = inline.load_json(profile=PASCAL)["frame"]
    got = profiles.frame_cycles(prog)
    assert got.sum() == (len(procs) * (frame["proc_entry"]["cycles"] + frame["proc_exit"]["cycles"])
                         + frame["step_entry"]["cycles"] + frame["step_exit"]["cycles"])
    ends = {k for _, k0, k1 in procs for k in (k0, k1)}
    assert all((got[k] > 0) == (k in ends) for k in range(prog.n_ops))
    m = machine(prog, unit)
    assert np.array_equal(m.code[:, profiles.C_FRAME], got)


def test_range_checks_cost_only_where_a_table_is_indexed():
    unit, checked = _program("ffp", PASCAL, trajectory_table=True)
    _, unchecked = _program("ffp", UNCHECKED, trajectory_table=True)
    rload = checked.code[:, C_OP] == O.RLOAD
    assert rload.any()
    diff = unit.op_wcet(checked) - unit.op_wcet(unchecked)
    assert (diff[~rload] == 0).all() and (diff[rload] > 0).all()
    assert len(set(diff[rload].tolist())) == 1          # one CHK, the same in every lookup
    assert "chk #" in PASCAL.sequence(O.RLOAD) and "chk" not in UNCHECKED.sequence(O.RLOAD)
    # a program without a table: the checks change nothing
    _, plain = _program("ffp", PASCAL)
    _, plain_off = _program("ffp", UNCHECKED)
    assert np.array_equal(unit.op_wcet(plain), unit.op_wcet(plain_off))


@needs_iss
@pytest.mark.parametrize("firmware", [{}, {"trajectory_table": True, "factored": True}],
                         ids=["as-written", "table"])
def test_verify_step_pascal_has_no_mismatch(firmware):
    from smc68k.tools.checks import verify_step as V
    cfg = replace(Config(), scenario=Scenario(code="pascal"),
                  firmware=FirmwareConfig(**firmware))
    r = V.verify(V._long_enough(cfg, 4), samples=4)
    assert r["profile"] == "pascal" and r["ok"], r["examples"]
    assert r["real_word_mismatches"] == r["int_word_mismatches"] == r["code_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0
    assert r["cycles"]["steps_executor_equals_iss"] == 4


@needs_iss
def test_a_wrong_pascal_entry_clock_is_caught():
    """The frame clocks the executor charges are the ISS's: one clock off is a mismatch."""
    from smc68k.tools.checks import verify_step as V
    cfg = replace(Config(), scenario=Scenario(code="pascal", duration_s=0.03))
    from smc68k.hostsim.simulate import simulate
    trace = simulate(cfg)
    prog = trace.program
    inputs = V.inputs_from_trace(prog, trace)[:1]
    from smc68k.emulator import codegen
    compiled = codegen.compile_step(prog, "ffp", V.statements("ffp", PASCAL), profile=PASCAL)
    iss = V.run_iss(compiled, inputs)
    exe = V.run_executor(prog, "ffp", inputs)
    assert np.array_equal(exe["op_cycles"], iss["op_cycles"])
    exe["op_cycles"][0, 0] += 1
    assert V.compare(prog, "ffp", exe, iss)["op_cycle_mismatches"] == 1


def test_listing_asm_shows_the_texts_of_the_profile(capsys):
    assert main(["listing", "--asm", "--code", "pascal", "--duration", "0.6"]) == 0
    out = capsys.readouterr().out
    assert "code profile pascal, range checks on" in out
    for text in ("link a6,#0", "movem.l d0-d1/a0,-(sp)", "jsr pas_ffp_mul", "addq.l #8,sp",
                 "(a5),-(sp)", "unlk a6"):
        assert text in out, text
    assert main(["listing", "--asm", "--duration", "0.6"]) == 0
    out = capsys.readouterr().out
    assert "jsr ffp_mul" in out and "(a5)" not in out and "link a6" not in out


def test_budget_states_its_profile(capsys):
    import json
    assert main(["budget", "--code", "pascal", "--range-checks", "off", "--duration", "0.6",
                 "--format", "json"]) in (0, 1)
    data = json.loads(capsys.readouterr().out)
    assert data["code_profile"] == "pascal" and data["range_checks"] is False


@pytest.mark.parametrize("argv", [["budget", "--code", "cobol"],
                                  ["budget", "--range-checks", "on"],
                                  ["listing", "--code", "pascal", "--range-checks", "sometimes"],
                                  ["calibrate", "--code", "cobol"]])
def test_a_bad_code_option_is_one_line_and_exit_2(argv, capsys):
    assert main(argv) == 2
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and "error:" in lines[0] and "--" in lines[0], cap.err


def test_the_trace_carries_its_profile(tmp_path):
    from smc68k.hostsim.simulate import simulate
    from smc68k.hostsim.trace import Trace
    t = simulate(replace(Config(), scenario=Scenario(code="pascal", range_checks="off",
                                                     duration_s=0.06)))
    assert t.meta["profile"] == "pascal-unchecked" and t.program.code_profile == "pascal-unchecked"
    t.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert back.program.code_profile == "pascal-unchecked"
    unit = formats.get("ffp")
    assert np.array_equal(unit.op_wcet(back.program), unit.op_wcet(t.program))


@needs_iss
@pytest.mark.parametrize("profile", [PASCAL, UNCHECKED], ids=["checked", "unchecked"])
def test_the_pascal_inline_table_is_what_calibrate_measures(profile):
    from smc68k.emulator.calibration.inline import table as calibrate_inline
    fresh = calibrate_inline(log=lambda *_: None, profile=profile)
    stored = inline.load_json(profile=profile)
    assert fresh["ops"] == stored["ops"] and fresh["frame"] == stored["frame"]


@needs_iss
def test_the_pascal_call_tables_are_what_calibrate_measures():
    from smc68k.emulator.calibration.ffp import calls_table as calibrate_ffp_calls
    from smc68k.emulator.calibration.ieee32 import calls_table as calibrate_ieee32_calls
    assert calibrate_ffp_calls(log=lambda *_: None, profile=PASCAL)["ops"] == \
        ffp_costs.load_json(profile=PASCAL)["ops"]
    if toolchain.missing(libgcc=True) is None:
        assert calibrate_ieee32_calls(log=lambda *_: None, profile=PASCAL)["ops"] == \
            ieee32_costs.load_json(profile=PASCAL)["ops"]


@needs_iss
@pytest.mark.parametrize("arith,code,firmware", [
    ("ffp", "pascal", {}), ("ffp", "pascal", {"trajectory_table": True, "factored": True}),
    ("ffp", "gcc", {}), ("fixed", "gcc", {})], ids=["ffp-pascal", "ffp-pascal-table",
                                                    "ffp-gcc", "fixed-gcc"])
def test_verify_step_at_one_wait_state_has_no_mismatch(arith, code, firmware):
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.tools.checks import verify_step as V
    cfg = replace(Config(), scenario=Scenario(arith=arith, code=code),
                  firmware=FirmwareConfig(**firmware), board=BoardConfig(wait_states=1))
    r = V.verify(V._long_enough(cfg, 3), samples=3)
    assert r["wait_states"] == 1 and r["ok"], r["examples"]
    assert r["real_word_mismatches"] == r["int_word_mismatches"] == r["code_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0 and r["executor_rerun_mismatches"] == 0


@needs_iss
def test_the_bus_counts_are_what_the_iss_measures():
    from smc68k.emulator.costs import bus_counts
    from smc68k.tools.calibration import bus_counts as tool
    fresh = tool.measure()
    stored = bus_counts.load()
    for key in ("inline", "ffp_calls", "overheads", "profiles", "fixed_forms"):
        assert fresh[key] == stored[key], key


def test_pascal_wait_states_price_the_frames_too():
    from smc68k.emulator import overheads
    unit, prog = _program("ffp", PASCAL)
    from smc68k.emulator.costs import bus_counts
    zero, one = overheads.op_wcet(unit, prog, 0), overheads.op_wcet(unit, prog, 1)
    assert (one > zero).all()                   # every operation has bus cycles
    # an inline operation: its slowest path's clocks and bus cycles, plus its frame's
    rows = ~O.IS_RUNTIME[prog.code[:, C_OP]]
    paths = unit.inline_cost(prog)
    priced = np.where(paths >= 0, paths + bus_counts.inline_bus(PASCAL), paths)
    frame = (profiles.frame_cycles(prog)
             + profiles.frame_cycles(prog, PASCAL, bus_counts.frame_bus(PASCAL)))
    assert np.array_equal(one[rows], (inline.worst_paths(prog.code, priced) + frame)[rows])
    assert frame[rows].any()


@needs_iss
@pytest.mark.skipif(toolchain.missing(libgcc=True) is not None, reason="needs libgcc's lb1sf68")
@pytest.mark.parametrize("code", ["gcc", "pascal"])
def test_verify_step_ieee32_at_one_wait_state_is_exact(code):
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.tools.checks import verify_step as V
    cfg = replace(Config(), scenario=Scenario(arith="ieee32", code=code),
                  board=BoardConfig(wait_states=1))
    r = V.verify(V._long_enough(cfg, 2), samples=2)
    assert r["ok"] and r["real_word_mismatches"] == r["int_word_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0
    assert r["cycles"]["executor_rel_error_max"] == 0


@needs_iss
@pytest.mark.skipif(toolchain.missing(libgcc=True) is not None, reason="needs libgcc's lb1sf68")
def test_the_ieee32_bus_counts_hold_on_fresh_operands():
    """Each routine's bus cycles on the ISS (clocks at 1 wait state less at 0) are the
    replay's, on operands the calibration did not see."""
    import json

    from smc68k.emulator.calibration import measure as cal, sampling
    from smc68k.emulator.iss import target
    doc = json.loads(ieee32_costs.BUS_PATH.read_text())["ops"]
    table = ieee32_costs.load_table()
    b0, b1 = cal.Bench(), cal.Bench()
    b1.board = target.Board(b1.image, wait_states=1)
    for name in ("add", "mul", "div", "i2f"):
        op = O.BY_NAME[name]
        a, b = sampling.operands(op, 40, seed=987)
        bus = b1.run(op, a, b).routine - b0.run(op, a, b).routine
        replayed = np.array([sum(ieee32_costs.routine(table, op, int(x), int(y))[2:])
                             for x, y in zip(a, b)])
        assert np.array_equal(replayed, bus), name
        assert doc[name]["model_max_error"] == 0
