"""The subcommands of ``smc68k``: one :class:`Command` each, in :data:`COMMANDS`."""
from __future__ import annotations

import os
import sys
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss import toolchain
from smc68k.hostsim.checks import config_warnings, overrun_warnings
from smc68k.hostsim.config import DEFAULT_ARITH, Config
from smc68k.hostsim.iss_loop import simulate_iss
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace
from smc68k.hostsim.verdict import MAX_OVERRUNS, Thresholds, verdict
from smc68k.tools.board import bsp, image_run, pascal, rom, wcet
from smc68k.tools.calibration import bus_counts, calibrate, ffp_bus, ieee32_bus
from smc68k.tools.checks import verify_ffp, verify_step, wait_states
from smc68k.tools.cli.options import (add_code_args, add_config_args, add_delay_args,
                                      config_from_args, delay_from_args, for_the_command_line,
                                      integer_range, refuse)
from smc68k.tools.cli.options import summary as doc_summary
from smc68k.tools.cli.paths import readable_file, writable_dir
from smc68k.tools.cli.progress import progress_bar, progress_to
from smc68k.tools.design import scale
from smc68k.tools.reports import html_report, sensitivity
from smc68k.tools.reports.budget import budget_report, listing_report
from smc68k.tools.reports.compare import compare_report
from smc68k.tools.reports.report import FORMATS, Report, Table

# Deferred on purpose, inside the commands that use them: the studies (Dask and pyarrow are
# the sweep extra, not the core install), the plots (matplotlib's import is slow for the
# commands that draw nothing) and the benchmarks.

__all__ = ["Command", "COMMANDS", "nothing_more", "everything", "warn"]


def nothing_more(args) -> None:
    """The needs of a command that runs on the host alone: none."""
    return None


def everything(args) -> dict:
    """The needs of a command that runs the instruction-level 68000 on both runtimes: the
    ISS, the cross toolchain and libgcc."""
    return {}


@dataclass(frozen=True)
class Command:
    """One subcommand of ``smc68k``.

    Attributes
    ----------
    help : str
        One line, for ``smc68k --help`` and the command's own help.
    add_args : callable
        ``add_args(parser)`` adds the command's options.
    run : callable
        ``run(args) -> int``: the exit status.
    needs : callable
        ``needs(args)``: what of the instruction-level 68000 the command needs with these
        options, as the keywords of :func:`emulator.iss.toolchain.missing` (``{}``: all of
        it), or None (nothing). The command line checks it once, before ``run``, and stops
        with exit status 2 and the reason (what to install) when something is missing.
    description : str
        The longer text of the command's ``--help`` (default: ``help``).
    """

    help: str
    add_args: Callable
    run: Callable
    needs: Callable = nothing_more
    description: str = ""


def warn(command: str, cfgs, more=()) -> None:
    """Write each warning of :func:`hostsim.checks.config_warnings` for ``cfgs``, then each
    of ``more``, once."""
    for text in dict.fromkeys([w for cfg in cfgs for w in config_warnings(cfg)] + list(more)):
        sys.stderr.write(f"smc68k {command}: warning: {text}\n")


def _checked_config(command, args):
    cfg = config_from_args(args)
    warn(command, [cfg])
    return cfg


def _summary_report(summary) -> Report:
    j = ("joint 1", "joint 2")
    rows = []
    for k in range(2):
        rows.append([j[k], summary["max_error_rad"][k], summary["rms_error_rad"][k],
                     summary["max_error_rad_whole_run"][k], summary["rms_error_rad_whole_run"][k],
                     summary["max_abs_volts"][k], summary["dac_saturations"][k],
                     summary["chattering_codes"][k], summary["chattering_volts"][k]])
    cyc = summary["cycles"]
    title = (f"smc68k run: firmware {summary['firmware']}, payload {summary['payload_kg']:g} kg, "
             f"arith {summary['arith']}, {summary['steps']} samples")
    tables = [Table(f"tracking (after the first {summary['transient_s']:g} s / whole run)",
                    ["", "max |e| rad", "rms e rad", "max |e| (all)", "rms e (all)", "max |v| V",
                     "D/A saturations", "chattering codes/sample", "chattering V/sample"], rows),
              Table("68000 time per step", ["cycles min", "mean", "max", "overruns"],
                    [[cyc["min"], cyc["mean"], cyc["max"], summary["overruns"]]]),
              Table("exception events of the number format (counted per operation)",
                    list(summary["exceptions"]), [list(summary["exceptions"].values())])]
    notes = [] if summary["status"] == "ok" else [f"STOPPED: {summary['status']}"]
    if summary.get("board"):
        notes.insert(0, "board: " + _board_line(summary["board"], summary.get("speed_estimate")))
    notes += _world_notes(summary.get("world"))
    return Report(title, summary, tables, notes)


def _board_line(board: dict, speed_estimate=None) -> str:
    """The board that ran, in one line (a trace's ``meta["board"]``)."""
    b = board
    text = (f"{b['encoder_bits']}-bit encoder ports, {b['counts_per_turn']} counts/turn, "
            f"{b['dac_bits']}-bit D/A ±{b['dac_volts']:g} V")
    if b.get("dac_offset_lsb") or b.get("dac_gain_error"):
        text += f" (offset {b['dac_offset_lsb']:g} LSB, gain error {b['dac_gain_error']:+g})"
    text += f", period {b['period_s'] * 1e3:g} ms, {b['clock_hz'] / 1e6:g} MHz"
    if speed_estimate:
        text += f", speed estimate {speed_estimate}"
    return text


def _world_notes(world) -> list:
    """One line for a world that is not the default one (drive electrics, model mismatch)."""
    if not world:
        return []
    parts = []
    if world["electrics"]:
        parts.append(f"drive electrics on (L/R {world['tau_e_s'] * 1e3:g} ms, amplifier "
                     f"±{world['amp_volts']:g} V, ±{world['current_limit_a']:.3g} A)")
    scaled = {k: v for k, v in world["model_scales"].items() if v != 1.0}
    if scaled:
        parts.append("the controller's model: " + ", ".join(f"{k} × {v:g}" for k, v in
                                                           scaled.items()))
    return ["world: " + "; ".join(parts)] if parts else []


def _write_outputs(trace, out_dir) -> list:
    from smc68k.tools.reports import plots
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "trace.npz")
    trace.save(path)
    return [path] + plots.run_figures(trace, out_dir)


def _run_args(p):
    add_config_args(p)
    add_delay_args(p)
    p.add_argument("--out", metavar="DIR", help="write trace.npz and the figures here")
    p.add_argument("--json", action="store_true",
                   help="print the summary, with its verdict, as one JSON object")
    e = p.add_argument_group("engine")
    e.add_argument("--engine", choices=("emulator", "iss"), default="emulator",
                   help="emulator (default): the executor's cost model; iss: the EPROM image "
                        "(smc68k rom) on the instruction-level 68000 (hostsim.iss_loop)")
    e.add_argument("--dac-timing", choices=("store", "step-end"), default="store",
                   help="--engine iss: each D/A code at the clock of its store (default), or "
                        "both at the end of the step body (the emulator's law, to compare)")
    image_run.add_image_args(p)
    v = p.add_argument_group("verdict (in --json; the exit status with --check)")
    v.add_argument("--check", action="store_true",
                   help="exit 1 when the verdict fails (divergence, tracking, saturation, "
                        "overruns), 0 when it passes")
    v.add_argument("--max-error", type=float, default=Thresholds.max_error_rad, metavar="RAD",
                   help="largest max |e| after the transient (default %(default)s rad)")
    v.add_argument("--max-saturation", type=float, default=Thresholds.max_saturation_share,
                   metavar="SHARE",
                   help="largest share of samples at a D/A limit, per joint (default %(default)s)")
    v.add_argument("--max-overruns", type=integer_range(0, MAX_OVERRUNS),
                   default=Thresholds.max_overruns, metavar="N",
                   help="most steps longer than the period (default %(default)s)")


def _run(args) -> int:
    thresholds = Thresholds(max_error_rad=args.max_error,
                            max_saturation_share=args.max_saturation,
                            max_overruns=args.max_overruns)
    cfg = config_from_args(args)
    if args.out:
        writable_dir(args.out, "--out")
    warn("run", [cfg])
    delay = delay_from_args(args)
    if args.engine != "iss" and args.dac_timing != "store" and args.image is None:
        sys.stderr.write("smc68k run: error: --dac-timing: given with --engine iss only\n")
        return 2
    if args.image is None and (args.probe or args.desired != "paper"):
        sys.stderr.write("smc68k run: error: --probe / --desired: given with --image only "
                         "(a traced firmware names its own probes)\n")
        return 2
    if args.image is not None:
        trace = image_run.simulate(args, cfg, delay)
        if trace is None:
            return 1
    elif args.engine == "iss":
        trace = _simulate_iss(args, cfg, delay)
        if trace is None:
            return 2
    else:
        trace = _simulate(cfg, not args.json, **delay)
    summary = trace.summary()
    warn("run", [], overrun_warnings(cfg, summary))
    judged = verdict(summary, thresholds)
    if args.image is not None:
        judged = image_run.judged(judged, args)
    report = _summary_report(summary)
    if delay:
        report.data.update(delay)
        report.notes.append("computation delay: " + (f"{delay['delay_of']}'s on the same readings"
                                                      if "delay_of" in delay else
                                                      f"{delay['delay_s']:g} s")
                            + f" (the arithmetic is {cfg.scenario.arith}'s)")
    if args.image is not None:
        image_run.annotate(report, trace)
    elif args.engine == "iss":      # the format's events are the executor's model, not seen here
        report.tables[:] = [t for t in report.tables if not t.title.startswith("exception")]
        report.notes += _iss_notes(trace, cfg)
        m = trace.meta["iss"]
        report.data["engine"] = {"engine": "iss", "dac_timing": m["dac_timing"],
                                 "wall_s": m["wall_s"], "rom_bytes": m["rom_bytes"],
                                 "startup_clocks": m["startup_clocks"],
                                 "rom_intact": m["rom_intact"]}
    if args.json:
        report.data["verdict"] = judged
    elif not judged["ok"]:
        report.notes.append("verdict: FAILED " + ", ".join(
            f"{name} ({_shown(judged['checks'][name])})" for name in judged["failed"]))
    status = 0
    if args.out:
        try:
            report.notes.append("wrote " + ", ".join(_write_outputs(trace, args.out)))
        except OSError as exc:
            sys.stderr.write(f"smc68k run: cannot write the trace to {args.out!r}: {exc}\n")
            status = 1
    print(report.render("json" if args.json else "text"))
    if trace.status != "ok":
        sys.stderr.write(f"smc68k run: {trace.status}\n")
        status = 1
    if args.check:
        status = max(status, 0 if judged["ok"] else 1)
    return status


def _simulate(cfg, show_progress: bool, **kw):
    """simulate(cfg) with a progress bar on a terminal (long runs)."""
    with progress_to(cfg.n_samples(), "simulate", enabled=show_progress) as progress:
        return simulate(cfg, progress=progress, **kw)


def _simulate_iss(args, cfg, delay):
    """The run on the ISS (None after writing why it cannot run)."""
    if delay:
        sys.stderr.write("smc68k run: error: --engine iss: the D/A write is timed by the ISS; "
                         "--delay-of/--delay-s are the emulator's\n")
        return None
    try:
        with progress_to(cfg.n_samples(), "ISS", enabled=not args.json) as progress:
            return simulate_iss(cfg, dac_timing=args.dac_timing, progress=progress)
    except ConfigError as exc:
        sys.stderr.write(f"smc68k run: error: {for_the_command_line(exc)}\n")
        return None


def _run_needs(args):
    """``--engine iss`` runs the EPROM image on the instruction-level 68000 (with libgcc for
    a format whose runtime is GCC's), ``--image`` the given image on it; the emulator needs
    nothing of it."""
    if args.image is not None:      # the board model only: the image is built already
        return {"libgcc": False}
    if args.engine != "iss":
        return None
    return {"libgcc": "libgcc" in formats.get(args.arith).runtime_needs}


def _iss_notes(trace, cfg) -> list:
    """What the ISS run measured: speed, start-up, the D/A stores against the step's end."""
    m = trace.meta["iss"]
    sim = len(trace.t) * cfg.board.period_s
    end = m["step_start"] + trace.cycles
    after = m["dac_stores"] - end[:, None] if len(m["dac_stores"]) else np.zeros((0, 2))
    lat = m["dac_stores"] - trace.cycles[:, None] if len(trace.t) else np.zeros((0, 2))
    rng = lambda a: f"{int(a.min())}..{int(a.max())}" if a.size else "-"  # noqa: E731
    return [f"engine iss: EPROM image {m['rom_bytes']} bytes, start-up {m['startup_clocks']} "
            f"clocks, EPROM intact {m['rom_intact']}; {m['wall_s']:.2f} s wall for "
            f"{sim:g} s simulated ({m['wall_s'] / sim:.3f} s per simulated second)",
            f"D/A stores after the tick minus the step body (what the emulator's "
            f"t_k + cycles/f_clk leaves out): D/A1 {rng(lat[:, 0])}, D/A2 {rng(lat[:, 1])} "
            f"clocks (interrupt taken {rng(m['taken'])} clocks after the tick, step entered "
            f"{rng(m['step_start'][1:] - m['taken'][1:])} after that, stores "
            f"{rng(after[:, 0])} / {rng(after[:, 1])} after its end); D/A timing: "
            f"{m['dac_timing']}"]


def _shown(check) -> str:
    value = check["value"]
    if isinstance(value, float):
        value = f"{value:.3g}"
    return f"{value}, limit {check['limit']}"


def _figures_args(p):
    add_config_args(p, payload=False)
    refuse(p, ("--no-load", "--payload", "--payload-change"),
           "figures always draws the paper's two runs, with the 2-kg load and without")
    p.add_argument("--out", metavar="DIR", default="figures", help="folder (default %(default)s)")


def _figures(args) -> int:
    """Figs. 4-9: the run with the 2-kg load and without."""
    from smc68k.tools.reports import plots
    cfg = config_from_args(args)
    runs = [replace(cfg, scenario=replace(cfg.scenario, payload_kg=kg)) for kg in (2.0, 0.0)]
    writable_dir(args.out, "--out")
    warn("figures", runs)
    loaded, unloaded = (_simulate(c, True) for c in runs)
    try:
        for path in plots.paper_figures(loaded, unloaded, args.out):
            print(path)
    except OSError as exc:
        sys.stderr.write(f"smc68k figures: cannot write to {args.out!r}: {exc}\n")
        return 1
    return 0


def _budget_args(p):
    add_config_args(p)
    p.add_argument("--format", choices=FORMATS, default="text", help="report format")
    p.add_argument("--trace", metavar="FILE",
                   help="a saved run (smc68k run --out DIR writes DIR/trace.npz) instead of a "
                        "fresh run of the options")


def _budget_command_args(p):
    _budget_args(p)
    p.add_argument("--wcet", choices=("model", "binary"), default="model",
                   help="binary: also the worst case proved from the linked EPROM image "
                        "(smc68k wcet), beside the model's, and the verdict from it")
    p.add_argument("--sensitivity", action="store_true",
                   help="the table of worst case and mean per format, code profile, range "
                        "checks, wait states and overheads (tools/reports/sensitivity.py; about a "
                        "minute: 60 runs)")


def _listing_args(p):
    _budget_args(p)
    p.add_argument("--ranges", action="store_true",
                   help="also every value's observed min and max over the run (range-logged)")
    p.add_argument("--asm", action="store_true",
                   help="under each line, the 68000 text each operation was priced with in the "
                        "code profile (--code)")


def _saved_or_run(command, args):
    """(config, trace): a fresh run's config, or the trace of ``--trace`` (then no other
    scenario, board or controller option may be given: the file holds the run)."""
    cfg = config_from_args(args)
    if not args.trace:
        warn(command, [cfg])
        return cfg, None
    if cfg != Config():
        raise ConfigError("--trace", "given alone: the saved run holds its own configuration "
                                     "(drop the scenario, board and controller options)",
                          args.trace)
    readable_file(args.trace, "--trace")
    try:
        return None, Trace.load(args.trace)
    except (OSError, ValueError, KeyError) as exc:
        raise ConfigError("--trace", "a trace saved by smc68k run --out (trace.npz)",
                          f"{args.trace}: {exc}") from None


def _sensitivity(args) -> int:
    """``budget --sensitivity``: every variant of tools.reports.sensitivity on the options' base
    (its format, code, range-check and board-overhead options are the table's, not given;
    a configured fixed-point unit, ``--word-bits`` and the like, prices the fixed rows)."""
    if args.trace:
        raise ConfigError("--trace", "not with --sensitivity (the table runs its own "
                                     "configurations)", args.trace)
    base = config_from_args(args)
    ariths, left = sensitivity.available_ariths()
    rows = sensitivity.variants(ariths)
    with progress_bar(len(rows), "budget --sensitivity", enabled=args.format == "text") as advance:
        out = sensitivity.measure(base, rows, advance)
    report = sensitivity.report(out)
    if left:        # a format whose cost tables need the cross toolchain: without it, say so
        report.notes.append(f"left out: {', '.join(left)} (its runtime is not installed "
                            f"here: {toolchain.missing(machine=False)})")
        report.data["left_out"] = list(left)
    print(report.render(args.format))
    return 0


def _budget_needs(args):
    """The cross toolchain to link the image with ``--wcet binary`` (libgcc for a format
    whose runtime is GCC's); nothing else."""
    if getattr(args, "wcet", "model") != "binary":
        return None
    return {"machine": False, "libgcc": "libgcc" in formats.get(args.arith).runtime_needs}


def _budget(args) -> int:
    """Exit 0 when the static worst case fits the period, 1 when it does not."""
    if getattr(args, "sensitivity", False):
        return _sensitivity(args)
    cfg, trace = _saved_or_run("budget", args)
    report = budget_report(cfg, trace=trace)
    fits = report.data["fits"]
    if args.wcet == "binary":
        if trace is not None:
            raise ConfigError("--wcet", "model with --trace (the image is built from the "
                                        "options)", args.wcet)
        proved = wcet.image_bound(cfg)
        budget = report.data["budget_cycles"]
        fits = proved["clocks"] <= budget
        report.data["wcet_binary"] = dict(proved, fits=fits)
        report.tables[0].rows.insert(2, [f"static worst case, proved from the image "
                                         f"({proved['entry']})", proved["clocks"],
                                         proved["clocks"] / cfg.board.clock_hz * 1e6,
                                         proved["clocks"] / budget])
        report.notes.insert(0, f"{'FITS' if fits else 'DOES NOT FIT'} by the image's proved "
                               f"bound: {proved['clocks']:,} of {budget:,} cycles (smc68k "
                               f"wcet on smc68k rom's image; the model's: "
                               f"{report.data['wcet_cycles']:,})")
    print(report.render(args.format))
    return 0 if fits else 1


def _listing(args) -> int:
    cfg, trace = _saved_or_run("listing", args)
    print(listing_report(cfg, trace=trace, ranges=args.ranges, asm=args.asm).render(args.format))
    return 0


def _compare_args(p):
    add_config_args(p, arith=False)
    refuse(p, ("--arith",), "compare runs every number format")
    add_code_args(p)
    p.add_argument("--common-delay", choices=formats.names(), default=DEFAULT_ARITH,
                   metavar="FORMAT",
                   help="the second table runs every format with this format's computation "
                        "delay (default %(default)s)")
    p.add_argument("--format", choices=FORMATS, default="text", help="report format")


def _compare(args) -> int:
    print(compare_report(_checked_config("compare", args),
                         common_delay=args.common_delay).render(args.format))
    return 0


def _bench_args(p):
    from smc68k.tools.bench import bench
    bench.add_args(p)


def _bench(args) -> int:
    from smc68k.tools.bench import bench
    return bench.main(args)


def _sweep_args(p):
    from smc68k.tools.studies import sweep
    p.add_argument("spec", metavar="SPEC.toml", help="the study (README: Sweeps)")
    p.add_argument("--out", metavar="DIR", required=True, help="folder of the results")
    sweep.add_args(p)


def _sweep(args) -> int:
    from smc68k.tools.studies import sweep
    return sweep.main(args)


def _module_command(module, help_text: str, needs=None) -> Command:
    """The command a module of its own makes (its ``add_args``, ``run`` and ``needs``;
    ``needs`` given here overrides the module's), its ``--help`` the module's summary."""
    return Command(help_text, module.add_args, module.run,
                   needs or getattr(module, "needs", nothing_more),
                   description=doc_summary(module.__doc__))


def _report_args(written_by: str):
    """The options of a report over a study's folder: the folder, where the plots go."""
    def add_args(p):
        p.add_argument("dir", metavar="DIR", help=f"a folder written by smc68k {written_by}")
        p.add_argument("--out", metavar="DIR2", help="folder of the plots (default DIR)")
    return add_args


def _sweep_report(args) -> int:
    from smc68k.tools.studies import sweep_report
    return sweep_report.main(args)


def _preset_args(p, out: str, quick: str):
    """A packaged study's options: ``--out`` (default ``out``), ``--quick`` (``quick`` says
    what it cuts after the run length) and the sweep's own."""
    from smc68k.tools.studies import sweep, sweep_report
    p.add_argument("--out", metavar="DIR", default=out,
                   help="folder of the results and plots (default %(default)s)")
    p.add_argument("--quick", action="store_true",
                   help=f"{sweep_report.QUICK_DURATION_S:g} s runs {quick}")
    sweep.add_args(p)


def _quantization_args(p):
    _preset_args(p, "quantization", "instead of the paper's 4 s")


def _quantization(args) -> int:
    from smc68k.tools.studies import sweep_report
    return sweep_report.quantization(args)


def _reproduces_args(p):
    _preset_args(p, "reproduces", "of a smaller grid")


def _reproduces(args) -> int:
    from smc68k.tools.studies import reproduces_report
    return reproduces_report.reproduces(args)




def _reproduces_report(args) -> int:
    from smc68k.tools.studies import reproduces_report
    return reproduces_report.main(args)


COMMANDS = {
    "run": Command("run the paper's experiment (2-kg load, Table IV, 15 ms) and print a summary",
                   _run_args, _run, _run_needs),
    "figures": Command("draw Figs. 4-9 (runs with and without the load)", _figures_args, _figures),
    "budget": Command("timing budget: does a step fit the sample period at the clock, and where the "
               "cycles go (exit 1 if the worst case does not fit)", _budget_command_args, _budget,
               needs=_budget_needs),
    "listing": Command("the program with each operation's cycles, grouped by firmware line",
                _listing_args, _listing),
    "compare": Command("every number format side by side: tracking, D/A codes, cycles, fit",
                _compare_args, _compare),
    "bench": Command("real-time factor of the loop per format and the warm `smc68k run` time",
              _bench_args, _bench),
    "sweep": Command("a study over factors of the scenario, board and firmware, each run a task on "
              "Dask, the results a Parquet table (resumable)", _sweep_args, _sweep),
    "sweep-report": Command("plots of a sweep: tracking error and chattering against each factor, "
                     "per format", _report_args("sweep"), _sweep_report),
    "quantization": Command("the preset study of the paper's choices (encoder, D/A bits, format, "
                     "period): the sweep, then its report", _quantization_args, _quantization),
    "reproduces": Command("the paper's claims against the emulator: δ x period x electrics x format, "
                   "payload and model mismatch; the sweep, then its report", _reproduces_args,
                   _reproduces),
    "reproduces-report": Command("the chatter-free map, ‖s‖ against Theorem 4.3's bound and the "
                          "robustness plot of a reproduces sweep", _report_args("reproduces"),
                          _reproduces_report),
    "calibrate": _module_command(
        calibrate, "measure the cost tables (lb1sf68, inline code, FFP call statements) on the "
                   "instruction-level 68000 and write them to a user directory",
        needs=everything),
    "rom": _module_command(
        rom, "write the complete firmware as burnt into the EPROM: S-records, ELF with "
             "symbols, the generated assembly"),
    "bsp": _module_command(
        bsp, "the board support package (board.h, crt0.S, board.ld); --build FILE --out DIR: "
             "your C firmware compiled with it into an ELF and S-records for run --image"),
    "pascal": _module_command(
        pascal, "the paper's law in Pascal, compiled by Free Pascal for the 68000: --setup "
                "the compiler, --build OUT the image, --compare it with the traced law and "
                "the --code pascal profile"),
    "wcet": _module_command(
        wcet,
        "a worst-case execution time proved from a linked image (ELF): CFG, loop bounds, "
        "the worst path as an ILP; default the timer handler"),
    "report": _module_command(
        html_report, "one run as one self-contained HTML page: verdict, configuration, "
                     "errors, D/A voltages, sliding variables, cycles against the period, "
                     "the budget per block, exceptions"),
    "scale": _module_command(
        scale, "propose a fixed-point scaling from float64 range logs or proved ranges, bound "
               "its round-off, rank each value's share of the error, choose word lengths "
               "under a tolerance; write it as JSON"),
    "verify-ffp": _module_command(
        verify_ffp, "run the FFP runtime on the instruction-level 68000 against its model: "
                    "result and cycle mismatches"),
    "verify-step": _module_command(
        verify_step, "run the firmware step compiled to 68000 code on the instruction-level "
                     "68000 against the executor: codes, slot words, clocks"),
    "wait-states": _module_command(
        wait_states, "what bus wait states cost the REAL runtimes on the instruction-level "
                     "68000, each case checked against the rule clocks(K) = clocks(0) + "
                     "K (r + w)"),
    # maintainers: the package's bus-cycle tables, measured on the instruction-level 68000
    "bus-counts": _module_command(
        bus_counts, "maintainers: measure the bus cycles of the inline statements, the frames, "
                    "the format statements and the board overheads into the package's "
                    "bus_counts.json"),
    "ffp-bus": _module_command(
        ffp_bus, "maintainers: solve the bus cycles of every FFP block constant from "
                 "verify-ffp's cases into the package's ffp_bus.json (--check: compare)"),
    "ieee32-bus": _module_command(
        ieee32_bus, "maintainers: measure the bus cycles of lb1sf68's routines and statements "
                    "into the package's lb1sf68_bus.json", needs=everything),
}
