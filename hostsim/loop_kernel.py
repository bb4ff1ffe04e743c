"""The closed loop's kernel, compiled once per number format (see :func:`hostsim.loop.loop_for`).

A template: ``execute`` (the executor compiled for the format) and
``execute_timer`` (the executor of the format whose computation time the run
takes, see ``timing``) are globals that :func:`emulator.jitcache.specialize`
sets in a private copy of this module.

Each timer tick k (time t_k = k·T):
1. the encoder ports latch the plant's angles (counts modulo 2^encoder_bits);
2. the firmware step runs on the emulated 68000 and takes ``cycles``;
3. the D/A codes are written at t_k + cycles / f_clk: until then the plant
   keeps the previous voltages (ARCHITECTURE.md, "One sample period");
4. if the step was longer than the period, the ticks inside it are missed and
   the next sample is the first tick after the computation ends (an overrun).

``cycles`` in 3. and 4. is the step's own unless ``timing`` (:class:`hostsim.loop.Timing`)
says otherwise: ``DELAY_OF`` runs another format's program on the same port readings in
lockstep and takes its cycles; ``DELAY_FIXED`` takes a given number of cycles.

The board's overheads (emulator.overheads, all 0 when off) in the order the handler runs
them: the timer interrupt's entry (exception processing, register saves) comes before
the step, so it delays the D/A write; the data logging and the handler's exit
(restores, ``RTE``) come after the write, so they keep the processor busy (they count
towards an overrun and towards the sample's ``cycles``) without moving the write.
``DELAY_FIXED`` replaces the whole time from the tick to the write, entry included.

With the interrupt on (``idle_bra`` > 0) the handler is the EPROM's (emulator.handler) and
the sample is timed as the ISS runs it (hostsim/iss_loop.py, store timing): the interrupt
is taken at the first ``BRA.S`` boundary of the background loop at or after the tick,
counted from the clock the previous ``RTE`` returned there (at once if the tick came
before); D/A1 changes at the end of its store, D/A2 at the end of its own, so the plant's
interval is integrated in three pieces; the next sample is the tick pending when ``RTE``
returns (one after the timer's flag was cleared) or the next one.  ``cycles`` is the
handler's time from the interrupt's acceptance to ``RTE``.
"""

import numpy as np
from numba import njit

from smc68k.emulator.peripherals import dac_volts as dac_output, encoder_port, next_tick, periods_to_reach
from smc68k.emulator.program import latched
from smc68k.hostsim.plant import rk4_advance

__all__ = ["closed_loop", "advance", "diverged", "OK", "DIVERGED", "FULL", "DIVERGENCE_BOUND",
           "OWN", "DELAY_OF", "DELAY_FIXED", "TICK", "N", "OVERRUNS", "PHASE", "POWERED", "IDLE"]

OK, DIVERGED, FULL = 0, 1, 2      # FULL: the chunk's stop tick or the output rows reached
DIVERGENCE_BOUND = 1e6   # |angle| (rad) or |speed| (rad/s) beyond which the plant has diverged
OWN, DELAY_OF, DELAY_FIXED = 0, 1, 2   # Timing.mode: whose cycles delay the D/A write
# LoopState.counters
TICK, N, OVERRUNS, PHASE, POWERED, IDLE = range(6)


@njit(cache=True)
def advance(p, dist, x, v, t0, t1, h):
    """RK4 from t0 to t1 in equal steps no longer than h (nothing for an empty interval).

    ``p``: the plant's parameter vector, ``dist`` the disturbance, ``x`` the state (advanced
    in place), ``v`` the D/A voltages held over the interval.
    """
    if t1 > t0:
        rk4_advance(p, dist, x, v, t0, t1, max(1, periods_to_reach(t1 - t0, h)))


@njit(cache=True)
def diverged(x):
    """The plant state ``x`` has an angle or speed beyond DIVERGENCE_BOUND (or not finite)."""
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
    # the records' fields in locals: read once per call, not once per sample
    table, code, rw, iv, inline_cost, acc = (machine.table, machine.code, machine.rw, machine.iv,
                                             machine.inline_cost, machine.acc)
    enc_slot, tick_slot, dac_slot = ports.enc_slot, ports.tick_slot, ports.dac_slot
    latch_dst, latch_src, latch_bits = ports.latch_dst, ports.latch_src, ports.latch_bits
    real_probe, int_probe = ports.real_probe, ports.int_probe
    plants, phase_tick, dist = world.plants, world.phase_tick, world.dist
    home, counts_per_rad = board.home, board.counts_per_rad
    dac_mid, dac_volts = board.dac_mid, board.dac_volts
    encoder_bits, dac_offset, dac_gain = board.encoder_bits, board.dac_offset_lsb, board.dac_gain_error
    period_s, budget_cycles, clock_hz = board.period_s, board.budget_cycles, board.clock_hz
    irq_entry, irq_exit = board.irq_entry, board.irq_exit
    log_cycles, log_wrap, log_depth = board.log_cycles, board.log_wrap, board.log_depth
    irq_first, irq_clear, idle_bra = board.irq_first, board.irq_clear, board.idle_bra
    dac1_after, dac2_after = board.dac1_after, board.dac2_after
    o_t, o_ticks, o_x, o_counts, o_codes, o_cycles, o_rp, o_ip = out
    tm, tp, timing_mode = timing.machine, timing.ports, timing.mode
    h = period_s / board.substeps
    c = state.counters
    x, v, x_prev = state.x, state.v, state.x_prev
    v_new = np.zeros(2)
    v_one = np.zeros(2)
    # the counters live in locals while the loop runs (an array would be reloaded at every
    # use, since the kernel's other stores might alias it) and go back on every exit
    tick, n, overruns, phase, powered = c[TICK], c[N], c[OVERRUNS], c[PHASE], c[POWERED]
    idle = c[IDLE]
    rows = o_t.shape[0]
    status = OK
    while tick < stop_tick:
        if n >= rows:
            status = FULL
            break
        while phase + 1 < phase_tick.shape[0] and phase_tick[phase + 1] <= tick:
            phase += 1
        p = plants[phase]
        t_k = tick * period_s
        for j in range(2):
            o_counts[n, j] = encoder_port(x[j], home[j], counts_per_rad, encoder_bits)
            iv[enc_slot[j]] = o_counts[n, j]
        iv[tick_slot] = tick
        first = powered == 0
        if timing_mode == DELAY_OF:                        # the other program, same readings
            for j in range(2):
                tm.iv[tp.enc_slot[j]] = o_counts[n, j]
            tm.iv[tp.tick_slot] = tick
        if powered == 0:
            for i in range(latch_dst.shape[0]):     # power-up (Program.power_up)
                iv[latch_dst[i]] = latched(iv[latch_src[i]], latch_bits[i])
            if timing_mode == DELAY_OF:
                for i in range(tp.latch_dst.shape[0]):
                    tm.iv[tp.latch_dst[i]] = latched(tm.iv[tp.latch_src[i]], tp.latch_bits[i])
            powered = 1
        cycles = execute(table, code, rw, iv, inline_cost, acc)  # noqa: F821
        delay = irq_entry + cycles
        if timing_mode == DELAY_OF:
            delay = irq_entry + execute_timer(tm.table, tm.code, tm.rw, tm.iv,  # noqa: F821
                                              tm.inline_cost, tm.acc)
        elif timing_mode == DELAY_FIXED:
            delay = timing.cycles
        after = irq_exit                  # after the D/A write: logging, then the exit
        if log_depth > 0:
            after += log_cycles
            if (n + 1) % log_depth == 0:  # the ring buffer's pointer reaches its end
                after += log_wrap
        for j in range(2):
            o_codes[n, j] = iv[dac_slot[j]]
            v_new[j] = dac_output(iv[dac_slot[j]], dac_mid, dac_volts, dac_offset, dac_gain)
        for i in range(real_probe.shape[0]):
            o_rp[n, i] = rw[real_probe[i]]
        for i in range(int_probe.shape[0]):
            o_ip[n, i] = iv[int_probe[i]]
        o_t[n] = t_k
        o_ticks[n] = tick
        if idle_bra > 0:                  # the EPROM's handler, as the ISS runs it
            tc = tick * budget_cycles
            if first:
                idle = board.idle_start
            taken = idle + (tc - idle + idle_bra - 1) // idle_bra * idle_bra if idle < tc else idle
            body = delay - irq_entry
            w1 = taken + (irq_first if first else irq_entry) + body + dac1_after
            if timing_mode == DELAY_FIXED:
                w1 = tc + timing.cycles
            w2 = w1 + dac2_after
            idle = w2 + after
            o_cycles[n] = idle - taken
            cleared = taken + irq_clear
            nxt = idle // budget_cycles
            if (cleared // budget_cycles + 1) * budget_cycles > idle:
                nxt += 1                  # no tick pending at RTE: the next one
            step = nxt - tick
            t_next = nxt * period_s
            t_1 = t_k + (w1 - tc) / clock_hz
            t_2 = t_k + (w2 - tc) / clock_hz
        else:                             # both D/A codes at once, when the step ends
            o_cycles[n] = irq_entry + cycles + after
            step = next_tick(delay + after, budget_cycles)
            t_next = (tick + step) * period_s
            t_1 = t_2 = t_k + delay / clock_hz
        if step > 1:
            overruns += 1
        o_x[n, :] = x
        x_prev[:] = x
        # the old volts until D/A1 lands, D/A1's new one with D/A2's old until D/A2 lands
        # (an empty interval when both land together), then both new ones
        v_one[0], v_one[1] = v_new[0], v[1]
        advance(p, dist, x, v, t_k, min(t_1, t_next), h)
        advance(p, dist, x, v_one, t_1, min(t_2, t_next), h)
        advance(p, dist, x, v_new, t_2, t_next, h)
        v[:] = v_new
        n += 1
        tick += step
        if diverged(x):
            x[:] = x_prev
            status = DIVERGED
            break
    c[TICK], c[N], c[OVERRUNS], c[PHASE], c[POWERED] = tick, n, overruns, phase, powered
    c[IDLE] = idle
    return status
