"""Cost tables of the 68000 runtime (emulator.costs) and the runtime they describe.

Without the ISS: the stored tables carry their provenance, their worst cases
cover every measurement they record, and the jitted model stays inside them.
With the ISS (machine68k + the m68k toolchain): a fresh operand sample, drawn
with a seed the calibration did not use, is measured instruction by instruction
and the ieee32 model (lb1sf68's code replayed, emulator.formats.ieee32.replay)
is held to it exactly (result, clocks and bus cycles, at 0 and 2 wait states),
with a worst case never below the measured maximum; and lb1sf68 on the 68000
computes what emulator.formats.ieee32 computes, bit for bit.
"""
import numpy as np
import pytest
from numba import njit

from smc68k.emulator import ops
from smc68k.emulator.calibration import sampling
from smc68k.emulator.costs import inline
from smc68k.emulator.formats.ieee32 import costs as ieee32_model
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss import toolchain

REASON = toolchain.missing()
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")
# the ieee32 model runs lb1sf68's own code: it needs the cross toolchain's libgcc
needs_libgcc = pytest.mark.skipif(toolchain.missing(machine=False) is not None,
                                  reason=toolchain.missing(machine=False) or "")

DOC = ieee32_model.load_json()


@pytest.fixture(scope="module")
def TABLE():
    if toolchain.missing(machine=False):
        pytest.skip(toolchain.missing(machine=False))
    return ieee32_model.load_table()
MODELLED = (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.NEG, ops.ABS, ops.CMP, ops.I2F, ops.F2I)
FRESH_SEED = 20240917
ROUTINES = {"add": "__addsf3", "sub": "__subsf3", "mul": "__mulsf3", "div": "__divsf3",
            "cmp": "__cmpsf2", "i2f": "__floatsisf", "f2i": "__fixsfsi", "neg": None, "abs": None}


# ------------------------------------------------------------------ stored tables
def test_provenance():
    prov = DOC["provenance"]
    for pkg in ("binutils-m68k-linux-gnu", "gcc-m68k-linux-gnu", "libgcc-12-dev-m68k-cross"):
        assert prov["packages"][pkg], pkg
    assert prov["machine68k"]
    assert prov["samples"] >= 1000 and isinstance(prov["seed"], int)
    assert prov["generator"].startswith("smc68k calibrate")
    assert any("_fpCCR" in r for r in prov["rewrites"])
    assert any("bsrl" in r for r in prov["rewrites"])
    # how it was made: command, versions, sample counts, seed, date (every table)
    import datetime
    from smc68k.emulator.formats.ffp import costs as ffp_costs
    for doc in (DOC, inline.load_json(), ffp_costs.load_json()):
        p = doc["provenance"]
        assert p["command"].startswith("smc68k calibrate") and p["machine68k"]
        assert p["packages"]["binutils-m68k-linux-gnu"] and p["smc68k"]
        datetime.date.fromisoformat(p["date"])
    assert prov["samples_per_op"] == prov["samples"] and prov["search_steps"] >= 0
    assert set(DOC["ops"]) == {ops.NAMES[o] for o in MODELLED}
    for name, entry in DOC["ops"].items():
        assert entry["routine"] == ROUTINES[name]
        assert entry["wrapper"]["text"] and entry["wrapper"]["cycles"] > 0


@pytest.mark.parametrize("name", sorted(DOC["ops"]))
def test_wcet_covers_every_recorded_measurement(name):
    e = DOC["ops"][name]
    m = e["measured"]
    assert m["min"] <= m["mean"] <= m["max"] <= e["wcet"]
    assert e["worst_case"]["cycles"] <= e["wcet"]
    assert e["model_max_error"] == 0          # the replay equalled the ISS on every sample


@needs_libgcc
@pytest.mark.parametrize("name", sorted(DOC["ops"]))
def test_python_wcet_is_the_tables(name):
    assert ieee32_model.py_wcet(name) == DOC["ops"][name]["wcet"]


def test_table_and_kernels(TABLE):
    assert TABLE.dtype == np.int64
    assert ieee32_model.cycles(TABLE, ops.SINCOS, 0, 0) == -1
    assert ieee32_model.wcet(TABLE, ops.SINCOS) == -1
    assert ieee32_model.cycles(TABLE, ops.IADD, 0, 0) == -1
    with pytest.raises(ConfigError, match="op"):
        ieee32_model.py_cycles("sincos", 0)
    with pytest.raises(ConfigError, match="a_bits"):
        ieee32_model.py_cycles("add", -1, 0)
    # NEG and ABS are inline: a constant
    assert ieee32_model.py_cycles("neg", 0x3F800000) == DOC["ops"]["neg"]["wcet"]


@pytest.mark.parametrize("op", MODELLED, ids=[ops.NAMES[o] for o in MODELLED])
def test_model_stays_within_its_table(TABLE, op):
    a, b = sampling.operands(op, 400, 3)
    da, db = sampling.directed(op)
    a, b = np.concatenate([a, da]), np.concatenate([b, db])
    e = DOC["ops"][ops.NAMES[op]]
    got = np.array([ieee32_model.cycles(TABLE, op, int(x), int(y)) for x, y in zip(a, b)])
    assert got.min() >= e["measured"]["min"] and got.max() <= e["wcet"]
    # the kernel is the call statement plus the routine's replayed clocks
    routine = np.array([max(int(ieee32_model.routine(TABLE, op, int(x), int(y))[1]), 0)
                        for x, y in zip(a, b)])
    assert np.array_equal(got, routine + e["wrapper"]["cycles"])
    assert (routine > 0).all() == (e["routine"] is not None)


@njit(cache=True)
def _step_cost(table, opcodes, a, b):
    total = 0
    for i in range(opcodes.shape[0]):
        total += ieee32_model.cycles(table, opcodes[i], a[i], b[i])
    return total


def test_kernel_runs_inside_numba_with_the_table_as_argument(TABLE):
    opcodes = np.array([ops.ADD, ops.MUL, ops.DIV, ops.CMP, ops.F2I], np.int64)
    a = np.full(5, 0x3FC00000, np.int64)
    b = np.full(5, 0x40200000, np.int64)
    want = sum(ieee32_model.py_cycles(int(o), 0x3FC00000, 0x40200000) for o in opcodes)
    assert _step_cost(TABLE, opcodes, a, b) == want
    # a table passed in is the one used (nothing cached from an earlier table)
    other = ieee32_model.with_wait_states(TABLE, 0)
    assert _step_cost(other, opcodes, a, b) == want
    two = ieee32_model.with_wait_states(TABLE, 2)
    assert _step_cost(two, opcodes, a, b) > want


def test_inline_table():
    arr = inline.load_inline()
    low = inline.load_inline(worst=False)
    doc = inline.load_json()
    from smc68k.emulator.costs.statements import INLINE
    for op in inline.INLINE_OPS:
        e = doc["ops"][ops.NAMES[op]]
        assert e["sequence"] == INLINE[op][0]
        assert arr[op] == e["cycles"] == max(p["cycles"] for p in e["paths"])
        assert 0 < low[op] <= arr[op]
        assert inline.cycles(ops.NAMES[op]) == arr[op]
    assert (arr[list(ops.RUNTIME_OPS)] == -1).all()
    assert arr[ops.IMOV] == 36      # MOVE.L abs.L,abs.L
    with pytest.raises(ConfigError):
        inline.cycles("add")


# ------------------------------------------------------------------ on the ISS
@pytest.fixture(scope="module")
def bench():
    from smc68k.emulator.calibration import measure
    return measure.Bench()


@needs_iss
@pytest.mark.parametrize("op", MODELLED, ids=[ops.NAMES[o] for o in MODELLED])
def test_model_against_a_fresh_iss_sample(bench, TABLE, op):
    e = DOC["ops"][ops.NAMES[op]]
    a, b = sampling.operands(op, 300, FRESH_SEED)
    da, db = sampling.directed(op)
    a, b = np.concatenate([a, da]), np.concatenate([b, db])
    m = bench.run(op, a, b)
    assert set(m.wrapper.tolist()) == {e["wrapper"]["cycles"]}
    model = np.array([ieee32_model.cycles(TABLE, op, int(x), int(y)) for x, y in zip(a, b)])
    bad = np.flatnonzero(model != m.total)
    assert bad.size == 0, [(hex(a[i]), hex(b[i]), int(model[i]), int(m.total[i])) for i in bad[:5]]
    assert m.total.max() <= e["wcet"]


@needs_iss
@pytest.mark.parametrize("wait_states", [0, 2])
@pytest.mark.parametrize("op", MODELLED[:4] + MODELLED[6:],
                         ids=[ops.NAMES[o] for o in MODELLED[:4] + MODELLED[6:]])
def test_replay_is_the_routine_on_the_68000(TABLE, op, wait_states):
    """Result, clocks and bus cycles of the replayed routine equal machine68k's run."""
    from smc68k.emulator.iss import lb1sf68, target
    board = target.Board(lb1sf68.image(), wait_states=wait_states)
    table = ieee32_model.with_wait_states(TABLE, wait_states)
    a, b = sampling.operands(op, 150, FRESH_SEED + 2)
    da, db = sampling.directed(op)
    nargs = 1 if op in (ops.I2F, ops.F2I) else 2
    for x, y in zip(np.concatenate([a, da]).tolist(), np.concatenate([b, db]).tolist()):
        r = board.call(ieee32_model.ROUTINES[op], stack=[x, y][:nargs])
        d0, clocks, reads, writes = ieee32_model.routine(table, op, x, y)
        assert (d0 & 0xFFFFFFFF, clocks, reads, writes) == (r.d0, r.cycles, r.reads, r.writes), \
            (ops.NAMES[op], hex(x), hex(y))


@needs_iss
def test_worst_cases_reproduce(bench, TABLE):
    for name, e in DOC["ops"].items():
        w = e["worst_case"]
        _, routine, wrapper, _ = bench.one(ops.BY_NAME[name], w["a"], w["b"])
        assert routine + wrapper == w["cycles"] <= e["wcet"], name


@needs_iss
def test_inline_sequences_reproduce():
    from smc68k.emulator.calibration.inline import table as calibrate_inline
    fresh = calibrate_inline(log=lambda *_: None)
    assert fresh["ops"] == inline.load_json()["ops"]


def _mismatches(op, a, b, got):
    from smc68k.emulator.calibration.ieee32 import compare_results
    n = compare_results(op, a, b, got)
    if not n:
        return ""
    rows = []
    for x, y, g in zip(a, b, got):
        if compare_results(op, [x], [y], [g]):
            rows.append(f"{int(x):#010x},{int(y):#010x}: lb1sf68 {int(g):#010x}")
        if len(rows) == 6:
            break
    return f"{n} of {len(a)} differ from ieee32, e.g. " + "; ".join(rows)


@needs_iss
@pytest.mark.parametrize("op", (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.CMP, ops.I2F, ops.F2I),
                         ids=["add", "sub", "mul", "div", "cmp", "from_int", "to_int"])
def test_ieee32_equals_lb1sf68_bit_for_bit(bench, op):
    """Random words (control-loop magnitudes and arbitrary patterns) and boundary cases."""
    a, b = sampling.operands(op, 300, FRESH_SEED + 1)
    da, db = sampling.directed(op)
    a, b = np.concatenate([a, da]), np.concatenate([b, db])
    m = bench.run(op, a, b)
    msg = _mismatches(op, a, b, m.result)
    if msg:
        pytest.fail(msg)


@needs_iss
def test_ffp_call_statements_reproduce():
    """The statement around each FFP routine, re-measured, equals the stored table."""
    from smc68k.emulator.formats.ffp import costs as ffp_model
    from smc68k.emulator.calibration.ffp import calls_table as calibrate_ffp_calls
    fresh = calibrate_ffp_calls(log=lambda *_: None)
    assert fresh["ops"] == ffp_model.load_json()["ops"]
    for entry in fresh["ops"].values():
        assert 40 <= entry["wrapper_cycles"] <= 120     # a few MOVE.L abs.L and a JSR abs.L


def test_ffp_cost_is_statement_plus_exact_routine():
    from smc68k.emulator.formats.ffp import costs as ffp_model
    from smc68k.emulator.formats import ffp
    from smc68k.emulator.formats.ffp import kernels
    table = ffp_model.load_table()
    a, b = ffp.encode(1.75), ffp.encode(-0.3)
    for op in (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.CMP, ops.NEG, ops.ABS, ops.F2I, ops.SINCOS):
        want = int(table[op]) + int(kernels.cycles_op(op, a, b))
        assert ffp_model.cycles(table, op, a, b) == want > 0
        assert ffp_model.wcet(table, op) >= want


def test_replay_refuses_an_instruction_it_does_not_implement():
    """The interpreter knows only the operations of lb1sf68's image: another one (here
    MULU.W, which lb1sf68 never uses) stops the build with its mnemonic."""
    from types import SimpleNamespace
    from smc68k.emulator.formats.ieee32 import lb1sf68_rows
    listing = "00001000 <f>:\n    1000:\tc2c0           \tmuluw %d0,%d1\n"
    image = SimpleNamespace(data=bytes([0xC2, 0xC0, 0x4E, 0x75]), base=0x1000,
                            writable=0x1004, disassembly=listing)
    with pytest.raises(lb1sf68_rows.UnsupportedInstruction, match="muluw"):
        lb1sf68_rows.build(image)


@needs_iss
def test_worst_case_search_on_the_replay_is_confirmed_on_the_68000(bench, TABLE):
    """A short search from the stored worst pair finds nothing slower than the stored worst
    case, and the pair it returns takes its total on the ISS too."""
    from smc68k.emulator.calibration import search
    for name in ("add", "mul", "i2f"):
        op, e = ops.BY_NAME[name], DOC["ops"][name]
        w = e["worst_case"]
        total, x, y = search.slowest(TABLE, op, [w["a"]], [w["b"]], steps=2000, seed=3,
                                     wide=2000)
        assert total == e["wcet"] == ieee32_model.cycles(TABLE, op, x, y)
        _, routine, wrapper, _ = bench.one(op, x, y)
        assert routine + wrapper == total
