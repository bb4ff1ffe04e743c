"""The format unit is the only door to a format: a format defined here reaches the tools.

``Toy`` (float64 rounded to ``bits`` significand bits, a made-up ``COST`` clocks per
runtime call) is registered through emulator.formats.register and nowhere else; its
unit declares a variant, a command-line option, a calibration, and no bus-cycle model.
Each tool that used to list formats by name must now see it: ``smc68k calibrate``'s
tables, the options of every command with ``--arith``, the budget sensitivity's rows,
a sweep spec, and the wait-state check.  The CLI runs in-process so that it sees the
registration.
"""
import argparse
import json
import math
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from smc68k.emulator import formats, overheads
from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats.unit import Calibration, NumberFormat
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import program_for

COST = 100             # clocks per runtime call, made up
TABLE = "toy_costs.json"


@njit(cache=True)
def _round(x, bits):
    if x == 0.0 or not math.isfinite(x):
        return x
    m, e = math.frexp(x)
    return math.ldexp(math.floor(m * 2.0 ** bits + 0.5) / 2.0 ** bits, e)


@njit(cache=True)
def toy_real_op(table, k, op, x, y, n):
    z = np.int64(0)
    cost, bits = np.int64(table[0]), np.int64(table[1])
    if op == O.CMP:
        return 0.0, np.int64(-1 if x < y else (1 if x > y else 0)), 0.0, cost, z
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
        r = x / y
    elif op == O.NEG:
        r = -x
    else:
        r = abs(x)
    return _round(r, bits), z, 0.0, cost, z


@njit(cache=True)
def toy_value(w):
    return w


class Toy(NumberFormat):
    """float64 rounded to ``bits`` significand bits after every operation."""
    name = "toy"
    word_dtype = np.float64
    word_bits = 64
    opcodes = frozenset(O.RUNTIME_OPS) - {O.SINCOS}
    real_op = toy_real_op
    value = toy_value

    def __init__(self, bits: int = 16):
        self.bits = bits
        self.description = f"float64 rounded to {bits} significand bits (a test's own)"

    def encode(self, x):
        return np.array([_round(v, self.bits) for v in np.atleast_1d(np.asarray(x, float))])

    def decode(self, w):
        return np.asarray(w, dtype=np.float64)

    def prepare(self, program=None):
        return np.array([float(COST), float(self.bits)])

    def wcet(self, table, op):
        return int(table[0])

    def variants(self):
        if not hasattr(self, "_variants"):
            self._variants = {"toy8": Toy(8)} if self.bits == 16 else {}
        return self._variants

    def add_options(self, parser):
        g = parser.add_argument_group("toy (--arith toy)")
        g.add_argument("--toy-bits", type=int, default=16, help="significand bits of the toy")

    def options_given(self, args):
        return ("--toy-bits",) if getattr(args, "toy_bits", 16) != 16 else ()

    def from_options(self, args):
        return Toy(args.toy_bits)

    def calibrations(self):
        return (Calibration(Path(__file__).with_name(TABLE), "gcc", self._measure),)

    def _measure(self, log=print):
        log("toy: nothing to measure")
        return {"cost": COST}


@pytest.fixture(scope="module")
def toy():
    unit = formats.register(Toy(), replace=True)
    yield unit
    formats.unregister(unit.name)          # the other tests see the built-in formats only


def _cli(capsys, *argv):
    """``smc68k ARGV`` in this process: (exit status, stdout, stderr)."""
    from smc68k.tools.cli.entry import main
    try:
        code = main(list(argv))
    except SystemExit as exc:              # --help, or a parser's error
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_calibrate_lists_the_toys_table_among_its_targets(toy, capsys):
    code, out, _ = _cli(capsys, "calibrate", "--help")
    assert code == 0
    assert TABLE in out and "lb1sf68.json" in out and "m68000_inline.json" in out
    from smc68k.tools.calibration import calibrate
    assert calibrate.targets()[TABLE].run(log=lambda *_: None) == {"cost": COST}


def test_calibrate_writes_the_toys_table(toy, capsys, tmp_path):
    from smc68k.emulator.iss import toolchain
    if toolchain.missing() is not None:
        pytest.skip(toolchain.missing())
    code, out, _ = _cli(capsys, "calibrate", "--only", TABLE, "--out", str(tmp_path))
    assert code == 0 and "toy: nothing to measure" in out
    assert json.loads((tmp_path / TABLE).read_text()) == {"cost": COST}
    assert [p.name for p in tmp_path.iterdir()] == [TABLE]


def test_the_toys_option_is_offered_and_builds_its_unit(toy, capsys):
    code, out, _ = _cli(capsys, "run", "--help")
    assert code == 0 and "--toy-bits" in out and "--word-bits" in out
    from smc68k.tools.cli.options import add_config_args, config_from_args
    p = argparse.ArgumentParser()
    add_config_args(p)
    unit = config_from_args(p.parse_args(["--arith", "toy", "--toy-bits", "8"])).scenario.arith
    assert isinstance(unit, Toy) and unit.bits == 8
    assert config_from_args(p.parse_args(["--arith", "toy"])).scenario.arith == "toy"
    with pytest.raises(ConfigError, match="--arith.*toy for the options --toy-bits"):
        config_from_args(p.parse_args(["--arith", "ffp", "--toy-bits", "8"]))


def test_the_sensitivity_prices_the_toy_and_its_variant(toy):
    from smc68k.tools.reports import sensitivity
    assert sensitivity.arith_names()[-2:] == ("toy", "toy8")
    here, left = sensitivity.available_ariths()
    assert {"toy", "toy8"} <= set(here) and "toy" not in left
    rows = sensitivity.variants()
    assert {r[0] for r in rows} >= {"toy", "toy8", "ffp", "fixed16"}
    per_format = len(rows) // len(sensitivity.arith_names())
    assert sum(r[0] == "toy8" for r in rows) == per_format


def test_a_sweep_spec_names_the_toy_and_its_variant(toy):
    from smc68k.tools.studies.sweep_spec import apply_settings, parse_spec
    study = parse_spec({"grid": [{"scenario.arith": ["toy", "toy8"]}]})
    assert [r["scenario.arith"] for r in study.runs] == ["toy", "toy8"]
    cfgs = [apply_settings(Config(), r)[0] for r in study.runs]
    assert cfgs[0].scenario.arith == "toy"
    assert cfgs[1].scenario.arith is toy.variants()["toy8"]


def test_a_format_without_a_bus_model_is_refused_wait_states(toy):
    assert not toy.prices_wait_states and formats.get("ffp").prices_wait_states
    cfg = Config()
    prog = program_for(cfg.firmware, cfg.board, toy.capabilities)
    assert overheads.op_wcet(toy, prog, 0).sum() > 0
    with pytest.raises(ConfigError, match="wait_states.*--arith toy.*ffp, ieee32 and fixed have"):
        overheads.op_wcet(toy, prog, 1)


def test_the_built_in_hooks_answer_for_their_formats():
    """What the tools used to know by name, the units now say."""
    names = tuple(formats.BUILTIN)
    assert [n for n in names if formats.get(n).proposes_scaling] == ["fixed"]
    assert [n for n in names if formats.get(n).prices_wait_states] == ["ffp", "ieee32", "fixed"]
    assert formats.REFERENCE in names and not formats.get(formats.REFERENCE).timed
    owned = {n: sorted(c.name for c in formats.get(n).calibrations()) for n in names}
    assert owned == {"float64": [], "ffp": ["ffp_calls.json", "ffp_calls.pascal.json"],
                     "ieee32": ["lb1sf68.json", "lb1sf68.pascal.json"],
                     "fixed": ["fixed_costs.json"]}
    from smc68k.emulator.costs import profiles
    gcc, pascal = profiles.get(), profiles.get("pascal", False)
    assert {n: sorted(formats.get(n).bus_calibrations(gcc)) for n in names} == {
        "float64": [], "ffp": ["ffp_calls"], "ieee32": [], "fixed": ["fixed_forms"]}
    assert sorted(formats.get("fixed").bus_calibrations(pascal)) == []


def test_the_built_in_units_name_measuring_code_that_imports():
    """A unit names its measuring code by ``module:function`` (it sits above the formats):
    every name resolves to a function."""
    from smc68k.emulator.costs import profiles
    from smc68k.emulator.formats.unit import resolve
    for name in formats.names():
        unit = formats.get(name)
        named = [c.measure for c in unit.calibrations()]
        named += list(unit.bus_calibrations(profiles.get()).values())
        for measure in named:
            assert callable(resolve(measure)), (name, measure)
