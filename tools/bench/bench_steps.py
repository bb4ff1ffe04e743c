"""The firmware step alone on recorded port readings, in numba: what ``smc68k bench`` times
against the hand-written law (no plant, no loop, no Python per step).

A template: ``execute`` (the executor compiled for one format) is a global that
:func:`emulator.jitcache.specialize` sets in a private copy (:func:`step_job`).
"""
from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["run_readings", "step_job"]


@njit(cache=True)
def run_readings(table, code, rw, iv, inline_cost, acc, enc_slot, tick_slot, counts, ticks):
    """One step per row of ``counts`` (the two ports) and ``ticks``; the total clocks."""
    total = 0
    for n in range(counts.shape[0]):
        iv[enc_slot[0]], iv[enc_slot[1]], iv[tick_slot] = counts[n, 0], counts[n, 1], ticks[n]
        total += execute(table, code, rw, iv, inline_cost, acc)  # noqa: F821
    return total


def step_job(arith: str, counts, ticks):
    """A callable running the paper's firmware step in ``arith`` once per reading (from its
    power-up state each time) and returning the number of steps."""
    from smc68k.emulator import formats
    from smc68k.emulator.executor import executor_for, machine
    from smc68k.emulator.jitcache import specialize
    from smc68k.hostsim.config import Config
    from smc68k.hostsim.simulate import program_for, ranged_program

    cfg, unit = Config(), formats.get(arith)
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
    m = machine(prog, unit)
    iv0 = np.concatenate([m.iv, np.zeros(1, np.int64)])       # a scratch slot for a missing input
    slot = lambda name: prog.inputs.get(name, len(iv0) - 1)  # noqa: E731
    enc = np.array([slot("encoder1"), slot("encoder2")], np.int64)
    tick = np.int64(slot("tick"))
    iv0[enc[0]], iv0[enc[1]], iv0[tick] = counts[0, 0], counts[0, 1], ticks[0]
    prog.power_up(iv0)
    kernel = specialize("smc68k.tools.bench.bench_steps", {"execute": executor_for(unit).execute},
                        unit.jit_key)
    counts = np.ascontiguousarray(counts, np.int64)
    ticks = np.ascontiguousarray(ticks, np.int64)

    def job():
        kernel.run_readings(m.table, m.code, m.rw.copy(), iv0.copy(), m.inline_cost, m.acc,
                            enc, tick, counts, ticks)
        return len(counts)

    job()                                                       # compile / load the cache
    return job
