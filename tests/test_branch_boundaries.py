"""Branch boundaries: the overrun rule over all cycle counts, and every inline sequence's
branch paths on the instruction-level 68000 with operands at and around each boundary.

The cost tables were measured at one operand set per path; the executor charges the path
``statements.inline_path`` picks. Here the 68000 itself decides the path, at the operands
where a wrong comparison (``<`` for ``<=``, signed for unsigned) would pick another one.
"""
import itertools

import pytest
from hypothesis import example, given, settings, strategies as st

from smc68k.emulator import ops
from smc68k.emulator.costs import inline
from smc68k.emulator.costs.statements import DIFF_BITS, INLINE, inline_path
from smc68k.emulator.iss import toolchain
from smc68k.emulator.peripherals import next_tick
from smc68k.emulator.calibration.harness import inline_routine

# ----------------------------------------------------------------- the overrun rule
BUDGET = 120_000        # 15 ms at 8 MHz, the paper's board


@settings(max_examples=2000, deadline=None)
@given(st.integers(0, 2**40), st.integers(1, 10**8))
@example(BUDGET, BUDGET)
@example(2 * BUDGET, BUDGET)
@example(2 * BUDGET + 1, BUDGET)
@example(0, BUDGET)
@example(1, 1)
def test_next_sample_is_the_first_tick_at_or_after_the_write(cycles, budget):
    """A step that ends exactly on a tick is sampled at that tick (as a step of exactly one
    period fits): the next sample is ``max(1, ceil(cycles / budget))`` ticks on."""
    step = int(next_tick(cycles, budget))
    assert step >= 1
    assert step * budget >= cycles                      # the step has ended by then
    assert step == 1 or (step - 1) * budget < cycles    # and no earlier tick would do


@pytest.mark.parametrize("k", [1, 2, 3, 7, 1000])
def test_overrun_rule_at_exact_multiples_of_the_budget(k):
    assert next_tick(k * BUDGET, BUDGET) == k
    assert next_tick(k * BUDGET + 1, BUDGET) == k + 1
    assert next_tick(k * BUDGET - 1, BUDGET) == max(1, k)


# ----------------------------------------------------------------- inline paths on the 68000
REASON = toolchain.missing(libgcc=False)
RTS = 16                 # the stub's own RTS, not part of the sequence (as calibrate counts)
INT_MIN, INT_MAX = -2**31, 2**31 - 1
TABLE_WORDS = 4          # in_tab: .space 16 in calibrate's source


def around(*points):
    return sorted(x for x in {p + d for p in points for d in (-1, 0, 1)} if INT_MIN <= x <= INT_MAX)


def word(x):
    return x & 0xFFFFFFFF


def signed(x):
    x &= 0xFFFFFFFF
    return x - 2**32 if x & 0x80000000 else x


# Operands (a, b, c) at and around every branch boundary of each sequence, with the result
# the sequence must leave in in_r (RLOAD: the table index it must load).
def iclamp_cases():
    vals = around(0, 5, INT_MIN + 1, INT_MAX - 1)
    base = [(a, b, c) for a, b, c in itertools.product(around(5), repeat=3)]
    extreme = [(a, b, c) for a in vals for b in (INT_MIN, 0, 5) for c in (5, INT_MAX)]
    return [((a, b, c), min(max(a, b), c)) for a, b, c in base + extreme]


def rload_cases():
    out = []
    for n in (1, 2, TABLE_WORDS):
        for i in around(0, n - 1, n) + [INT_MIN, INT_MAX]:
            out.append(((0, i, n), min(max(i, 0), n - 1)))
    return out


def idiff_cases():
    """Each port width n: readings (n-bit words in 32-bit variables) at and around the
    wrap (a difference of ±2^(n-1), 0, ±1, a full turn), with (a - b) mod 2^n sign-extended."""
    out = []
    for n in DIFF_BITS:
        m, h = 1 << n, 1 << (n - 1)
        pairs = [(0, m - 1), (m - 1, 0), (h, 0), (h - 1, 0), (0, h), (h + 1, 0), (5, 7),
                 (0x1FFF0 % m, 0x10), (0, 0)]
        out += [((a, b, n), signed(((a - b + h) % m) - h)) for a, b in pairs]
    return out


CASES = {
    ops.ICLAMP: iclamp_cases(),
    ops.RSEL: [((cond, 5, 7), 5 if cond else 7) for cond in around(0) + [INT_MIN, INT_MAX]],
    ops.ILT: [((a, 0, 0), int(a < 0)) for a in around(0, INT_MIN + 1, INT_MAX - 1)],
    ops.IEQ0: [((a, 0, 0), int(a == 0)) for a in around(0, INT_MIN + 1, INT_MAX - 1)],
    ops.RLOAD: rload_cases(),
    ops.IADD: [((a, b, 0), signed(a + b)) for a, b in [(5, 7), (INT_MAX, 1), (-1, 1), (INT_MIN, -1)]],
    ops.ISUB: [((a, b, 0), signed(a - b)) for a, b in [(5, 7), (INT_MIN, 1), (0, INT_MIN)]],
    ops.IAND: [((a, b, 0), a & b) for a, b in [(5, 7), (-1, INT_MIN), (0, -1)]],
    ops.IXOR: [((a, b, 0), a ^ b) for a, b in [(5, 7), (-1, INT_MIN), (0, -1)]],
    ops.IMOV: [((a, 0, 0), a) for a in (0, -1, INT_MAX)],
    ops.RMOV: [((a, 0, 0), a) for a in (0, -1, INT_MAX)],
    ops.IDIFF: idiff_cases(),
}


def test_every_inline_sequence_has_boundary_cases():
    assert set(CASES) == set(INLINE) == set(inline.INLINE_OPS)


@pytest.fixture(scope="module")
def board():
    from smc68k.emulator.iss import target
    from smc68k.emulator.calibration.harness import inline_source
    img = toolchain.assemble([("inline.s", inline_source())])
    return img, target.Board(img)


@pytest.mark.parametrize("op", sorted(CASES), ids=lambda op: ops.NAMES[op])
@pytest.mark.iss
@pytest.mark.skipif(REASON is not None, reason=REASON or "")
def test_iss_clocks_are_the_table_clocks_of_the_path_inline_path_picks(board, op):
    img, b = board
    paths = inline.load_paths()
    tab = img.address("in_tab")
    table = {tab + 4 * i: 0x1111 * (i + 1) for i in range(TABLE_WORDS)}
    taken = set()
    for (a, bb, c), want in CASES[op]:
        memory = {"in_a": word(a), "in_b": word(bb), "in_c": word(c), **table}
        r = b.call(inline_routine(op, c), memory=memory)
        path = int(inline_path(op, a, bb, c))
        assert r.cycles - RTS == paths[op, path], (ops.NAMES[op], (a, bb, c), INLINE[op][1][path][0])
        got = signed(b.r32(img.address("in_r")))
        expect = table[tab + 4 * want] if op == ops.RLOAD else want
        assert got == expect, (ops.NAMES[op], (a, bb, c), got, expect)
        taken.add(path)
    assert taken == set(range(len(INLINE[op][1]))), "a path the boundary cases never take"
