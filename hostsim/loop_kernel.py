"""The closed loop's kernel, compiled once per number format (see :func:`hostsim.loop.loop_for`).

A template: ``execute`` (the executor compiled for the format) and
``execute_timer`` (the executor of the format whose computation time the run
takes, see ``timing``) are globals that :func:`emulator.jitcache.specialize`
sets in a private copy of this module.

Each timer tick k (time t_k = k·T):
1. the encoder ports latch the plant's angles (16-bit counts);
2. the firmware step runs on the emulated 68000 and takes ``cycles``;
3. the D/A codes are written at t_k + cycles / f_clk: until then the plant
   keeps the previous voltages (ARCHITECTURE.md, "One sample period");
4. if the step was longer than the period, the ticks inside it are missed and
   the next sample is the first tick after the computation ends (an overrun).

``cycles`` in 3. and 4. is the step's own unless ``timing`` (:class:`hostsim.loop.Timing`)
says otherwise: ``DELAY_OF`` runs another format's program on the same port readings in
lockstep and takes its cycles; ``DELAY_FIXED`` takes a given number of cycles.
"""
import math

import numpy as np
from numba import njit

from emulator.peripherals import dac12_volts, encoder16, next_tick
from emulator.program import latched
from hostsim.plant import rk4_advance

__all__ = ["closed_loop", "OK", "DIVERGED", "FULL", "DIVERGENCE_BOUND", "OWN", "DELAY_OF",
           "DELAY_FIXED"]

OK, DIVERGED, FULL = 0, 1, 2      # FULL: the chunk's stop tick or the output rows reached
DIVERGENCE_BOUND = 1e6   # |angle| (rad) or |speed| (rad/s) beyond which the plant has diverged
OWN, DELAY_OF, DELAY_FIXED = 0, 1, 2   # Timing.mode: whose cycles delay the D/A write
# LoopState.counters
TICK, N, OVERRUNS, PHASE, POWERED = range(5)


@njit(cache=True)
def _advance(p, dist, x, v, t0, t1, h):
    """RK4 from t0 to t1 in equal steps no longer than h (nothing for an empty interval)."""
    if t1 > t0:
        n = max(1, int(math.ceil((t1 - t0) / h - 1e-9)))
        rk4_advance(p, dist, x, v, t0, t1, n)


@njit(cache=True)
def _diverged(x):
    for i in range(4):
        if not (abs(x[i]) < DIVERGENCE_BOUND):    # catches NaN and inf too
            return True
    return False


@njit(cache=True)
def closed_loop(machine, ports, world, board, out, state, stop_tick, timing):
    """Run samples from ``state`` until tick ``stop_tick`` (or the output rows are full).

    ``machine``: :class:`hostsim.loop.MachineRec` (the format's table, the program,
    its slots and accumulators); ``ports``, ``world``, ``board``, ``out``, ``state``:
    the records of :mod:`hostsim.loop`; ``timing``: whose cycles time the D/A write
    (:class:`hostsim.loop.Timing`).  Writes one row of ``out`` per sample and
    advances ``state`` (plant state, held voltages, counters), so a run can go on
    in chunks.  Returns OK at ``stop_tick``, FULL when ``out`` has no row left,
    DIVERGED when the plant left the bound (``state.x`` is then the last finite
    state: the one at the last sample).
    """
    h = board.period_s / board.substeps
    c = state.counters
    x, v, x_prev = state.x, state.v, state.x_prev
    v_new = np.zeros(2)
    # the counters live in locals while the loop runs (an array would be reloaded at every
    # use, since the kernel's other stores might alias it) and go back on every exit
    tick, n, overruns, phase, powered = c[TICK], c[N], c[OVERRUNS], c[PHASE], c[POWERED]
    rows = out.t.shape[0]
    status = OK
    while tick < stop_tick:
        if n >= rows:
            status = FULL
            break
        while phase + 1 < world.phase_tick.shape[0] and world.phase_tick[phase + 1] <= tick:
            phase += 1
        p = world.plants[phase]
        t_k = tick * board.period_s
        for j in range(2):
            out.counts[n, j] = encoder16(x[j], board.home[j], board.counts_per_rad)
            machine.iv[ports.enc_slot[j]] = out.counts[n, j]
        machine.iv[ports.tick_slot] = tick
        tm, tp = timing.machine, timing.ports
        if timing.mode == DELAY_OF:                        # the other program, same readings
            for j in range(2):
                tm.iv[tp.enc_slot[j]] = out.counts[n, j]
            tm.iv[tp.tick_slot] = tick
        if powered == 0:
            for i in range(ports.latch_dst.shape[0]):     # power-up (Program.power_up)
                machine.iv[ports.latch_dst[i]] = latched(machine.iv[ports.latch_src[i]],
                                                         ports.latch_bits[i])
            if timing.mode == DELAY_OF:
                for i in range(tp.latch_dst.shape[0]):
                    tm.iv[tp.latch_dst[i]] = latched(tm.iv[tp.latch_src[i]], tp.latch_bits[i])
            powered = 1
        cycles = execute(machine.table, machine.code, machine.rw, machine.iv,  # noqa: F821
                         machine.inline_cost, machine.acc)
        delay = cycles
        if timing.mode == DELAY_OF:
            delay = execute_timer(tm.table, tm.code, tm.rw, tm.iv,  # noqa: F821
                                  tm.inline_cost, tm.acc)
        elif timing.mode == DELAY_FIXED:
            delay = timing.cycles
        for j in range(2):
            out.codes[n, j] = machine.iv[ports.dac_slot[j]]
            v_new[j] = dac12_volts(machine.iv[ports.dac_slot[j]], board.dac_mid, board.dac_volts)
        for i in range(ports.real_probe.shape[0]):
            out.real_probes[n, i] = machine.rw[ports.real_probe[i]]
        for i in range(ports.int_probe.shape[0]):
            out.int_probes[n, i] = machine.iv[ports.int_probe[i]]
        out.t[n] = t_k
        out.ticks[n] = tick
        out.cycles[n] = cycles
        out.x[n, :] = x
        step = next_tick(delay, board.budget_cycles)
        if step > 1:
            overruns += 1
        t_write = t_k + delay / board.clock_hz
        t_next = (tick + step) * board.period_s
        x_prev[:] = x
        _advance(p, world.dist, x, v, t_k, min(t_write, t_next), h)
        _advance(p, world.dist, x, v_new, t_write, t_next, h)
        v[:] = v_new
        n += 1
        tick += step
        if _diverged(x):
            x[:] = x_prev
            status = DIVERGED
            break
    c[TICK], c[N], c[OVERRUNS], c[PHASE], c[POWERED] = tick, n, overruns, phase, powered
    return status
