"""``simulate(config) -> Trace``: the paper's experiment (or any firmware) in the loop, as one function."""
from __future__ import annotations

from dataclasses import asdict, fields, replace
from functools import lru_cache

import numpy as np

import firmware as firmware_pkg
from emulator import formats, overheads
from emulator.costs import profiles
from emulator.errors import ConfigError
from emulator.executor import machine
from emulator.firmware_api import TRACKING_PROBES, build
from hostsim import loop, ranges
from firmware.config import ModelMismatch
from hostsim.config import Config, Scenario
from hostsim.drive import N_STATE_ELECTRIC, plant_vector
from hostsim.stepsize import numerical_instability, stable_substeps
from hostsim.trace import OpCycles, Trace

__all__ = ["simulate", "program_for", "log_ranges", "ranged_program", "CHUNK_SAMPLES"]

CHUNK_SAMPLES = 2000    # samples per call of the loop kernel (progress is reported between)
MAX_DELAY_PERIODS = 100  # the largest --delay-s, in sample periods


@lru_cache(maxsize=32)
def program_for(firmware, board, capabilities=frozenset()):
    """The traced firmware step (traced once per firmware, board and format capabilities)."""
    return build(firmware, board, frozenset(capabilities))


def log_ranges(configs):
    """``(program, max_abs, traces)``: the largest magnitude of every real slot over the
    float64 runs of ``configs`` (one firmware and board, :func:`hostsim.ranges.scenario_configs`)."""
    program, max_abs, traces = None, None, []
    for c in configs:
        tr = simulate(c, log_ranges=True)
        p = tr.program
        m = np.abs(p.real_range).max(axis=1)
        if program is None:
            program, max_abs = p, m
        elif p.fingerprint() != program.fingerprint():
            raise ConfigError("scenarios", "scenarios of one program (the same firmware and "
                                           "board)", c.scenario)
        else:
            max_abs = np.maximum(max_abs, m)
        traces.append(tr)
    return program, max_abs, traces


def ranged_program(cfg, unit, program):
    """``program`` with the float64 ranges of the default scenarios, if ``unit`` asks for
    them (a fixed-point format), computed once per configuration (:mod:`hostsim.ranges`)."""
    return ranges.attach(cfg, unit, program, log_ranges)


def _plant_phases(cfg: Config):
    """Plant parameter vectors and the tick from which each holds (payload changes)."""
    sc, T = cfg.scenario, cfg.board.period_s
    kgs = [sc.payload_kg] + [kg for _, kg in sc.payload_changes]
    ticks = [0] + [int(np.ceil(t / T - 1e-9)) for t, _ in sc.payload_changes]
    plants = np.array([plant_vector(cfg.arm.with_payload(kg), cfg.drive, cfg.board.gear)
                       for kg in kgs])
    return plants, np.array(ticks, np.int64)


def _config(config, firmware, scenario) -> Config:
    cfg = config if config is not None else Config()
    unknown = set(scenario) - {f.name for f in fields(Scenario)}
    if unknown:
        raise ConfigError(", ".join(sorted(unknown)),
                          f"a Scenario field ({', '.join(f.name for f in fields(Scenario))})")
    if scenario:
        cfg = replace(cfg, scenario=replace(cfg.scenario, **scenario))
    if firmware is not None:
        cfg = replace(cfg, firmware=firmware_pkg.get(firmware))
    return cfg


def simulate(config: Config | None = None, *, firmware=None, log_ranges: bool = False,
             progress=None, delay_of=None, delay_s=None, **scenario) -> Trace:
    """Run the closed loop.

    Parameters
    ----------
    config : Config, optional
        The whole configuration (default: the paper's experiment).
    firmware : str or firmware, optional
        Replaces ``config.firmware``: ``"smc"``, ``"pd"``, ``"MODULE:FUNCTION"`` or an
        object of the firmware interface (emulator.firmware_api).
    log_ranges : bool
        Record every slot's min and max over the run (``trace.program.real_range``).
    progress : callable, optional
        ``progress(samples_done, samples_total)`` between chunks of the loop.
    delay_of : str, optional
        Write the D/A codes after the computation time of this format instead of the
        run's own: its program runs on the same port readings in lockstep, and its cycles
        at each step delay the write (and decide the overruns).  The run's arithmetic and
        its ``cycles`` stay its own.
    delay_s : float, optional
        Write the D/A codes this many seconds after each sample instead (rounded to
        whole clocks; 0: no computation delay).  Not with ``delay_of``.
    **scenario
        :class:`Scenario` fields applied to the config, e.g. ``payload_kg=0.0,
        duration_s=4.0, arith="ieee32"``.

    Returns
    -------
    Trace
        The run; it stops early, with ``trace.status`` saying when and why, if the
        plant diverges, and keeps the samples up to then.
    """
    cfg = _config(config, firmware, scenario)
    world_meta = cfg.world()
    if cfg.model != ModelMismatch():          # the controller's model apart from the plant
        cfg = replace(cfg, firmware=cfg.controller(), model=ModelMismatch())
    sc, board = cfg.scenario, cfg.board
    unit = formats.get(sc.arith)
    timer = _timer(cfg, delay_of, delay_s)
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, board, unit.capabilities))
    prog = profiles.attach(prog, sc.code_profile)        # priced as the code profile's texts
    cfg.check_trace_memory(len(prog.probes))
    m = machine(prog, unit, ranges=log_ranges)
    overheads.apply_wait_states(m, board.wait_states)          # board overheads (emulator.overheads)

    real_names = [n for n, (kind, _) in prog.probes.items() if kind == "real"]
    int_names = [n for n, (kind, _) in prog.probes.items() if kind != "real"]
    ports = _ports(prog, m, real_names, int_names)
    plants, phase_tick = _plant_phases(cfg)
    home = np.array(cfg.firmware.home, dtype=float)
    world = loop.World(plants, phase_tick, np.asarray(sc.disturbance, dtype=float))
    substeps = _substeps(cfg)
    lboard = loop.LoopBoard(home, float(board.counts_per_rad), np.int64(board.dac_mid),
                            float(board.dac_volts), float(board.period_s),
                            np.int64(board.budget_cycles), float(board.clock_hz),
                            np.int64(substeps), np.int64(board.encoder_bits),
                            float(board.dac_offset_lsb), float(board.dac_gain_error),
                            *overheads.loop_overheads(board, prog))
    n_ticks = cfg.n_samples()
    x0 = [home[0] + sc.initial_offset[0], home[1] + sc.initial_offset[1], 0.0, 0.0]
    if cfg.drive.electrics:
        x0 += [0.0, 0.0]                                       # the armature currents
    out = loop.new_outputs(n_ticks, len(real_names), len(int_names), unit.word_dtype, len(x0))
    state = loop.new_state(x0, [0.0, 0.0])             # power-up: 0 V until the first write
    rec = loop.MachineRec(m.table, m.code, m.rw, m.iv, m.inline_cost, m.acc)
    kernel = loop.loop_for(unit, log_ranges, timer[0] if timer[1] is not None else None)
    mode = (kernel.DELAY_OF if timer[1] is not None else
            kernel.DELAY_FIXED if delay_s is not None else kernel.OWN)
    if timer[1] is not None:
        tm = timer[1]
        timing = loop.Timing(mode, np.int64(0),
                             loop.MachineRec(tm.table, tm.code, tm.rw, tm.iv, tm.inline_cost,
                                             tm.acc), _ports(tm.program, tm, [], []))
    else:
        timing = loop.Timing(mode, np.int64(round((delay_s or 0.0) * board.clock_hz)), rec,
                             ports)
    status = loop.OK
    stop = 0
    while stop < n_ticks:
        stop = min(n_ticks, stop + CHUNK_SAMPLES)
        status = kernel.closed_loop(rec, ports, world, lboard, out, state, stop, timing)
        if progress is not None:
            progress(int(min(state.counters[kernel.TICK], n_ticks)), n_ticks)
        if status == loop.DIVERGED:
            break
    n = int(state.counters[kernel.N])
    tr = _trace(cfg, unit, prog, m, out, state, n, status, real_names, int_names, log_ranges,
                substeps)
    tr.meta["delay_of"] = timer[0].name if timer[1] is not None else None
    tr.meta["delay_s"] = None if delay_s is None else float(delay_s)
    tr.meta["world"] = world_meta
    tr.meta["overheads"] = {**overheads.step_overhead(board, n, prog), "assumed": overheads.describe(board)}
    return tr


def _ports(prog, m, real_names, int_names) -> loop.Ports:
    """Where ``prog``'s ports and probes are; an input it does not read goes to a scratch
    slot appended to ``m.iv``."""
    latches = list(prog.latches.items())
    scratch = len(m.iv)
    m.iv = np.concatenate([m.iv, np.zeros(1, np.int64)])
    slot = lambda name: prog.inputs.get(name, scratch)  # noqa: E731
    return loop.Ports(
        np.array([slot("encoder1"), slot("encoder2")], np.int64), np.int64(slot("tick")),
        np.array([prog.outputs["dac1"], prog.outputs["dac2"]], np.int64),
        np.array([d for d, _ in latches], np.int64), np.array([s for _, (s, _) in latches], np.int64),
        np.array([b for _, (_, b) in latches], np.int64),
        np.array([prog.probes[n][1] for n in real_names], np.int64),
        np.array([prog.probes[n][1] for n in int_names], np.int64))


def _timer(cfg, delay_of, delay_s):
    """``(unit, machine)`` of the format whose computation time the run takes, or
    ``(None, None)``; checks ``delay_of`` and ``delay_s``."""
    if delay_of is not None and delay_s is not None:
        raise ConfigError("delay_s", "not given together with delay_of (one delay)", delay_s)
    if delay_s is not None:
        ok = isinstance(delay_s, (int, float)) and not isinstance(delay_s, bool)
        ok = ok and 0.0 <= float(delay_s) <= MAX_DELAY_PERIODS * cfg.board.period_s
        if not ok:
            raise ConfigError("delay_s", f"seconds from 0 to {MAX_DELAY_PERIODS} sample periods "
                                         f"({MAX_DELAY_PERIODS * cfg.board.period_s:g} s)", delay_s)
    if delay_of is None:
        return None, None
    unit = formats.get(delay_of)
    prog = ranged_program(cfg, unit,
                                  program_for(cfg.firmware, cfg.board, unit.capabilities))
    m = machine(profiles.attach(prog, cfg.scenario.code_profile), unit)
    overheads.apply_wait_states(m, cfg.board.wait_states)    # its time on the same board
    return unit, m


def _payloads(cfg):
    return [cfg.scenario.payload_kg] + [kg for _, kg in cfg.scenario.payload_changes]


def _substeps(cfg) -> int:
    """RK4 substeps per period: the user's, raised to what the plant's fastest pole needs
    (hostsim.stepsize), so a stiff plant is never integrated past RK4's stability limit."""
    return max(cfg.scenario.substeps,
               stable_substeps(cfg.arm, cfg.board.period_s, _payloads(cfg),
                               **_electrics(cfg)))


def _electrics(cfg) -> dict:
    """The stepsize keywords for the drives' electrics (none when they are off)."""
    return {"drive": cfg.drive, "gear": cfg.board.gear} if cfg.drive.electrics else {}


def _trace(cfg, unit, prog, m, out, state, n, status, real_names, int_names, log_ranges,
           substeps):
    board, sc = cfg.board, cfg.scenario
    probes = {name: np.asarray(unit.decode_slots(m.table, prog.probes[name][1],
                                                 out.real_probes[:n, i]), dtype=float)
              for i, name in enumerate(real_names)}
    probes.update({name: out.int_probes[:n, i].astype(float) for i, name in enumerate(int_names)})
    q = out.x[:n, :2]
    qd = np.stack([probes[p] for p in TRACKING_PROBES], axis=1) if all(
        p in probes for p in TRACKING_PROBES) else np.full((n, 2), np.nan)
    text = "ok"
    if status == loop.DIVERGED:
        x = state.x
        t_last = out.t[n - 1]
        t_next = state.counters[0] * board.period_s
        text = (f"plant diverged at t = {t_next:.3f} s (after sample {n - 1} at t = "
                f"{t_last:.3f} s); last finite state, at that sample: q = ({x[0]:.4g}, "
                f"{x[1]:.4g}) rad, q' = ({x[2]:.4g}, {x[3]:.4g}) rad/s")
        numerical = numerical_instability(cfg.arm, board.period_s, substeps, _payloads(cfg),
                                          **_electrics(cfg))
        if numerical:
            text += f"; {numerical}"
    codes = out.codes[:n]
    volts = board.volts(codes)
    # priced before the run's range log is attached: a fixed-point unit without a scaling
    # would propose one from those ranges (in its words), not the one it ran with
    wcet = overheads.op_wcet(unit, prog, board.wait_states)
    if log_ranges:
        prog = prog.with_ranges(m.acc.real_lo, m.acc.real_hi, m.acc.int_lo, m.acc.int_hi)
    acc = m.acc
    return Trace(
        t=out.t[:n], ticks=out.ticks[:n], q=q, qdot=out.x[:n, 2:4], qd=qd, error=q - qd,
        current=out.x[:n, 4:] if out.x.shape[1] == N_STATE_ELECTRIC else None,
        counts=out.counts[:n], codes=codes, volts=volts, cycles=out.cycles[:n], probes=probes,
        program=prog, op_cycles=OpCycles(acc.op_sum, acc.op_min, acc.op_max, n), op_wcet=wcet,
        op_flags=acc.op_flags, final_state=state.x.copy(), overruns=int(state.counters[2]),
        status=text,
        meta={"arith": unit.name, "arith_description": unit.description,
              "arith_registered": formats.is_registered(unit),
              "firmware": cfg.firmware.name, "payload_kg": sc.payload_kg,
              "period_s": board.period_s, "clock_hz": board.clock_hz,
              "budget_cycles": board.budget_cycles, "transient_s": sc.transient_s,
              "dac_max": board.dac_max, "dac_volts": board.dac_volts,
              "switching": getattr(cfg.firmware, "switching", None),
              "factored": getattr(cfg.firmware, "factored", None),
              "profile": prog.code_profile, "range_checks": sc.code_profile.range_checks,
              "substeps": substeps, "board": asdict(board),
              "speed_estimate": getattr(cfg.firmware, "speed_estimate", None),
              "speed_filter_s": (cfg.firmware.speed_filter_s if getattr(
                  cfg.firmware, "speed_estimate", None) == "filtered" else None)})
