"""``simulate(config) -> Trace``: the paper's experiment (or any firmware) in the loop, as one function.

A run is set up once (:func:`prepare`: the program, its machine and ports, the plant's
world and initial state, the loop kernel's board record, whose cycles delay the D/A
write), then run by an engine (:func:`run_emulator` here, :func:`hostsim.iss_loop.run_iss`
on the instruction-level 68000) and made a trace (:meth:`hostsim.trace.Trace.from_run`).
The plant's side of the set-up (:func:`plant_setup`) needs no tracer, so the
hand-written loop (:mod:`hostsim.reference_loop`) takes it too.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import asdict, dataclass, fields, replace
from functools import lru_cache
from types import ModuleType

import numpy as np

import smc68k.firmware as firmware_pkg
from smc68k.emulator import formats, overheads
from smc68k.emulator.costs import profiles
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.executor import Machine, machine
from smc68k.emulator.firmware_api import build
from smc68k.emulator.peripherals import periods_to_reach
from smc68k.hostsim import loop, ranges
from smc68k.firmware.config import ModelMismatch
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.drive import plant_vector
from smc68k.hostsim.stepsize import numerical_instability, stable_substeps
from smc68k.hostsim.trace import Run, Trace

__all__ = ["simulate", "prepare", "run_emulator", "configure", "Setup", "PlantSetup",
           "plant_setup", "rk4_substeps", "load_firmware", "program_for", "range_logs",
           "ranged_program", "CHUNK_SAMPLES", "MAX_DELAY_PERIODS", "SETUPS_KEPT"]

CHUNK_SAMPLES = 2000    # samples per call of the loop kernel (progress is reported between)
MAX_DELAY_PERIODS = 100  # the largest --delay-s, in sample periods
# set-ups kept per process, the most recently used: a sweep's worker sets each
# configuration up once, and a sweep over many keeps only the last ones
SETUPS_KEPT = 32
_SETUPS: OrderedDict = OrderedDict()
_STEP_OVERHEADS: OrderedDict = OrderedDict()
_REPRS: OrderedDict = OrderedDict()
_FIRMWARES: OrderedDict = OrderedDict()


@lru_cache(maxsize=1)
def _default_config() -> Config:
    """The paper's experiment, built once (a frozen Config: validating it is half a
    short run's set-up)."""
    return Config()


@lru_cache(maxsize=32)
def program_for(firmware, board, capabilities=frozenset()):
    """The traced firmware step (traced once per firmware, board and format capabilities)."""
    return build(firmware, board, frozenset(capabilities))


def range_logs(configs):
    """The float64 range logs of ``configs`` (one firmware and board,
    :func:`hostsim.ranges.scenario_configs`).

    Returns
    -------
    program : Program
        The program they ran.
    max_abs : ndarray
        The largest magnitude of every real slot over the runs.
    traces : list of Trace
        The runs, with their range logs.
    """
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
    return ranges.attach(cfg, unit, program, range_logs)


def load_firmware(cfg: Config, unit, log_ranges: bool = False) -> Machine:
    """``cfg``'s firmware loaded in number format ``unit`` on ``cfg``'s board.

    Traced (:func:`program_for`), with the float64 ranges its format may ask for
    (:func:`ranged_program`), priced as the scenario's code profile's texts, loaded
    (:func:`emulator.executor.machine`; ``log_ranges``: by the executor that logs every
    slot's range) and priced at the board's wait states (:mod:`emulator.overheads`).
    The machine's ``program`` is the program it runs.
    """
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
    m = machine(profiles.attach(prog, cfg.scenario.code_profile), unit, ranges=log_ranges)
    overheads.apply_wait_states(m, cfg.board.wait_states)
    return m


def configure(config: Config | None = None, *, firmware=None, **scenario) -> Config:
    """``config`` (default: the paper's experiment) with ``firmware`` and the
    :class:`Scenario` fields in ``scenario`` replaced; an unknown field is refused."""
    cfg = config if config is not None else _default_config()
    unknown = set(scenario) - {f.name for f in fields(Scenario)}
    if unknown:
        raise ConfigError(", ".join(sorted(unknown)),
                          f"a Scenario field ({', '.join(f.name for f in fields(Scenario))})")
    if scenario:
        cfg = replace(cfg, scenario=replace(cfg.scenario, **scenario))
    if firmware is not None:
        cfg = replace(cfg, firmware=firmware_pkg.get(firmware))
    return cfg


def _payloads(cfg: Config) -> list:
    """The payloads of the run (kg): the initial one, then each change's."""
    return [cfg.scenario.payload_kg] + [kg for _, kg in cfg.scenario.payload_changes]


def _electrics(cfg: Config) -> dict:
    """The stepsize keywords for the drives' electrics (none when they are off)."""
    return {"drive": cfg.drive, "gear": cfg.board.gear} if cfg.drive.electrics else {}


def rk4_substeps(cfg: Config) -> int:
    """RK4 substeps per period: the user's, raised to what the plant's fastest pole needs
    (hostsim.stepsize), so a stiff plant is never integrated past RK4's stability limit."""
    return max(cfg.scenario.substeps,
               stable_substeps(cfg.arm, cfg.board.period_s, _payloads(cfg), **_electrics(cfg)))


@dataclass(frozen=True, eq=False)
class PlantSetup:
    """The plant's side of a run, from the configuration alone (no tracer, no executor).

    Attributes
    ----------
    world : hostsim.loop.World
        The plant parameter vector of each payload phase, the tick from which each holds,
        and the disturbance u_r.
    home : ndarray
        The joint angles at which the encoders read 0 (rad): the firmware's home.
    x0 : ndarray
        The plant's initial state (angles, speeds, and the armature currents with the
        drive electrics on); read only: each run copies it.
    substeps : int
        RK4 steps per sample period (:func:`rk4_substeps`).
    n_samples : int
        Timer ticks in the run (:meth:`Config.n_samples`).
    """
    world: loop.World
    home: np.ndarray
    x0: np.ndarray
    substeps: int
    n_samples: int


def plant_setup(cfg: Config) -> PlantSetup:
    """The plant's side of ``cfg``'s run (:class:`PlantSetup`)."""
    sc, board = cfg.scenario, cfg.board
    plants = np.array([plant_vector(cfg.arm.with_payload(kg), cfg.drive, board.gear)
                       for kg in _payloads(cfg)])
    # each change lands at the first tick at or after its time
    phase_tick = [0] + [periods_to_reach(t, board.period_s) for t, _ in sc.payload_changes]
    world = loop.World(plants, np.array(phase_tick, np.int64),
                       np.asarray(sc.disturbance, dtype=float))
    home = np.array(cfg.firmware.home, dtype=float)
    x0 = [home[0] + sc.initial_offset[0], home[1] + sc.initial_offset[1], 0.0, 0.0]
    if cfg.drive.electrics:
        x0 += [0.0, 0.0]                                       # the armature currents
    return PlantSetup(world, home, np.array(x0), rk4_substeps(cfg), cfg.n_samples())


@dataclass(frozen=True, eq=False)
class Setup:
    """A run set up once: what every engine runs from.

    A Setup is for one run: its machines' slots and accumulators are the run's state.

    Attributes
    ----------
    config : Config
        The run's configuration, the controller's model applied to the firmware
        (:meth:`Config.controller`).
    world : dict
        Which world the run is in, as configured (:meth:`Config.world`).
    unit : NumberFormat
        The number format the firmware computes in.
    machine : emulator.executor.Machine
        The firmware's program loaded in ``unit`` (:func:`load_firmware`).
    real_probes, int_probes : tuple of str
        The probes the run records, real and integer.
    ports : hostsim.loop.Ports
        Where the machine's ports and those probes are.
    plant : PlantSetup
        The plant's world, initial state, substeps and samples.
    board : hostsim.loop.LoopBoard
        The loop kernel's board record.
    kernel : module
        The loop kernel compiled for ``unit`` (and the range logging, and the format
        whose cycles delay the D/A write).
    timing : hostsim.loop.Timing
        Whose cycles delay the D/A write.
    delay_of : str or None
        The name of the format whose computation time the run takes.
    delay_s : float or None
        The fixed computation delay (s).
    log_ranges : bool
        The run logs every slot's range.
    timer : emulator.executor.Machine or None
        The ``delay_of`` format's machine, whose cycles delay the D/A write.
    op_wcet : ndarray
        The program's static worst case per operation in ``unit`` at the board's wait
        states (:func:`emulator.overheads.op_wcet`; read only: a trace copies it).
    value_formats : list or None
        Each real slot's format in ``unit`` (:meth:`NumberFormat.value_formats`; read
        only: a trace copies it).
    board_fields : dict
        The board's fields by name, as a trace records them (read only: a trace copies
        it).
    """
    config: Config
    world: dict
    unit: object
    machine: Machine
    real_probes: tuple
    int_probes: tuple
    ports: loop.Ports
    plant: PlantSetup
    board: loop.LoopBoard
    kernel: ModuleType
    timing: loop.Timing
    delay_of: str | None
    delay_s: float | None
    log_ranges: bool
    timer: Machine | None
    op_wcet: np.ndarray
    value_formats: list | None
    board_fields: dict

    @property
    def program(self):
        """The program the run executes (the machine's)."""
        return self.machine.program

    def numerical_instability(self) -> str:
        """Why the plant's integration at these substeps may be unstable ("" if it is not:
        :func:`hostsim.stepsize.numerical_instability`)."""
        cfg = self.config
        return numerical_instability(cfg.arm, cfg.board.period_s, self.plant.substeps,
                                     _payloads(cfg), **_electrics(cfg))


def _check_delay(cfg: Config, delay_of, delay_s) -> None:
    """Refuse ``delay_of`` with ``delay_s``, and a ``delay_s`` out of range."""
    if delay_of is not None and delay_s is not None:
        raise ConfigError("delay_s", "not given together with delay_of (one delay)", delay_s)
    if delay_s is not None:
        ok = isinstance(delay_s, (int, float)) and not isinstance(delay_s, bool)
        ok = ok and 0.0 <= float(delay_s) <= MAX_DELAY_PERIODS * cfg.board.period_s
        if not ok:
            raise ConfigError("delay_s", f"seconds from 0 to {MAX_DELAY_PERIODS} sample periods "
                                         f"({MAX_DELAY_PERIODS * cfg.board.period_s:g} s)", delay_s)


def _timing(cfg: Config, own: loop.MachineRec, own_ports: loop.Ports, timer: Machine | None,
            timer_ports: loop.Ports | None, delay_s) -> loop.Timing:
    """Whose cycles delay the D/A write: the ``timer`` machine's (on ``timer_ports``), the
    fixed ``delay_s`` (whole clocks), or the run's own."""
    if timer is not None:
        return loop.Timing(loop.DELAY_OF, np.int64(0), loop.machine_rec(timer), timer_ports)
    mode = loop.OWN if delay_s is None else loop.DELAY_FIXED
    return loop.Timing(mode, np.int64(round((delay_s or 0.0) * cfg.board.clock_hz)), own,
                       own_ports)


def _firmware(cfg: Config, log_ranges: bool, delay_of) -> dict:
    """The part of ``cfg``'s set-up its plant does not enter: the firmware loaded in its
    format (and in ``delay_of``'s), its probes and ports, the loop kernel, the static
    worst case per operation and the slots' formats."""
    unit = formats.get(cfg.scenario.arith)
    timer = load_firmware(cfg, formats.get(delay_of)) if delay_of is not None else None
    m = load_firmware(cfg, unit, log_ranges)
    prog = m.program
    real_probes = tuple(n for n, (kind, _) in prog.probes.items() if kind == "real")
    int_probes = tuple(n for n, (kind, _) in prog.probes.items() if kind != "real")
    return dict(
        unit=unit, machine=m, timer=timer, real_probes=real_probes, int_probes=int_probes,
        ports=loop.ports_for(m, real_probes, int_probes),
        timer_ports=loop.ports_for(timer) if timer is not None else None,
        kernel=loop.loop_for(unit, log_ranges, timer.unit if timer is not None else None),
        # priced before a run's range log is attached: a fixed-point unit without a scaling
        # would propose one from those ranges (in its words), not the one it ran with
        op_wcet=overheads.op_wcet(unit, prog, cfg.board.wait_states),
        value_formats=unit.value_formats(prog))


def _firmware_key(cfg: Config, units, log_ranges: bool):
    """What :func:`_firmware` depends on: the firmware, the board, the code profile, the
    range logging, the formats (by identity) and, for a format scaled from float64
    ranges, what those depend on (:func:`hostsim.ranges.key`): a sweep over payloads
    loads its firmware once."""
    key = [repr((cfg.firmware, cfg.board, cfg.scenario.code_profile)), bool(log_ranges)]
    for u in units:
        wants = u is not None and u.wants_ranges(
            program_for(cfg.firmware, cfg.board, u.capabilities))
        key += [id(u), ranges.key(cfg) if wants else None]
    return tuple(key)


def _set_up(cfg: Config, world: dict, log_ranges: bool, delay_of, delay_s, units=None) -> Setup:
    """The set-up of ``cfg`` (the controller's model applied): its firmware's part kept per
    :func:`_firmware_key` when ``units`` (the formats) are given, the rest built."""
    if units is None:
        fw = _firmware(cfg, log_ranges, delay_of)
    else:
        # the units kept with the entry, so that the ids in its key stay theirs
        _, fw = _kept(_FIRMWARES, _firmware_key(cfg, units, log_ranges),
                      lambda: (units, _firmware(cfg, log_ranges, delay_of)))
    m, timer, ports = fw["machine"], fw["timer"], fw["ports"]
    cfg.check_trace_memory(len(m.program.probes))
    plant = plant_setup(cfg)
    return Setup(
        config=cfg, world=world, unit=fw["unit"], machine=m, real_probes=fw["real_probes"],
        int_probes=fw["int_probes"], ports=ports, plant=plant,
        board=loop.loop_board(cfg.board, plant.home, plant.substeps, m.program),
        kernel=fw["kernel"],
        timing=_timing(cfg, loop.machine_rec(m), ports, timer, fw["timer_ports"], delay_s),
        delay_of=timer.unit.name if timer is not None else None,
        delay_s=None if delay_s is None else float(delay_s), log_ranges=log_ranges, timer=timer,
        op_wcet=fw["op_wcet"], value_formats=fw["value_formats"],
        board_fields=asdict(cfg.board))


def _for_run(kept: Setup, world: dict) -> Setup:
    """``kept`` with machines of their own (:meth:`Machine.copy`): a run changes its
    machines' slots and accumulators, and nothing else of its set-up."""
    m = kept.machine.copy()
    timer = kept.timer.copy() if kept.timer is not None else None
    timing = _timing(kept.config, loop.machine_rec(m), kept.ports, timer, kept.timing.ports,
                     kept.delay_s)
    return replace(kept, world=world, machine=m, timer=timer, timing=timing)


def _key(cfg: Config, log_ranges: bool, delay_of, delay_s):
    """What a set-up depends on, or None for a configuration that cannot be a key (an
    unhashable field).  The repr tells apart what ``==`` does not (0.0 and -0.0, 2 and
    2.0); the units, by identity, a format registered again under the same name."""
    try:
        hash(cfg)
    except TypeError:
        return None
    units = (formats.get(cfg.scenario.arith), formats.get(delay_of) if delay_of else None)
    # the repr kept with the configuration it is of (so that its id stays its own): a
    # configuration run again pays for its repr once
    _, text = _kept(_REPRS, id(cfg), lambda: (cfg, repr(cfg)))
    return (text, bool(log_ranges), delay_of, repr(delay_s), *(id(u) for u in units)), units


def prepare(config: Config | None = None, *, log_ranges: bool = False, delay_of=None,
            delay_s=None) -> Setup:
    """Set up a run of ``config``: every engine's run starts from it.

    What does not change between runs of one configuration (the traced program, the
    machine and its tables, the kernels, the port and board records, the plant's world)
    is built once per process and kept (the :data:`SETUPS_KEPT` most recently used), and
    its firmware's part (the loaded program, its kernels, worst cases and slot formats)
    once per firmware, board, code profile and format, so that configurations differing
    only in what the plant sees (a payload sweep) share it; each call gets machines of
    its own, so a run starts from power-up however many ran before.

    Parameters
    ----------
    config : Config, optional
        The whole configuration (default: the paper's experiment; :func:`configure`
        applies a firmware and scenario fields).
    log_ranges : bool
        Record every slot's min and max over the run.
    delay_of : str, optional
        The format whose computation time delays the D/A write (see :func:`simulate`);
        its program is set up as the run's is.
    delay_s : float, optional
        A fixed computation delay instead (s).  Not with ``delay_of``.

    Returns
    -------
    Setup
    """
    original = config if config is not None else _default_config()
    cfg, world = original, original.world()
    if cfg.model != ModelMismatch():          # the controller's model apart from the plant
        cfg = replace(cfg, firmware=cfg.controller(), model=ModelMismatch())
    _check_delay(cfg, delay_of, delay_s)
    key = _key(original, log_ranges, delay_of, delay_s)
    if key is None:
        return _set_up(cfg, world, log_ranges, delay_of, delay_s)
    key, units = key
    # the units kept with the set-up, so that the ids in its key stay theirs
    _, kept = _kept(_SETUPS, key, lambda: (units, _set_up(cfg, world, log_ranges, delay_of,
                                                           delay_s, units)))
    return _for_run(kept, world)


def _kept(cache: OrderedDict, key, make):
    """``cache[key]``, made by ``make()`` when missing; the :data:`SETUPS_KEPT` most
    recently used are kept."""
    hit = cache.get(key)
    if hit is None:
        hit = cache[key] = make()
        while len(cache) > SETUPS_KEPT:
            cache.popitem(last=False)
    cache.move_to_end(key)
    return hit


def _step_overhead(board, n: int, program) -> dict:
    """``emulator.overheads.step_overhead`` and the board's description, as a run's meta
    records them, computed once per board, samples and program (a copy each call)."""
    # the program kept with the entry, so that the id in its key stays its own
    _, meta = _kept(_STEP_OVERHEADS, (repr(board), n, id(program)),
                    lambda: (program, {**overheads.step_overhead(board, n, program),
                                       "assumed": overheads.describe(board)}))
    return dict(meta)


def run_emulator(setup: Setup, progress=None) -> Run:
    """Run ``setup``'s closed loop on the emulator (the loop kernel, in chunks).

    Parameters
    ----------
    setup : Setup
        What :func:`prepare` set up (run once: the run changes its machines).
    progress : callable, optional
        ``progress(samples_done, samples_total)`` between chunks of the loop.

    Returns
    -------
    Run
        It stops early if the plant diverges, and keeps the samples up to then.
    """
    plant, n_ticks = setup.plant, setup.plant.n_samples
    out = loop.new_outputs(n_ticks, len(setup.real_probes), len(setup.int_probes),
                           setup.unit.word_dtype, len(plant.x0))
    state = loop.new_state(plant.x0, [0.0, 0.0])       # power-up: 0 V until the first write
    rec = loop.machine_rec(setup.machine)
    status, stop = loop.OK, 0
    while stop < n_ticks:
        stop = min(n_ticks, stop + CHUNK_SAMPLES)
        status = setup.kernel.closed_loop(rec, setup.ports, plant.world, setup.board, out,
                                          state, stop, setup.timing)
        if progress is not None:
            progress(int(min(state.counters[loop.TICK], n_ticks)), n_ticks)
        if status == loop.DIVERGED:
            break
    c = state.counters
    n = int(c[loop.N])
    board = setup.config.board
    return Run(out, n, int(c[loop.TICK]), int(c[loop.OVERRUNS]), state.x.copy(),
               status == loop.DIVERGED, setup.machine.acc,
               meta={"delay_of": setup.delay_of, "delay_s": setup.delay_s,
                     "overheads": _step_overhead(board, n, setup.program)})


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
    setup = prepare(configure(config, firmware=firmware, **scenario), log_ranges=log_ranges,
                    delay_of=delay_of, delay_s=delay_s)
    return Trace.from_run(setup, run_emulator(setup, progress))
