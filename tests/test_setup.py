"""A run set up once: the tick rule, the plant's set-up, the loop's board record by name,
the delay format's machine, the engines' shared set-up, and the imports between modules."""
import ast
import pathlib
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st
from numba import njit

from smc68k.emulator import overheads
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.peripherals import PERIOD_S_RANGE, BoardConfig, periods_to_reach
from smc68k.hostsim import checks, loop
from smc68k.hostsim.arm_params import P_MP
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import plant_setup, prepare

HOSTSIM = pathlib.Path(__file__).resolve().parent.parent / "hostsim"


@njit(cache=True)
def _compiled_periods(t, period):
    return periods_to_reach(t, period)


# --- the tick a time lands at ------------------------------------------------------------------
@given(st.integers(0, 10**6), st.floats(*PERIOD_S_RANGE))
def test_a_whole_number_of_periods_is_that_number_on_host_and_in_a_kernel(k, period):
    """k·T rounded to float64 is k periods (not k + 1); half a period past it is k + 1."""
    for t, want in ((k * period, k), ((k + 0.5) * period, k + 1)):
        assert periods_to_reach(t, period) == want == _compiled_periods(t, period)


@given(st.floats(0.0, 1e6), st.floats(*PERIOD_S_RANGE))
def test_periods_to_reach_is_the_ceiling_but_within_the_tolerance(t, period):
    exact = Fraction(t) / Fraction(period)
    got = periods_to_reach(t, period)
    assert got >= exact - Fraction(1, 10**8) and got - 1 < exact


def test_periods_to_reach_on_the_host_has_no_word_limit():
    """A duration far beyond any run still gives its tick count (the trace limit refuses it)."""
    assert periods_to_reach(1e300, 0.015) > 2**63
    with pytest.raises(ConfigError, match="at most 10,526,880 samples"):
        Config(scenario=Scenario(duration_s=1e300))


# --- the plant's side ------------------------------------------------------------------------
def test_a_payload_change_lands_at_the_first_tick_at_or_after_its_time():
    sc = Scenario(payload_kg=2.0, payload_changes=((0.3, 0.0), (0.3000001, 1.0)), duration_s=0.6)
    plant = plant_setup(Config(scenario=sc))
    assert plant.world.phase_tick.tolist() == [0, 20, 21]
    assert plant.world.plants[:, P_MP].tolist() == [2.0, 0.0, 1.0]
    assert plant.n_samples == 40 and plant.x0.shape == (4,)


def test_a_change_at_the_last_tick_never_applies_and_is_warned():
    """The warning and the run take the same rule: tick 20 is not in a 0.3-s run."""
    cfg = Config(scenario=Scenario(payload_changes=((0.3, 0.0),), duration_s=0.3))
    assert plant_setup(cfg).world.phase_tick[-1] == cfg.n_samples() == 20
    assert "never applies" in checks.config_warnings(cfg)[0]


# --- the loop's board record -----------------------------------------------------------------
def test_the_loop_board_names_each_overhead_as_the_handler_does():
    """Field by field against emulator.overheads' named parts, not its tuple's order."""
    board = BoardConfig(interrupt=True, logging=2, wait_states=1)
    setup = prepare(Config(board=board, scenario=Scenario(duration_s=0.1)))
    b = setup.board
    h = overheads.handler_cycles(board, setup.program)
    assert (b.irq_entry, b.irq_exit, b.irq_first, b.irq_clear) == (
        h["pre"], h["exit"], h["pre_first"], h["clear"])
    assert (b.dac1_after, b.dac2_after, b.idle_bra, b.idle_start) == (
        h["dac1"], h["dac2"], h["idle"], h["idle_start"])
    log = overheads.logging_cycles(2, 1)
    assert (b.log_cycles, b.log_wrap, b.log_depth) == (
        log, overheads.logging_cycles(2, 1, wrap=True) - log, overheads.LOG_BYTES // 8)
    assert (b.counts_per_rad, b.dac_mid, b.budget_cycles, b.encoder_bits) == (
        board.counts_per_rad, board.dac_mid, board.budget_cycles, board.encoder_bits)
    assert b.substeps == setup.plant.substeps and np.array_equal(b.home, setup.plant.home)


# --- the delay format's machine -------------------------------------------------------------
def test_the_delay_formats_program_is_loaded_as_its_own_run_loads_it():
    """The same program, table, code and inline clocks at the board's wait states."""
    cfg = Config(board=BoardConfig(wait_states=2), scenario=Scenario(duration_s=0.1,
                                                                     arith="float64"))
    setup = prepare(cfg, delay_of="ffp")
    own = prepare(Config(board=cfg.board, scenario=Scenario(duration_s=0.1, arith="ffp")))
    timer = setup.timing.machine
    assert setup.timing.mode == loop.DELAY_OF and setup.delay_of == "ffp"
    for name in ("table", "code", "inline_cost"):
        assert np.array_equal(getattr(timer, name), getattr(own.machine, name)), name
    assert not np.array_equal(timer.inline_cost, prepare(
        Config(scenario=Scenario(duration_s=0.1, arith="ffp"))).machine.inline_cost)


def test_a_fixed_delay_is_whole_clocks_of_the_runs_own_machine():
    setup = prepare(Config(scenario=Scenario(duration_s=0.1)), delay_s=0.004)
    assert setup.timing.mode == loop.DELAY_FIXED and setup.timing.cycles == 32_000
    assert setup.timing.machine.iv is setup.machine.iv


def test_the_iss_refuses_a_setup_with_a_delay():
    from smc68k.hostsim.iss_loop import run_iss
    with pytest.raises(ConfigError, match="none on the ISS"):
        run_iss(prepare(Config(scenario=Scenario(duration_s=0.1)), delay_s=0.001))


# --- imports ---------------------------------------------------------------------------------
def _private_imports(path):
    tree = ast.parse(path.read_text())
    return [(node.lineno, a.name) for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
            for a in node.names if a.name.startswith("_") and not a.name.startswith("__")]


@pytest.mark.parametrize("path", sorted(HOSTSIM.glob("*.py")), ids=lambda p: p.name)
def test_no_hostsim_module_imports_another_modules_private_name(path):
    assert _private_imports(path) == []


@pytest.mark.parametrize("path", sorted(HOSTSIM.glob("*.py")), ids=lambda p: p.name)
def test_every_name_a_hostsim_module_exports_exists(path):
    import importlib
    module = importlib.import_module(f"hostsim.{path.stem}")
    missing = [n for n in getattr(module, "__all__", ()) if not hasattr(module, n)]
    assert missing == []
    assert path.stem == "__init__" or hasattr(module, "__all__")


def test_the_wait_state_bound_is_the_boards_for_the_iss_too():
    from smc68k.emulator import peripherals
    from smc68k.emulator.iss import target
    assert target.MAX_WAIT_STATES is peripherals.MAX_WAIT_STATES
    BoardConfig(wait_states=peripherals.MAX_WAIT_STATES)
    with pytest.raises(ConfigError, match="wait_states"):
        BoardConfig(wait_states=peripherals.MAX_WAIT_STATES + 1)
