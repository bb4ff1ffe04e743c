"""``smc68k scale``: propose a fixed-point scaling, prove its ranges, bound its round-off, write JSON.

Runs the experiment in float64 with range logging (with and without the 2-kg
load, plus any ``--scenario FIELD=VALUE`` set the user names) and proves every
value's range over the declared inputs (the joints' travel or a tracking envelope, the
speed limit, the trajectory's range; hostsim.input_bounds).  The proposal takes each
value's fraction length from its logged magnitude plus ``--margin-bits``, or with
``--static`` from its proved magnitude plus its round-off bound (no overflow possible,
no saturation check); ``--optimize --tolerance RAD`` chooses each value's word length
instead (hostsim.wordlengths).  The fixed format then runs with it (closed loop, and
open loop on the float64 port readings), and the command prints and writes per value:
firmware name, logged and proved range, word/fraction length, overflow count, error
against float64 and its bound, and the D/A codes' round-off bound;
``--contributions`` adds each value's share of the error (hostsim.contributions).
The format is :func:`scaled_format`, the registered one with a scaling per value to
propose; its options are its unit's (``NumberFormat.add_options``).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import replace

from smc68k.emulator import formats
from smc68k.emulator.errors import ConfigError, within
from smc68k.hostsim.config import Config
from smc68k.hostsim.input_bounds import MARGIN, TRAVEL_RAD, input_bounds
from smc68k.hostsim.proved_scaling import (dac_bound, format_magnitudes, proved_scaling,
                                            static_analysis)
from smc68k.hostsim.scaling import propose_scaling, report
from smc68k.hostsim.simulate import simulate
from smc68k.tools.cli.options import integer_range
from smc68k.tools.cli.paths import writable_file
from smc68k.tools.cli.progress import progress_to
from smc68k.tools.design import scale_tables

__all__ = ["scaled_format", "add_args", "run", "MAX_TOLERANCE_RAD"]

#: The largest --tolerance: a tenth of a turn of error.
MAX_TOLERANCE_RAD = 0.6
#: The most Dask workers --contributions starts.
MAX_WORKERS = 64


def scaled_format():
    """The format ``smc68k scale`` works for: the first registered unit with a scaling per
    value to propose (``NumberFormat.proposes_scaling``; built in, fixed point)."""
    return next(unit for unit in map(formats.get, formats.names()) if unit.proposes_scaling)


def _scenario(text):
    key, _, value = text.partition("=")
    if not key or not value:
        raise argparse.ArgumentTypeError(f"FIELD=VALUE (a Scenario field), not {text!r}")
    try:
        return {key: json.loads(value.replace("(", "[").replace(")", "]"))}
    except ValueError:
        raise argparse.ArgumentTypeError(f"{key}: a JSON value, not {value!r}") from None


def add_args(p) -> None:
    """The options of ``smc68k scale``: the scaled format's own, the runs, the analysis,
    the file."""
    scaled_format().add_options(p)
    p.add_argument("--scenario", type=_scenario, action="append", default=[],
                   help="one more float64 run to log, FIELD=VALUE of a Scenario "
                        "(e.g. 'disturbance=[[0.5,0,0],[0,0,0]]'); repeatable")
    p.add_argument("--duration", type=float, default=None, help="seconds per run")
    p.add_argument("--out", "-o", default="scaling.json", help="the JSON file to write")
    g = p.add_argument_group("static analysis (the declared inputs the proof rests on)")
    g.add_argument("--static", action="store_true",
                   help="fraction lengths from the proved ranges plus their round-off "
                        "bound: no value can overflow, no saturation check")
    g.add_argument("--travel", type=float, default=TRAVEL_RAD, metavar="RAD",
                   help="each joint's travel about 0 (default π rad)")
    g.add_argument("--input-margin", type=float, default=MARGIN, metavar="SHARE",
                   help=f"share added to the travel and to the speed limit (default {MARGIN})")
    g.add_argument("--envelope", type=float, default=None, metavar="RAD",
                   help="instead of the travel: the joints within RAD of the desired "
                        "trajectory (the proof holds while the run tracks that well)")
    g.add_argument("--speed-envelope", type=float, default=None, metavar="RAD_S",
                   help="instead of the speed limit: the speed estimates within RAD_S of the "
                        "desired speed")
    d = p.add_argument_group("design")
    d.add_argument("--contributions", action="store_true",
                   help="each value's share of the error: quantized alone, the rest float64, "
                        "ranked")
    d.add_argument("--optimize", action="store_true",
                   help="choose 16 or 32 bits per value: the least static worst case whose "
                        "max |e| stays within --tolerance of float64's")
    d.add_argument("--tolerance", type=float, default=None, metavar="RAD",
                   help=f"with --optimize: max |e| above float64's with the same delay, "
                        f"0 to {MAX_TOLERANCE_RAD} rad")
    d.add_argument("--plot", default=None, metavar="PNG",
                   help="with --optimize: the front's picture (default: beside --out)")
    d.add_argument("--workers", type=integer_range(1, MAX_WORKERS), default=1, metavar="N",
                   help="with --contributions: Dask worker processes (default 1: in this "
                        "process)")
    d.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="with --contributions: a running Dask scheduler instead")


def _check(args) -> None:
    """Refuse option combinations and values before any work."""
    if getattr(args, "scaling", None) is not None:
        raise ConfigError("--scaling", "no scaling file: smc68k scale proposes one",
                          args.scaling)
    if args.optimize:
        if args.tolerance is None:
            raise ConfigError("--tolerance", f"a tolerance with --optimize, 0 to "
                                             f"{MAX_TOLERANCE_RAD} rad", None)
        within("--tolerance", args.tolerance, 0.0, MAX_TOLERANCE_RAD, "rad")
        if args.word_bits is not None:
            raise ConfigError("--word-bits", "no word length with --optimize (it chooses "
                                             "them)", args.word_bits)
    elif args.tolerance is not None:
        raise ConfigError("--tolerance", "only with --optimize", args.tolerance)
    within("--travel", args.travel, 1e-6, 2 * math.pi, "rad")
    within("--input-margin", args.input_margin, 0.0, 10.0)
    writable_file(args.out, "--out")
    if args.optimize:
        writable_file(_plot_path(args), "--plot")


def _plot_path(args) -> str:
    if args.plot:
        return args.plot
    stem = args.out[:-5] if args.out.endswith(".json") else args.out
    return stem + "-front.png"


def _mapper(args):
    """``(map, close)``: in this process, or over Dask workers."""
    if args.workers == 1 and args.scheduler is None:
        return map, lambda: None
    try:
        from smc68k.tools.studies.sweep_cluster import client_for
    except ImportError:
        raise ConfigError("--workers", "1 without dask (pip install 'smc68k[sweep]')",
                          args.workers) from None
    ctx = client_for(args.scheduler, args.workers)
    client = ctx.__enter__()
    return (lambda f, *its: client.gather(client.map(f, *its, pure=False)),
            lambda: ctx.__exit__(None, None, None))


def run(args) -> int:
    """``smc68k scale``: propose, check and write the scaling; 0 on success."""
    cfg = Config()
    if args.duration is not None:
        cfg = replace(cfg, scenario=replace(cfg.scenario, duration_s=args.duration))
    _check(args)
    bounds = input_bounds(cfg, args.travel, args.input_margin, args.envelope,
                          args.speed_envelope)
    base = scaled_format().from_options(args)
    scaling, program, max_abs, traces = propose_scaling(cfg, base, args.scenario)
    analysis = static_analysis(program, bounds)
    search = None
    if args.static:
        scaling, bound = proved_scaling(program, base, analysis, max_abs)
    if args.optimize:
        from smc68k.hostsim.wordlengths import search as word_search
        magnitude, proved = max_abs, False
        if args.static:
            magnitude, proved = format_magnitudes(analysis, bound, max_abs)
        try:
            with progress_to(len(program.real_init), "scale --optimize: values tried") as progress:
                search = word_search(cfg, base, program, magnitude, args.tolerance, proved,
                                     args.scenario, progress)
        except ValueError as exc:
            sys.stderr.write(f"smc68k scale: --optimize: {exc}; a larger --tolerance (the "
                             f"closed loop's max |e| moves by a few mrad under any change "
                             f"of its arithmetic: the sliding mode's chattering)\n")
            return 1
        scaling = search.scaling
    unit = base.with_scaling(scaling)
    bound = dac_bound(program, unit, bounds)
    doc = report(cfg, unit, scaling, program, max_abs, traces, analysis, bound)
    if search is not None:
        doc["optimize"] = search.to_json()
        doc["optimize"]["plot"] = _plot_path(args)
        scale_tables.plot_front(search, _plot_path(args))
    if args.contributions:
        from smc68k.hostsim.contributions import contributions
        fixed = simulate(replace(cfg, scenario=replace(cfg.scenario, arith=unit)))
        delay = fixed.summary()["cycles"]["mean"] / cfg.board.clock_hz
        mapper, close = _mapper(args)
        try:
            with progress_to(len(program.real_init), "scale --contributions") as progress:
                ranked = contributions(cfg, unit, scaling, program, delay, args.scenario,
                                       mapper, progress)
        finally:
            close()
        doc["contributions_delay_s"] = delay
        by_slot = {}
        for rank, c in enumerate(ranked, 1):
            for s in c.slots:
                by_slot[s] = dict(c.to_json(), rank=rank)
        for v in doc["values"]:
            v["contribution"] = by_slot.get(v["slot"])
        doc["contributions"] = [c.to_json() for c in ranked]
    try:
        with open(args.out, "w") as f:
            json.dump(doc, f, indent=1)
    except OSError as exc:
        sys.stderr.write(f"smc68k scale: cannot write {args.out!r}: {exc}\n")
        scale_tables.print_report(doc, sys.stdout)   # what was computed is not lost
        return 1
    scale_tables.print_report(doc, sys.stdout)
    print(f"wrote {args.out}")
    return 0
