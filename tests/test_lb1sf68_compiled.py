"""lb1sf68's routines compiled (emulator.formats.ieee32.compiled) against their interpreter.

The interpreter (emulator.formats.ieee32.replay) is held to machine68k in tests/test_costs.py;
here the compiled code is held to the interpreter: D0, clocks, bus reads and bus writes,
on the calibration's operand pairs and the directed boundary pairs, on seeded random
pairs and special values of every routine, at several wait states, and when a run is cut
short by its step limit.
"""
import numpy as np
import pytest
from numba import njit

from smc68k.emulator import ops
from smc68k.emulator.calibration import sampling
from smc68k.emulator.formats.ieee32 import compiled, costs, program, replay
from smc68k.emulator.iss import toolchain

ROUTINE_OPS = tuple(program.ROUTINES)
IDS = [ops.NAMES[o] for o in ROUTINE_OPS]
CALIBRATION = costs.load_json()["provenance"]
TEST_COSTS_SEEDS = (20240917, 20240917 + 2)     # the fresh samples of tests/test_costs.py
# rounding ties, halfway cases and carries beside sampling's boundary words
TIES = (0x3F800001, 0x33800000, 0x33800001, 0x337FFFFF, 0x3F7FFFFF, 0x4B7FFFFF, 0x00000003,
        0x3F808000, 0x3F800080, 0x00400001, 0x3EAAAAAB, 0x40400000, 0x4B800000, 0xCB800001)
STEPS = 100_000                 # the step limit of these runs: far above any routine's path
INTS = (0, 1, -1, 0x01000001, 0x01000003, 0x00FFFFFF, 0x7FFFFFFF, -0x80000000, 0x7FFFFFBF,
        0x7FFFFFC0, 0x40000040, -0x40000041)


@pytest.fixture(scope="module")
def TABLE():
    if toolchain.missing(machine=False):
        pytest.skip(toolchain.missing(machine=False))
    return costs.load_table()


@njit(cache=True)
def _both(table, opcode, a, b):
    """Each pair's (D0, clocks, reads, writes) compiled (columns 0-3) and replayed (4-7)."""
    out = np.zeros((a.shape[0], 8), np.int64)
    for i in range(a.shape[0]):
        r = costs.routine(table, opcode, a[i], b[i])
        q = costs.replay_routine(table, opcode, a[i], b[i], STEPS)
        for j in range(4):
            out[i, j] = r[j]
            out[i, 4 + j] = q[j]
    return out


def _assert_same(table, op, a, b):
    out = _both(table, op, np.asarray(a, np.int64), np.asarray(b, np.int64))
    bad = np.flatnonzero((out[:, :4] != out[:, 4:]).any(axis=1))
    assert bad.size == 0, [(hex(a[i]), hex(b[i]), out[i].tolist()) for i in bad[:5]]
    assert (out[:, 1] > 0).all()           # every run returned (none failed or escaped)
    return out


def _specials(op):
    """Sampling's boundary pairs with the ties crossed in (integers for I2F)."""
    da, db = sampling.directed(op)
    if op == ops.I2F:
        return np.concatenate([da, np.array(INTS, np.int64) & 0xFFFFFFFF]), None
    words = np.concatenate([np.unique(da), np.array(TIES, np.int64)])
    if op in sampling.BINARY:
        x, y = np.meshgrid(words, words, indexing="ij")
        return x.ravel(), y.ravel()
    return words, None


@pytest.mark.parametrize("wait_states", [0, 1, 3])
@pytest.mark.parametrize("op", ROUTINE_OPS, ids=IDS)
def test_compiled_is_the_replay_on_the_calibration_and_test_pairs(TABLE, op, wait_states):
    table = costs.with_wait_states(TABLE, wait_states)
    pairs = [sampling.operands(op, CALIBRATION["samples"], CALIBRATION["seed"]),
             sampling.directed(op)]
    pairs += [sampling.operands(op, 300, seed) for seed in TEST_COSTS_SEEDS]
    a = np.concatenate([p[0] for p in pairs])
    b = np.concatenate([p[1] for p in pairs])
    _assert_same(table, op, a, b)


@pytest.mark.parametrize("op", ROUTINE_OPS, ids=IDS)
def test_compiled_is_the_replay_on_random_words_and_special_values(TABLE, op):
    """Uniform random words (every exponent: NaNs, infinities, subnormals) from a seed of
    their own, and the special values crossed with the rounding ties; the checksum of
    each column is stated too, so a difference shows in one number."""
    rng = np.random.default_rng([97, op])
    a = rng.integers(0, 1 << 32, 20_000, dtype=np.int64)
    b = rng.integers(0, 1 << 32, 20_000, dtype=np.int64)
    sa, sb = _specials(op)
    a = np.concatenate([a, sa])
    b = np.concatenate([b, sb if sb is not None else np.zeros(len(sa), np.int64)])
    out = _assert_same(costs.with_wait_states(TABLE, 2), op, a, b)
    assert out[:, :4].sum(axis=0).tolist() == out[:, 4:].sum(axis=0).tolist()


@pytest.mark.parametrize("op", (ops.ADD, ops.DIV, ops.F2I), ids=["add", "div", "f2i"])
def test_a_run_cut_short_fails_as_the_replay_fails(TABLE, op):
    """With too few steps allowed both give clocks -1; at the run's exact length both
    return it (the step limit counts instructions the same way)."""
    x, y = 0x3FC00000, 0x40490FDB

    def replayed(steps):
        return tuple(costs.replay_routine(TABLE, op, x, y, steps))

    def fast(steps):
        return tuple(costs.compiled_routine(TABLE, op, x, y, steps))

    lo, hi = 1, 10_000                      # the run's length: the fewest steps that return
    while lo < hi:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if replayed(mid)[1] >= 0 else (mid + 1, hi)
    assert lo > 10
    for steps in (1, 5, lo // 2, lo - 1, lo, lo + 1):
        assert fast(steps) == replayed(steps), steps
    assert fast(lo - 1)[1] == -1 and fast(lo)[1] > 0


def test_a_table_of_another_image_is_replayed(TABLE):
    """The compiled code runs only on the image it was made from: a table with another
    fingerprint escapes, and routine() gives the replay's numbers."""
    assert TABLE[costs.FINGERPRINT] == program.decoded().fingerprint
    other = TABLE.copy()
    other[costs.FINGERPRINT] += 1
    x, y = 0x3F800000, 0x40000000
    assert costs.compiled_routine(other, ops.ADD, x, y, STEPS)[1] == compiled.ESCAPE
    assert costs.compiled_routine(TABLE, ops.ADD, x, y, STEPS)[1] > 0
    assert (tuple(costs.routine(other, ops.ADD, x, y)) == tuple(costs.routine(TABLE, ops.ADD, x, y))
            == tuple(costs.replay_routine(TABLE, ops.ADD, x, y, STEPS)))


@pytest.mark.parametrize("op", ROUTINE_OPS, ids=IDS)
def test_a_run_reads_no_stack_it_has_not_written(TABLE, op):
    """The compiled runs share the table's scratch memory without clearing its stack: with
    every stack byte set to a pattern first (and again between pairs, as other runs leave
    it), each run still gives the zeroed stack's interpreted numbers."""
    table = TABLE.copy()
    s = table[costs.SCRATCH]
    a, b = sampling.operands(op, 200, 7)
    for pattern in (0xA5, 0xFF, 0x00):
        for x, y in zip(a, b):
            table[s + 1:s + 1 + replay.STACK_BYTES] = pattern
            assert (tuple(costs.compiled_routine(table, op, x, y, STEPS))
                    == tuple(costs.replay_routine(TABLE, op, x, y, STEPS)))


def test_the_blocks_are_laid_out_to_spare_the_dispatch(TABLE):
    """Most blocks are written where they are entered, the multiply's and divide's bit
    loops run as loops of their own, and no condition is looked up (each is an expression
    checked against the interpreter's table as the source is made)."""
    prog = program.decoded()
    shape = compiled.layout(prog)
    for name, s in shape.items():
        assert s["dispatched"] + s["written_in_place"] <= s["blocks"] + s["copied"], name
        assert s["written_in_place"] > s["blocks"] / 3, (name, s)
    assert shape["mulsf3"]["loops"] >= 1 and shape["divsf3"]["loops"] >= 1
    assert shape["mulsf3"]["copied"] >= 1
    assert "holds(" not in compiled.source(prog)


def test_a_run_that_writes_the_data_marks_it_and_the_next_run_reloads_it(TABLE):
    """lb1sf68's exception paths change its data (the exception record); the compiled run
    marks the scratch memory then, and the next run starts from the data as loaded (an
    ordinary run writes its exception word too, with the value it has: no mark)."""
    table = TABLE.copy()
    s = table[costs.SCRATCH]
    lo = s + 1 + replay.STACK_BYTES
    data = slice(lo, lo + len(program.decoded().data))
    as_loaded = table[data].copy()
    big, one, two = 0x7F000000, 0x3F800000, 0x40000000
    assert (tuple(costs.compiled_routine(table, ops.MUL, big, big, STEPS))
            == tuple(costs.replay_routine(TABLE, ops.MUL, big, big, STEPS)))
    assert table[s] == 1 and not np.array_equal(table[data], as_loaded)
    assert (tuple(costs.compiled_routine(table, ops.ADD, one, two, STEPS))
            == tuple(costs.replay_routine(TABLE, ops.ADD, one, two, STEPS)))
    assert table[s] == 0 and np.array_equal(table[data], as_loaded)
