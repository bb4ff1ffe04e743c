"""``smc68k run --engine iss``: the EPROM image (emulator.rom) in the closed loop on the
instruction-level 68000.

Per timer tick k: the encoder models latch the plant's angles (emulator.peripherals
``encoder_port``, as the emulator's loop); the board (emulator.rom.board) takes the
timer interrupt and runs the handler, which reads the encoder registers, runs the step
and stores the D/A registers; each store changes that joint's voltage at the clock the
ISS executed it (``dac_timing="store"``).  The plant is integrated between those instants
by the emulator loop's own :func:`hostsim.loop_kernel.advance` (hostsim.plant.rk4_advance),
and the next sample is the tick the board's timer raises next.  The run is set up as the
emulator's is (:func:`hostsim.simulate.prepare`) and made a trace the same way
(:meth:`hostsim.trace.Trace.from_run`).

``dac_timing="step-end"`` applies the emulator's law instead: both codes at the end of the
step body (t_k + body clocks / f_clk) and the next sample ``next_tick(body)`` ticks on; with
it the ISS run and the emulator's are the same computation in the same loop, so they can
be compared bit for bit.  The emulator's loop with the interrupt on (``--interrupt on``)
times the EPROM's handler itself (emulator.handler: the interrupt entry, the port reads,
JSR/RTS, each D/A store at its own clock, the background loop's phase): its run equals
the ``"store"`` run bit for bit; ``trace.meta["iss"]`` gives the clocks per sample.
"""
from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np

from smc68k.emulator.errors import ConfigError, require
from smc68k.emulator.iss.target import CPUFault
from smc68k.emulator.peripherals import dac_volts, encoder_port, next_tick
from smc68k.hostsim import loop
from smc68k.hostsim.loop_kernel import advance
from smc68k.hostsim.loop_kernel import diverged as left_bound
from smc68k.hostsim.simulate import Setup, configure, prepare
from smc68k.hostsim.trace import Run, Trace

__all__ = ["simulate_iss", "run_iss", "close_loop", "DAC_TIMINGS"]

DAC_TIMINGS = ("store", "step-end")


def simulate_iss(config=None, *, dac_timing: str = "store", progress=None, **scenario):
    """Run the closed loop with the EPROM image on the ISS; returns a hostsim Trace.

    Parameters
    ----------
    config : Config, optional
        The whole configuration (default: the paper's experiment).
    dac_timing : str
        ``"store"`` (each D/A register changes at the clock of its store) or
        ``"step-end"`` (the emulator's law, for comparison).
    progress : callable, optional
        ``progress(samples_done, samples_total)`` after each sample.
    **scenario
        :class:`hostsim.config.Scenario` fields applied to the config.

    Returns
    -------
    Trace
        ``trace.meta["iss"]`` holds per sample the interrupt's clock, the step's start and
        body, the D/A stores' clocks (from the tick) and the wall time.  A sample's
        ``cycles``: the step body's (``"step-end"``) or the handler's from the interrupt's
        acceptance to ``RTE`` (``"store"``, as the emulator's loop with the interrupt on).
    """
    if dac_timing not in DAC_TIMINGS:
        raise ConfigError("dac_timing", f"one of {', '.join(DAC_TIMINGS)}", dac_timing)
    setup = prepare(configure(config, **scenario))
    return Trace.from_run(setup, run_iss(setup, dac_timing, progress))


def run_iss(setup: Setup, dac_timing: str = "store", progress=None) -> Run:
    """Run ``setup``'s closed loop with its program in the EPROM image on the ISS.

    Parameters
    ----------
    setup : hostsim.simulate.Setup
        What :func:`hostsim.simulate.prepare` set up (without a delay or range logging:
        the ISS times the image's own code).
    dac_timing : str
        One of :data:`DAC_TIMINGS` (see :func:`simulate_iss`).
    progress : callable, optional
        ``progress(samples_done, samples_total)`` after each sample.

    Returns
    -------
    hostsim.trace.Run
        Its ``meta`` holds ``engine`` and the per-sample clocks under ``iss``.
    """
    from smc68k.emulator.rom import build_rom
    from smc68k.emulator.rom.board import RomBoard

    require(setup.delay_of is None and setup.delay_s is None and not setup.log_ranges,
            "delay_of / delay_s / log_ranges", "none on the ISS (it runs the image's own code)",
            (setup.delay_of, setup.delay_s, setup.log_ranges))
    cfg, unit, prog, plant = setup.config, setup.unit, setup.program, setup.plant
    rom = build_rom(prog, unit, cfg.scenario.code_profile, cfg.board)
    t0 = time.perf_counter()
    iss = RomBoard(rom)
    step = rom.step
    table = setup.machine.table
    real_addr = [step.real_address(prog.probes[n][1]) for n in setup.real_probes]
    real_slots = [prog.probes[n][1] for n in setup.real_probes]
    int_addr = [step.int_address(prog.probes[n][1]) for n in setup.int_probes]
    out = loop.new_outputs(plant.n_samples, len(real_addr), len(int_addr), unit.word_dtype,
                           len(plant.x0))
    n_ops = prog.n_ops
    op_sum, op_min = np.zeros(n_ops, np.int64), np.full(n_ops, np.iinfo(np.int64).max)
    op_max = np.zeros(n_ops, np.int64)
    P = cfg.board.budget_cycles
    body_log, start_log = [], []

    def record(n, tick, r):
        if real_addr:           # the format says how its words sit in their variables
            out.real_probes[n] = unit.words_from_memory(
                table, real_slots, [iss.read_long(a) for a in real_addr])
        for i, a in enumerate(int_addr):
            w = iss.read_long(a)
            out.int_probes[n, i] = w - (1 << 32) if w & 0x80000000 else w
        op_sum[:] += r.op
        np.minimum(op_min, r.op, out=op_min)
        np.maximum(op_max, r.op, out=op_max)
        start_log.append(r.step_start - tick * P)
        body_log.append(r.body)

    done = close_loop(iss, plant, cfg.board, out, record, dac_timing, progress)
    if done.fault:
        raise CPUFault(done.fault)
    n, tick, x = done.n, done.tick, done.x
    wall = time.perf_counter() - t0
    acc = SimpleNamespace(op_sum=op_sum, op_min=np.where(n > 0, op_min, 0), op_max=op_max,
                          op_flags=None)
    meta = {"engine": "iss",
            "iss": {"dac_timing": dac_timing, "wall_s": wall,
                    "startup_clocks": iss.startup_clocks, "rom_bytes": len(rom.image.data),
                    "rom_intact": iss.rom_intact(),
                    "step_start": np.array(start_log, np.int64),
                    "body": np.array(body_log, np.int64), **done.log}}
    return Run(out, n, int(tick), done.overruns, x.copy(), done.diverged, acc, meta)


def close_loop(iss, plant, board, out, record, dac_timing: str = "store", progress=None):
    """The closed loop around a board running an image: one timer interrupt per sample.

    Parameters
    ----------
    iss : emulator.rom.board.ImageBoard
        The board after its reset (a RomBoard for ``dac_timing="step-end"``: that law
        needs the step body's clocks).
    plant : hostsim.simulate.PlantSetup
        The plant's world, initial state, substeps and samples.
    board : emulator.peripherals.BoardConfig
        The ports' scales and the timing.
    out : hostsim.loop.Outputs
        The rows to fill (``plant.n_samples`` of them); its probe columns are ``record``'s.
    record : callable
        ``record(n, tick, interrupt)`` after sample ``n``'s interrupt (its probes).
    dac_timing, progress
        As :func:`run_iss`'s.

    Returns
    -------
    types.SimpleNamespace
        ``n`` samples, ``tick`` the next one's, ``overruns``, ``x`` the plant state,
        ``diverged``, ``fault`` (None, or the board's one-line fault: the run stopped
        before sample ``n``'s interrupt finished, the samples before it kept) and ``log``
        (per sample: the interrupt's clock after the tick, ``taken``, the D/A stores',
        ``dac_stores``, and the return to the background loop's, ``end``).
    """
    plants, phase_tick, dist = plant.world
    home = plant.home
    T, f, P = board.period_s, board.clock_hz, board.budget_cycles
    h = T / plant.substeps
    n_ticks = plant.n_samples
    state = loop.new_state(plant.x0, [0.0, 0.0])
    x, v = state.x, state.v
    log = {"taken": [], "dac_stores": [], "end": []}
    tick, n, overruns, phase, diverged, fault = 0, 0, 0, 0, False, None
    while tick < n_ticks:
        while phase + 1 < len(phase_tick) and phase_tick[phase + 1] <= tick:
            phase += 1
        p = plants[phase]
        t_k = tick * T
        for j in range(2):
            out.counts[n, j] = encoder_port(x[j], home[j], board.counts_per_rad,
                                            board.encoder_bits)
        iss.encoders = [int(out.counts[n, 0]), int(out.counts[n, 1])]
        try:
            r = iss.interrupt(tick * P)
        except CPUFault as exc:
            fault = str(exc)
            break
        codes = out.codes[n - 1].copy() if n else np.full(2, -1, np.int64)
        writes = []                        # (seconds, channel, code) in store order
        for clock, ch, code in r.dac:
            codes[ch] = code
            writes.append((t_k + (clock - tick * P) / f, ch, code))
        if dac_timing == "step-end":
            writes = [(t_k + r.body / f, ch, code) for _, ch, code in writes]
            nxt = tick + next_tick(r.body, P)
        else:
            nxt = iss.next_tick()
        out.codes[n] = codes
        # the sample's cycles: the step's (the emulator's law) or the handler's, from the
        # interrupt's acceptance to RTE (the emulator's loop with the interrupt on)
        out.t[n], out.ticks[n] = t_k, tick
        out.cycles[n] = r.body if dac_timing == "step-end" else r.end - r.taken
        out.x[n, :] = x
        record(n, tick, r)
        log["taken"].append(r.taken - tick * P)
        log["dac_stores"].append([c - tick * P for c, _, _ in r.dac])
        log["end"].append(r.end - tick * P)
        if nxt - tick > 1:
            overruns += 1
        t_next = nxt * T
        state.x_prev[:] = x
        t_from, volts = t_k, v.copy()
        for t_w, ch, code in writes:       # each joint's new voltage from its store on
            advance(p, dist, x, volts, t_from, min(t_w, t_next), h)
            volts = volts.copy()
            volts[ch] = dac_volts(code, board.dac_mid, board.dac_volts, board.dac_offset_lsb,
                                  board.dac_gain_error)
            t_from = t_w
        advance(p, dist, x, volts, t_from, t_next, h)
        v[:] = volts
        n += 1
        tick = nxt
        if progress is not None:
            progress(min(tick, n_ticks), n_ticks)
        if left_bound(x):
            x[:] = state.x_prev
            diverged = True
            break
    stores = np.full((n, 2), -1, np.int64)    # a sample that stored one code or none: -1
    for i, row in enumerate(log["dac_stores"]):
        stores[i, :len(row[:2])] = row[:2]
    return SimpleNamespace(n=n, tick=tick, overruns=overruns, x=x, diverged=diverged,
                           fault=fault, log={"taken": np.array(log["taken"], np.int64),
                                             "dac_stores": stores,
                                             "end": np.array(log["end"], np.int64)})
