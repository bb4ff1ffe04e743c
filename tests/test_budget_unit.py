"""The budget, the listing and the sensitivity table price a run in the unit it ran.

A configured fixed-point unit (``--word-bits 16``, ``--rounding floor --overflow wrap``)
is named ``fixed`` like the registry's default one; its static worst case is its own.
The reference is :func:`emulator.overheads.op_wcet` of the configured unit on the run's
program, and the board's overhead summed here from the logging statement's clocks.
"""
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator import overheads
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats.fixed.unit import FixedFormat
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace
from smc68k.tools.reports import sensitivity as S
from smc68k.tools.reports.budget import budget_report, listing_report

DURATION_S = 0.1
WAIT_STATES, LOGGED = 2, 3          # a board with overheads the default one does not have

UNITS = {"mixed": FixedFormat(),
         "32 nearest saturate": FixedFormat(32),
         "16 nearest saturate": FixedFormat(16),
         "16 floor wrap": FixedFormat(16, rounding="floor", overflow="wrap")}


def _cfg(unit, **board):
    c = Config(scenario=Scenario(duration_s=DURATION_S, arith=unit))
    return replace(c, board=replace(c.board, **board)) if board else c


@pytest.fixture(scope="module")
def worst():
    """The budget's static worst case of each unit on the default board."""
    return {name: budget_report(_cfg(u)).data["wcet_cycles"] for name, u in UNITS.items()}


@pytest.mark.parametrize("a, b", [("16 floor wrap", "16 nearest saturate"),
                                  ("16 nearest saturate", "32 nearest saturate")])
def test_two_fixed_configurations_have_their_own_worst_cases(worst, a, b):
    assert worst[a] != worst[b], worst


def test_the_default_name_prices_the_default_unit(worst):
    assert budget_report(_cfg("fixed")).data["wcet_cycles"] == worst["mixed"]


@pytest.mark.parametrize("name", ["16 floor wrap", "16 nearest saturate"])
def test_the_worst_case_is_the_units_op_wcet_and_the_boards_overhead(name):
    unit = UNITS[name]
    cfg = _cfg(unit, wait_states=WAIT_STATES, logging=LOGGED)
    trace = simulate(cfg)
    d = budget_report(cfg, trace=trace).data
    # no interrupt: the overhead is the logging statement, its ring buffer's wrap included
    board = overheads.logging_cycles(LOGGED, WAIT_STATES, wrap=True)
    assert d["wcet_cycles"] == int(overheads.op_wcet(unit, trace.program, WAIT_STATES).sum()) + board
    assert d["arith"] == "fixed" and d["arith_description"] == unit.description
    assert d["observed"]["max"] <= d["wcet_cycles"]


def test_the_listing_prices_the_unit_with_and_without_its_range_log():
    unit = UNITS["16 floor wrap"]
    cfg = _cfg(unit)
    want = int(overheads.op_wcet(unit, simulate(cfg).program).sum())
    for ranges in (False, True):         # the range log holds words, not the scaling's reals
        lines = listing_report(cfg, ranges=ranges).data["lines"]
        assert sum(line["wcet_cycles"] for line in lines) == want, ranges


def test_a_saved_run_of_a_configured_unit_is_budgeted_from_the_file(tmp_path, worst):
    unit = UNITS["16 floor wrap"]
    fresh = simulate(_cfg(unit))
    fresh.save(tmp_path / "t.npz")
    saved = Trace.load(tmp_path / "t.npz")
    np.testing.assert_array_equal(saved.op_wcet, fresh.op_wcet)
    assert budget_report(trace=saved).data == budget_report(trace=fresh).data
    assert budget_report(trace=saved).data["wcet_cycles"] == worst["16 floor wrap"]
    # the 68000 texts are the unit's, which the file does not hold
    with pytest.raises(ConfigError, match="--asm"):
        listing_report(trace=saved, asm=True)


def test_the_listing_shows_the_texts_of_the_configured_unit():
    texts = [a["text"] for line in listing_report(_cfg(UNITS["16 nearest saturate"]), asm=True)
             .data["lines"] for a in line["asm"]]
    default = [a["text"] for line in listing_report(_cfg(UNITS["32 nearest saturate"]),
                                                    asm=True).data["lines"] for a in line["asm"]]
    assert len(texts) == len(default) and texts != default


def test_the_sensitivity_rows_run_the_configured_unit(worst):
    rows = S.variants(ariths=("fixed",), shapes=("as written",), codes=("gcc",),
                      boards=("none",))
    (row,) = S.measure(base=_cfg(UNITS["16 floor wrap"]), rows=rows)
    assert row["wcet_cycles"] == worst["16 floor wrap"]
    assert "16-bit" in S.report([row]).render("text")
