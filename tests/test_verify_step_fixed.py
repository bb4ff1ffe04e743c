"""verify-step for the fixed-point format: its statements (one per operation, from the
word and fraction lengths) and its table reads on the ISS, against the executor."""
import numpy as np
import pytest

from smc68k.emulator import codegen, formats
from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats.fixed.unit import FixedFormat
from smc68k.emulator.iss import toolchain
from smc68k.hostsim.config import Config, Scenario
from smc68k.tools.checks import verify_step as V

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=f"needs the ISS: {REASON}")
SAMPLES = 8


UNITS = {"16-bit": FixedFormat(16), "32-bit": FixedFormat(32),
         "mixed floor wrap": FixedFormat(rounding="floor", overflow="wrap"),
         "32-bit zero, saturate every value": FixedFormat(32, rounding="zero",
                                                          overflow="saturate"),
         "16-bit even, saturate every value": FixedFormat(16, rounding="even",
                                                          overflow="saturate"),
         "exact code": FixedFormat(code="exact")}


@needs_iss
@pytest.mark.parametrize("name", list(UNITS))
def test_every_word_length_and_mode_on_the_68000_equals_the_executor(name):
    r = V.verify(Config(scenario=Scenario(arith=UNITS[name])), samples=SAMPLES)
    assert r["ok"], r["examples"]
    assert r["real_word_mismatches"] == r["code_mismatches"] == r["op_cycle_mismatches"] == 0


@needs_iss
@pytest.mark.parametrize("wait_states", [2, 3])
def test_wait_states_are_priced_as_the_68000_runs_them(wait_states):
    """Each statement's bus cycles, per path, times the wait states (0 and 1 cannot tell a
    product from a sum of them)."""
    from dataclasses import replace
    c = Config(scenario=Scenario(arith=FixedFormat(16)))
    r = V.verify(replace(c, board=replace(c.board, wait_states=wait_states)), samples=SAMPLES)
    assert r["ok"] and r["op_cycle_mismatches"] == 0, r["examples"]


@needs_iss
def test_fixed_step_on_the_68000_equals_the_executor():
    r = V.verify(Config(scenario=Scenario(arith="fixed")), samples=SAMPLES)
    assert r["ok"] and r["samples"] == SAMPLES, r["examples"]
    assert r["real_word_mismatches"] == r["int_word_mismatches"] == r["code_mismatches"] == 0
    assert r["op_cycle_mismatches"] == 0
    assert r["cycles"]["steps_executor_equals_iss"] == SAMPLES
    assert {p["op"] for p in r["per_op"]} >= {"mul", "div", "sincos", "add", "f2i", "i2f"}


@needs_iss
def test_a_wrong_shift_is_caught_at_its_operation():
    cfg = Config(scenario=Scenario(arith="fixed", duration_s=4 * Config().board.period_s))
    from smc68k.hostsim.simulate import simulate
    trace = simulate(cfg)
    prog = trace.program
    inputs = V.inputs_from_trace(prog, trace)[:2]
    exe = V.run_executor(prog, "fixed", inputs)
    st = V.statements("fixed")
    right = st[O.MUL]
    first = int(np.flatnonzero(prog.code[:, 0] == O.MUL)[0])
    def wrong(p, k):                      # one instruction more before the result's store
        head, store = right(p, k).rsplit("; ", 1)
        return f"{head}; addq.l #1,d0; {store}" if k == first else right(p, k)
    st[O.MUL] = wrong
    r = V.compare(prog, "fixed", exe, V.run_iss(codegen.compile_step(prog, "fixed", st), inputs))
    assert not r["ok"]
    assert r["examples"][0]["where"].startswith(f"op {first} mul ")


def test_the_68000_form_refuses_what_it_cannot_compute():
    from smc68k.hostsim.simulate import program_for, ranged_program
    cfg = Config()
    unit = FixedFormat(overflow="wrap", code="exact")
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
    text_of = unit.call_statements()[O.DIV]
    k = int(np.flatnonzero(prog.code[:, 0] == O.DIV)[0])
    with pytest.raises(ConfigError, match="quotient under wrap"):
        text_of(prog, k)
    # the native code has a quotient under wrap: DIVU.W's overflow leaves the dividend
    native = FixedFormat(overflow="wrap")
    assert "divu.w" in native.call_statements()[O.DIV](prog, k)
    assert formats.get("fixed").has_68000_form
