"""A number format defined here, and only here, runs the paper's closed loop and the budget.

The acceptance test of the plug-in units: ``Toy`` is float64 rounded to ``MANTISSA``
bits after every operation, with a made-up cost of ``COST`` clocks per runtime call,
registered through the public interface (emulator.formats.register).  No file of the
package knows it.  Also: the opcode table, the registry's refusals, exception
events, and a program that needs an opcode the format lacks refused before it runs.
"""
import math

import numpy as np
import pytest
from numba import njit

from smc68k.emulator import formats
from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.evaluate import evaluate, run_steps
from smc68k.emulator.formats.unit import DIVZERO, OVERFLOW, NumberFormat
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import program_for, simulate
from smc68k.tools.reports.budget import budget_report

MANTISSA = 16          # bits kept of the significand
COST = 100             # clocks per runtime call, made up
LARGEST = 2.0 ** 20    # beyond it: saturated, an overflow event


@njit(cache=True)
def _round(x):
    if x == 0.0 or not math.isfinite(x):
        return x
    m, e = math.frexp(x)
    return math.ldexp(math.floor(m * 2.0 ** MANTISSA + 0.5) / 2.0 ** MANTISSA, e)


@njit(cache=True)
def toy_real_op(table, k, op, x, y, n):
    z = np.int64(0)
    cost = np.int64(table[0])
    if op == O.CMP:
        c = -1 if x < y else (1 if x > y else 0)
        return 0.0, np.int64(c), 0.0, cost, z
    if op == O.F2I:
        return 0.0, np.int64(math.trunc(x)), 0.0, cost, z
    if op == O.I2F:
        r = float(n)
    elif op == O.ADD:
        r = x + y
    elif op == O.SUB:
        r = x - y
    elif op == O.MUL:
        r = x * y
    elif op == O.DIV:
        if y == 0.0:
            return math.copysign(LARGEST, x), z, 0.0, cost, np.int64(DIVZERO)
        r = x / y
    elif op == O.NEG:
        r = -x
    else:
        r = abs(x)
    r = _round(r)
    if abs(r) > LARGEST:
        return math.copysign(LARGEST, r), z, 0.0, cost, np.int64(OVERFLOW)
    return r, z, 0.0, cost, z


@njit(cache=True)
def toy_value(w):
    return w


class Toy(NumberFormat):
    name = "toy16"
    description = "float64 rounded to 16 significand bits, 100 clocks per call (a test's own)"
    word_dtype = np.float64
    word_bits = 64
    opcodes = frozenset(O.RUNTIME_OPS) - {O.SINCOS}      # no runtime sine: firmware builds it
    exceptions = ("overflow", "divzero")
    real_op = toy_real_op
    value = toy_value

    def encode(self, x):
        return np.array([_round(v) for v in np.atleast_1d(np.asarray(x, float))]).reshape(
            np.shape(x))

    def decode(self, w):
        return np.asarray(w, dtype=np.float64)

    def prepare(self, program=None):
        return np.array([float(COST)])

    def wcet(self, table, op):
        return int(table[0])


@pytest.fixture(scope="module")
def toy():
    unit = formats.register(Toy(), replace=True)
    yield unit
    formats.unregister(unit.name)          # the other tests see the built-in formats only


def test_the_toy_runs_the_papers_closed_loop_and_its_budget(toy):
    cfg = Config(scenario=Scenario(arith="toy16"))
    trace = simulate(cfg)
    ref = simulate(Config(scenario=Scenario(arith="float64")))
    assert trace.status == "ok" and trace.steps == ref.steps == 267
    s, r = trace.summary(), ref.summary()
    assert s["arith"] == "toy16" and s["exceptions"]["overflow"] == 0
    # 16 bits of significand track nearly as float64 does (but not bit for bit)
    assert max(s["max_error_rad"]) < 1.5 * max(r["max_error_rad"])
    assert not np.array_equal(trace.codes, ref.codes)
    # every step costs COST per runtime call plus the measured inline code
    prog = trace.program
    runtime = O.IS_RUNTIME[prog.code[:, 0]]
    assert (trace.op_cycles.min[runtime] == COST).all() and (trace.op_cycles.max[runtime] == COST).all()
    assert "sincos" not in prog.capabilities and O.SINCOS not in set(prog.code[:, 0])
    b = budget_report(cfg, trace=trace).data
    # inline code at its slowest path; IDIFF at the one path of its port width (16 bits)
    paths = toy.inline_cost()
    inline = sum(paths[op, c - 8] if op == O.IDIFF else paths[op].max()
                 for op, c in prog.code[~runtime][:, [0, 4]])
    assert b["wcet_cycles"] == COST * int(runtime.sum()) + int(inline)
    assert b["observed"]["max"] <= b["wcet_cycles"]


def test_the_toys_exception_events_are_counted_per_operation(toy):
    out, _ = evaluate(lambda fw, a, b: (a / b, a * a * a * a), [3.0, 0.0], "toy16")
    assert out[0] == LARGEST
    from smc68k.emulator.evaluate import trace as trace_fn
    from smc68k.emulator.executor import machine
    prog, args, _ = trace_fn(lambda fw, a, b: (a / b, a * a * a * a), 2)
    m = machine(prog, "toy16")
    m.rw[args] = [3.0, 0.0]
    m.step()
    assert m.exceptions() == {"overflow": 0, "underflow": 0, "invalid": 0, "divzero": 1}
    m.rw[args] = [100.0, 1.0]          # 100^3 = 1e6 < 2^20 < 1e8 = 100^4: the last multiply
    m.step()
    assert m.exceptions()["overflow"] == 1
    div = int(np.flatnonzero(prog.code[:, 0] == O.DIV)[0])
    assert m.acc.op_flags[div].tolist() == [0, 0, 0, 1]


def test_an_opcode_the_format_lacks_is_refused_before_the_run(toy):
    cfg = Config()
    prog = program_for(cfg.firmware, cfg.board, formats.get("ffp").capabilities)   # has SINCOS
    with pytest.raises(ConfigError, match="sincos"):
        run_steps(prog, "toy16", {"encoder1": [0], "encoder2": [0], "tick": [0]})
    with pytest.raises(ConfigError, match="sincos"):
        run_steps(prog, "ieee32", {"encoder1": [0], "encoder2": [0], "tick": [0]})


def test_the_registry_refuses_what_is_not_a_format(toy):
    with pytest.raises(ConfigError, match="arith"):
        formats.get("nope")
    with pytest.raises(ConfigError, match="unit.name"):
        formats.register(Toy())                      # already registered
    with pytest.raises(ConfigError, match="unit"):
        formats.register(object())
    assert "toy16" in formats.names() and formats.get("toy16") is toy


def test_the_opcode_table_is_the_only_description():
    assert set(O.RUNTIME_OPS) | set(O.INLINE_OPS) == set(O.SPECS)
    for code, spec in O.SPECS.items():
        assert O.NAMES[code] == spec.name and O.BY_NAME[spec.name] == code
        assert O.IS_RUNTIME[code] == spec.runtime
        assert O.WRITES_INT[code] == (spec.writes == O.INT)
    assert O.spec("sincos").second == "c" and O.real_operands("rsel") == ("b", "c")
    assert O.int_operands("rload") == ("b",)
    # the inline cost table and the statements cover exactly the inline opcodes
    from smc68k.emulator.costs.statements import INLINE
    assert set(INLINE) == set(O.INLINE_OPS)


def test_built_in_formats_report_their_events():
    from smc68k.emulator.evaluate import trace as trace_fn
    from smc68k.emulator.executor import machine
    prog, args, _ = trace_fn(lambda fw, a, b: (a / b, a * b, a - a), 2)
    assert formats.get("float64").exceptions == ()       # the reference passes IEEE results on
    for name, big in (("ffp", 1e18), ("ieee32", 1e30)):
        m = machine(prog, name)
        m.rw[args] = formats.get(name).encode(np.array([big, 0.0]))
        m.step()
        assert m.exceptions()["divzero"] == 1, name
        m.rw[args] = formats.get(name).encode(np.array([big, big]))
        m.step()
        assert m.exceptions()["overflow"] == 1, name      # big * big
    m = machine(prog, "ieee32")
    m.rw[args] = formats.get("ieee32").encode(np.array([1e-30, 1e-30]))
    m.step()
    assert m.exceptions()["underflow"] == 1               # 1e-60: below binary32
