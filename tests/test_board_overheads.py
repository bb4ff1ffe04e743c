"""Board overheads (emulator.overheads): wait states, the timer interrupt, data logging."""
import random
import subprocess
import sys

import numpy as np
import pytest

from smc68k.emulator import ops as O

pytest.importorskip("machine68k")


def _ffp_op(op, a, b, ws):
    from smc68k.emulator.formats import ffp
    from smc68k.emulator.formats.ffp import unit
    table = unit.UNIT.with_wait_states(unit.UNIT.prepare(), ws)
    n = a if op == O.I2F else 0
    return int(unit.real_op(table, 0, op, a, b, n)[3]) - int(table[op])


@pytest.mark.parametrize("routine", ["add", "sub", "mul", "div", "cmp", "neg", "abs", "i2f",
                                     "f2i", "sincos"])
def test_ffp_routine_clocks_at_one_wait_state_equal_the_iss(routine):
    from smc68k.emulator.iss import target, toolchain
    from smc68k.tools.checks import verify_ffp as V
    img = toolchain.assemble([str(p) for p in V.sources()])
    board = target.Board(img, wait_states=1)
    rng = random.Random(f"ws:{routine}")
    op = O.BY_NAME[routine]
    for _ in range(150):
        a, b = V.typical_operands(routine, rng)
        r = board.call(V.SYMBOLS[routine], d=[a & 0xFFFFFFFF, b & 0xFFFFFFFF])
        assert _ffp_op(op, a & 0xFFFFFFFF if op != O.I2F else a, b & 0xFFFFFFFF, 1) == r.cycles


def test_zero_wait_states_change_nothing():
    from smc68k.emulator.formats.ffp import unit
    t0 = unit.UNIT.prepare()
    assert np.array_equal(unit.UNIT.with_wait_states(t0, 0), t0)
    from smc68k.hostsim.simulate import simulate
    a = simulate(duration_s=0.3)
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.hostsim.config import Config
    b = simulate(Config(board=BoardConfig(wait_states=0, interrupt=False, logging=0)),
                 duration_s=0.3)
    assert np.array_equal(a.cycles, b.cycles) and np.array_equal(a.codes, b.codes)
    assert a.meta["overheads"]["worst"] == 0


def test_logging_cycles_equal_the_iss():
    from smc68k.emulator import overheads
    from smc68k.tools.calibration import bus_counts
    for n in (1, 6):
        for wrap in (False, True):
            for ws in (0, 1, 3):        # 3: bus cycles times the wait states, not added once
                r = bus_counts.log_run(n, wrap, ws)
                assert overheads.logging_cycles(n, ws, wrap) == r.cycles - 16 - 4 * ws


def test_interrupt_entry_text_equals_the_iss():
    from smc68k.emulator import overheads
    from smc68k.emulator.iss import target, toolchain
    src = ("\t.text\n\t.globl isr_t\nisr_t:\n" + "".join(f"\t{p.strip()}\n" for p in
                                                   overheads.ISR_ENTRY.split(";"))
           + "\tlea 16(sp),sp\n\trts\n\t.data\ntimer_tsr:\t.long 0\n")   # drop the saves
    img = toolchain.assemble([("t.s", src)])
    t = bus_counts_table()["isr_entry"]
    for ws in (0, 1, 3):
        r = target.Board(img, wait_states=ws).call("isr_t")
        # less the harness's LEA d16(An) 8(2/0) and RTS 16(4/0)
        assert r.cycles - 24 - 6 * ws == t["clocks"] + ws * t["bus"]


def bus_counts_table():
    from smc68k.emulator.costs import bus_counts
    return bus_counts.load()["overheads"]


@pytest.mark.parametrize("args", [["--wait-states", "16"], ["--logging", "-1"],
                                  ["--interrupt", "maybe"]])
def test_cli_errors_exit_2_one_line(args):
    p = subprocess.run([sys.executable, "-m", "smc68k", "budget", *args],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1


def _board(**kw):
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.hostsim.config import Config
    return Config(board=BoardConfig(**kw))


def _program(cfg):
    from smc68k.emulator import formats
    from smc68k.emulator.costs import profiles
    from smc68k.hostsim.simulate import program_for
    unit = formats.get(cfg.scenario.arith)
    return profiles.attach(program_for(cfg.firmware, cfg.board, unit.capabilities),
                           cfg.scenario.code_profile)


def test_the_handler_delays_the_writes_and_the_exit_and_logging_do_not():
    from dataclasses import replace

    from smc68k.emulator import overheads
    from smc68k.hostsim.simulate import simulate
    base = simulate(duration_s=0.1)
    cfg = _board(interrupt=True, logging=6)
    run = simulate(cfg, duration_s=0.1)
    h = overheads.handler_cycles(cfg.board, _program(cfg))
    entry, leave, log, wrap, depth, first, *_ = (
        int(v) for v in overheads.loop_overheads(cfg.board, _program(cfg)))
    # Table 8-14's entry and ISR_ENTRY up to the flag's clear; the ports, JSR after it
    assert h["clear"] == 44 + 60 and h["exit"] == leave == 64
    assert h["pre"] == entry > h["clear"] and first == h["pre_first"] > entry
    assert depth == overheads.LOG_BYTES // 24
    # the first step reads the same ports: its cycles are the step's plus every overhead
    assert run.cycles[0] == base.cycles[0] + first + h["dac1"] + h["dac2"] + leave + log
    # the first D/A1 store: the interrupt at the idle loop's first BRA.S boundary after
    # tick 0, the handler's prologue, the step, RTS and the store.  A run with its write
    # fixed there has the plant (hence the next readings) of the handler's run: logging
    # and exit do not move the writes
    taken = h["idle_start"] + -(h["idle_start"] // h["idle"]) * h["idle"]
    d1 = (taken + first + base.cycles[0] + h["dac1"]) / cfg.board.clock_hz
    only_entry = simulate(replace(cfg, board=replace(cfg.board, logging=0)), duration_s=0.1,
                          delay_s=d1)
    fixed = simulate(cfg, duration_s=0.1, delay_s=d1)
    assert np.array_equal(only_entry.counts, fixed.counts)
    assert np.array_equal(run.counts[:2], fixed.counts[:2])


def test_the_log_buffer_wraps_once_per_depth():
    from smc68k.emulator import overheads
    cfg = _board(logging=6)
    per = overheads.sample_overheads(cfg.board, 3 * overheads.LOG_BYTES // 24, _program(cfg))
    depth = overheads.LOG_BYTES // 24
    assert per[depth - 1] - per[0] == overheads.logging_cycles(6, 0, True) - overheads.logging_cycles(6)
    assert (np.flatnonzero(per != per[0]) == np.arange(depth - 1, 3 * depth, depth)).all()


def test_overheads_are_in_the_trace_cycles_and_the_budget_counts_them_once():
    from smc68k.hostsim.simulate import simulate
    from smc68k.tools.reports.budget import budget_report
    t = simulate(_board(interrupt=True, logging=2), duration_s=0.2)
    d = budget_report(profiled=None, trace=t).data
    assert d["observed"]["max"] == int(t.cycles.max())
    assert d["observed"]["mean"] == pytest.approx(float(t.cycles.mean()))


@pytest.mark.parametrize("arith", ["ieee32", "fixed"])
def test_wait_states_are_priced_in_every_68000_format(arith):
    from smc68k.hostsim.simulate import simulate
    a = simulate(_board(), duration_s=0.1, arith=arith)
    b = simulate(_board(wait_states=1), duration_s=0.1, arith=arith)
    assert b.cycles[0] > a.cycles[0]
    assert b.op_cycles.mean.sum() > a.op_cycles.mean.sum()


def test_the_delay_of_machine_has_the_boards_wait_states():
    from smc68k.hostsim.simulate import simulate
    a = simulate(_board(), duration_s=0.2, arith="float64", delay_of="ffp")
    b = simulate(_board(wait_states=1), duration_s=0.2, arith="float64", delay_of="ffp")
    assert not np.array_equal(a.counts, b.counts)


def test_describe_names_every_overhead():
    from smc68k.emulator import overheads
    text = overheads.describe(_board(wait_states=2, interrupt=True, logging=3).board)
    assert "2 wait state(s)" in text and "RTE" in text and "logging 3 value(s)" in text
    assert overheads.describe(_board().board).endswith("timer interrupt off; logging off")


def test_a_format_without_a_bus_model_is_refused_with_wait_states():
    from smc68k.emulator import overheads
    from smc68k.emulator.errors import ConfigError
    from smc68k.emulator.formats.unit import WordFormat

    class NoBus(WordFormat):
        name = "nobus"
        timed = True
    with pytest.raises(ConfigError, match="wait_states"):
        overheads._check_priced(NoBus(), 1)


def test_the_numba_cache_key_follows_the_ffp_bus_table(tmp_path, monkeypatch):
    import shutil

    from smc68k.emulator import jitcache
    root = tmp_path / "tree"
    for pkg in jitcache._PACKAGES:
        (root / pkg).mkdir(parents=True)
    table = root / "emulator" / "ffp_bus.json"
    table.write_text('{"blocks": {}}')
    monkeypatch.setattr(jitcache, "_ROOT", str(root))
    before = jitcache.source_hash()
    table.write_text('{"blocks": {"addsub.HEAD": 3}}')
    assert jitcache.source_hash() != before
    shutil.rmtree(root)
