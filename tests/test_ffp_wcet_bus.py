"""The FFP routines' static worst case with bus wait states (emulator.formats.ffp.worst)."""
import random

import pytest

from smc68k.emulator import ops as O
from smc68k.emulator.formats.ffp import addsub, compare, convert, divide, kernels, multiply, trig, worst
from smc68k.emulator.formats.ffp.unit import UNIT
from smc68k.emulator.formats.ffp.bus import split
from smc68k.emulator.peripherals import MAX_WAIT_STATES

ROUTINES = ("add", "sub", "mul", "div", "cmp", "neg", "abs", "i2f", "f2i", "sincos")


def _packed(routine, a, b):
    """The model's packed path total (clocks and bus cycles) for operands a, b."""
    if routine == "add":
        return addsub.add_core(a, b, 0)[2]
    if routine == "sub":
        return addsub.add_core(a, b ^ 0x80, addsub.SUB_ENTRY)[2]
    if routine == "mul":
        return multiply.mul_core(a, b)[2]
    if routine == "div":
        return divide.div_core(a, b)[2]
    if routine == "cmp":
        return compare.cmp_core(a, b)[1]
    if routine == "neg":
        return compare.cost_neg(a)
    if routine == "abs":
        return compare.cost_abs(a)
    if routine == "i2f":
        return convert.from_int_core(a)[1]
    if routine == "f2i":
        return convert.to_int_core(a)[2]
    return trig.sincos_core(a)[2]


def _cases(routine, n=1500):
    """verify-ffp's typical, uniform and directed operands (words; i2f: an int32 value)."""
    from smc68k.tools.checks import verify_ffp as V
    rng = random.Random(f"wcet-bus:{routine}")
    pairs = ([V._typical(routine, rng) for _ in range(n)]
             + [V._uniform(routine, rng) for _ in range(n)] + V._directed(routine))
    return [(a if routine == "i2f" else a & 0xFFFFFFFF, b & 0xFFFFFFFF) for a, b in pairs]


def _longest(routine, cases, ws):
    """The case of most clocks + ws x bus cycles in the model, and that price."""
    priced = [(worst.price(int(_packed(routine, a, b)), ws), (a, b)) for a, b in cases]
    return max(priced)


@pytest.mark.parametrize("routine", ROUTINES)
def test_zero_wait_states_is_the_clock_worst_case(routine):
    op = O.BY_NAME[routine]
    assert worst.wcet(op, 0) == int(kernels.wcet_op(op))
    table = UNIT.prepare()
    assert UNIT.wcet(table, op) == int(table[op]) + int(kernels.wcet_op(op))


@pytest.mark.parametrize("routine", ROUTINES)
def test_unit_wcet_adds_the_statement_and_the_worst_path_at_its_wait_states(routine):
    op = O.BY_NAME[routine]
    for ws in (1, 3, MAX_WAIT_STATES):
        table = UNIT.with_wait_states(UNIT.prepare(), ws)
        assert UNIT.wcet(table, op) == int(table[op]) + worst.wcet(op, ws)
        clocks, bus = worst.path(op, ws)
        assert worst.wcet(op, ws) == clocks + ws * bus and bus > 0


@pytest.mark.parametrize("routine", ROUTINES)
def test_worst_case_bounds_every_case_and_is_attained_where_stated(routine):
    """At every N the bound is >= each case's clocks + N x bus (the model's, equal to the
    68000's: test_board_overheads), and equal to the longest case for ATTAINED routines."""
    op = O.BY_NAME[routine]
    cases = _cases(routine)
    for ws in range(MAX_WAIT_STATES + 1):
        top, _ = _longest(routine, cases, ws)
        assert top <= worst.wcet(op, ws), ws
        if op in worst.ATTAINED:
            assert top == worst.wcet(op, ws), ws


def test_the_worst_path_changes_with_the_wait_states():
    """f2i: at 0 wait states the 31-bit shift; at 15 the saturating path (more bus cycles)."""
    assert worst.path(O.F2I, 0) != worst.path(O.F2I, MAX_WAIT_STATES)
    assert worst.path(O.F2I, 0)[0] == int(kernels.wcet_op(O.F2I))


# The routines whose bound is not attained: an operand taking the bound's path but for
# ``excess`` (the blocks the bound adds that exclude the witness's, see ffp/worst.py),
# and whether the clocks are then equal too (else the bound's MULU/DIVU clocks, data-
# dependent and without bus cycles, are above the witness's).  mul's and div's witnesses
# came from a search of products just under 1/2 at the largest exponents and of divisors
# 0x8000xx..0x80ffxx with a large low byte.
WITNESSES = {
    "add": ((0xFFFFFF40, 0x800000C1), addsub.DB_EXPIRED - addsub.DB_TRUE, True),
    "sub": ((0xFFFFFF40, 0x80000041), addsub.DB_EXPIRED - addsub.DB_TRUE, True),
    "mul": ((0x929CEF7F, 0xDF7FFB7F), 0, False),
    "div": ((0x8645407F, 0x8001FF40), divide.FIX_TURN, False),
    "i2f": ((-1, 0), convert.FI_CARRY - convert.FI_NO_CARRY, True),
}


@pytest.mark.parametrize("routine", sorted(WITNESSES))
def test_bound_is_the_witness_path_plus_its_excess(routine):
    """The bound's bus cycles are the witness's plus the excess's at every N (so the
    bound's bus companion is exact), its clocks at least theirs (equal where stated)."""
    op = O.BY_NAME[routine]
    (a, b), excess, clocks_equal = WITNESSES[routine]
    clocks, bus = split(int(_packed(routine, a, b)) + excess)
    for ws in range(MAX_WAIT_STATES + 1):
        bound_clocks, bound_bus = worst.path(op, ws)
        assert bound_bus == bus, ws
        assert bound_clocks == clocks if clocks_equal else bound_clocks > clocks, ws


def _iss_missing():
    from smc68k.emulator.iss import toolchain
    return toolchain.missing(libgcc=False)


@pytest.mark.iss
@pytest.mark.skipif(_iss_missing() is not None, reason=str(_iss_missing()))
@pytest.mark.parametrize("routine", ROUTINES)
def test_worst_case_on_the_68000_with_wait_states(routine):
    """On Board(wait_states=N), N = 0, 1, 3: an ATTAINED routine's longest case takes
    exactly the worst case; another's witness takes the bound less its excess (its bus
    cycles exactly, its clocks at most); every routine's longest case is within it."""
    from smc68k.emulator.iss import target, toolchain
    from smc68k.tools.checks import verify_ffp as V
    img = toolchain.assemble([str(p) for p in V.sources()])
    op = O.BY_NAME[routine]
    cases = _cases(routine, 400)

    def run(ws, a, b):
        return target.Board(img, wait_states=ws).call(V.SYMBOLS[routine],
                                                      d=[a & 0xFFFFFFFF, b]).cycles
    for ws in (0, 1, 3):
        top, (a, b) = _longest(routine, cases, ws)
        assert run(ws, a, b) == top <= worst.wcet(op, ws), (ws, hex(a), hex(b))
        if op in worst.ATTAINED:
            assert top == worst.wcet(op, ws), ws
        if routine in WITNESSES:
            (a, b), excess, clocks_equal = WITNESSES[routine]
            clocks, bus = run(0, a, b), run(1, a, b) - run(0, a, b)
            assert run(ws, a, b) == clocks + ws * bus
            extra_clocks, extra_bus = split(excess)
            bound_clocks, bound_bus = worst.path(op, ws)
            assert bound_bus == bus + extra_bus, ws
            assert (bound_clocks == clocks + extra_clocks if clocks_equal
                    else bound_clocks > clocks + extra_clocks), ws


def test_sound_for_any_wait_states():
    """The bound is a max over alternatives at every N, so it holds beyond the board's
    15 too: at N = 1000 (the bus cycles dominate) it is above every case."""
    for routine in ROUTINES:
        op = O.BY_NAME[routine]
        assert _longest(routine, _cases(routine, 300), 1000)[0] <= worst.wcet(op, 1000), routine


def test_bound_is_tighter_than_the_clocks_over_four_bound():
    """Every routine's worst case at 1 wait state is below the old bound, the clock
    worst case plus a wait state for every 4 of its clocks, and above the 0-wait one."""
    for op in O.RUNTIME_OPS:
        w0 = worst.wcet(op, 0)
        assert w0 < worst.wcet(op, 1) <= w0 + w0 // 4, op
