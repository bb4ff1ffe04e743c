"""Board overheads (emulator.overheads): wait states, the timer interrupt, data logging."""
import random
import subprocess
import sys

import numpy as np
import pytest

from emulator import ops as O

pytest.importorskip("machine68k")


def _ffp_op(op, a, b, ws):
    from emulator.formats import ffp
    from emulator.formats.ffp import unit
    table = unit.UNIT.with_wait_states(unit.UNIT.prepare(), ws)
    n = a if op == O.I2F else 0
    return int(unit.real_op(table, 0, op, a, b, n)[3]) - int(table[op])


@pytest.mark.parametrize("routine", ["add", "sub", "mul", "div", "cmp", "neg", "abs", "i2f",
                                     "f2i", "sincos"])
def test_ffp_routine_clocks_at_one_wait_state_equal_the_iss(routine):
    from emulator.iss import target, toolchain
    from tools import verify_ffp as V
    img = toolchain.assemble([str(p) for p in V.sources()])
    board = target.Board(img, wait_states=1)
    rng = random.Random(f"ws:{routine}")
    op = O.BY_NAME[routine]
    for _ in range(150):
        a, b = V.typical_operands(routine, rng)
        r = board.call(V.SYMBOLS[routine], d=[a & 0xFFFFFFFF, b & 0xFFFFFFFF])
        assert _ffp_op(op, a & 0xFFFFFFFF if op != O.I2F else a, b & 0xFFFFFFFF, 1) == r.cycles


def test_zero_wait_states_change_nothing():
    from emulator.formats.ffp import unit
    t0 = unit.UNIT.prepare()
    assert np.array_equal(unit.UNIT.with_wait_states(t0, 0), t0)
    from hostsim.simulate import simulate
    a = simulate(duration_s=0.3)
    from emulator.peripherals import BoardConfig
    from hostsim.config import Config
    b = simulate(Config(board=BoardConfig(wait_states=0, interrupt=False, logging=0)),
                 duration_s=0.3)
    assert np.array_equal(a.cycles, b.cycles) and np.array_equal(a.codes, b.codes)
    assert a.meta["overheads"]["worst"] == 0


def test_logging_cycles_equal_the_iss():
    from emulator import overheads
    from tools import bus_counts
    for n in (1, 6):
        for wrap in (False, True):
            for ws in (0, 1):
                r = bus_counts.log_run(n, wrap, ws)
                assert overheads.logging_cycles(n, ws, wrap) == r.cycles - 16 - 4 * ws


def test_interrupt_entry_text_equals_the_iss():
    from emulator import overheads
    from emulator.iss import target, toolchain
    src = ("\t.text\n\t.globl isr_t\nisr_t:\n" + "".join(f"\t{p.strip()}\n" for p in
                                                   overheads.ISR_ENTRY.split(";"))
           + "\tlea 16(sp),sp\n\trts\n\t.data\ntimer_tsr:\t.long 0\n")   # drop the saves
    img = toolchain.assemble([("t.s", src)])
    t = bus_counts_table()["isr_entry"]
    for ws in (0, 1):
        r = target.Board(img, wait_states=ws).call("isr_t")
        # less the harness's LEA d16(An) 8(2/0) and RTS 16(4/0)
        assert r.cycles - 24 - 6 * ws == t["clocks"] + ws * t["bus"]


def bus_counts_table():
    from emulator.costs import bus_counts
    return bus_counts.load()["overheads"]


@pytest.mark.parametrize("args", [["--wait-states", "16"], ["--logging", "-1"],
                                  ["--interrupt", "maybe"]])
def test_cli_errors_exit_2_one_line(args):
    p = subprocess.run([sys.executable, "-m", "tools.cli", "budget", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1
