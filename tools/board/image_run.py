"""``smc68k run --image FILE``: the options, the run and what its report adds.

The image (ELF or S-records, emulator.rom.image_file) runs on the board model in the
closed loop (hostsim.image_loop); the rest of ``smc68k run`` (summary, verdict, ``--out``'s
trace and figures, ``--check``) is the command's own.  Bad input is a one-line error
naming the option (exit 2): a missing file or one that is neither format (``--image``), a
malformed spec or unknown symbol (``--probe``), an option of the traced firmware's runs
(``--dac-timing step-end``, ``--delay-*``).  A fault in the image's start-up is one line
and exit 1; a fault later stops the run and is its status, the trace kept up to it.
"""
from __future__ import annotations

import sys

import numpy as np

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss.target import CPUFault
from smc68k.emulator.rom.image_file import ImageFileError, load_image
from smc68k.hostsim.image_loop import PROBE_TYPES, parse_probe, simulate_image
from smc68k.tools.cli.progress import progress_to
from smc68k.tools.reports.report import Table

__all__ = ["add_image_args", "simulate", "judged", "annotate", "DESIRED"]

DESIRED = ("paper", "none")


def add_image_args(p) -> None:
    """``--image``, ``--probe`` and ``--desired`` (an argument group of ``smc68k run``)."""
    g = p.add_argument_group("an image of your own (ELF or S-records; emulator/rom/bsp builds "
                             "one: smc68k bsp --build)")
    g.add_argument("--image", metavar="FILE",
                   help="run this EPROM image on the board model (the ISS engine's loop, "
                        "each D/A code at its store) instead of a traced firmware")
    g.add_argument("--probe", action="append", default=[], metavar="NAME:TYPE:SCALE",
                   help="with --image: record the ELF symbol NAME (or NAME+OFFSET bytes) each "
                        f"sample, TYPE one of {', '.join(PROBE_TYPES)}, times SCALE "
                        "(e.g. e:int16:5.236e-5); repeatable")
    g.add_argument("--desired", choices=DESIRED, default="paper",
                   help="with --image: the tracking error against the paper's 4-3-4 path "
                        "(default) or none")


def simulate(args, cfg, delay):
    """The trace of ``args.image``'s run under ``cfg`` (None after a start-up fault, its
    line written); ConfigError naming the option for bad input."""
    if args.dac_timing != "store":
        raise ConfigError("--dac-timing", "store with --image (an image has no step whose "
                                          "end the emulator's law times)", args.dac_timing)
    if delay:
        raise ConfigError("--delay-of / --delay-s", "not given with --image (the board times "
                                                    "the image's own code)", delay)
    try:
        image = load_image(args.image)
    except ImageFileError as exc:
        raise ConfigError("--image", "an ELF file or Motorola S-records of an EPROM image",
                          str(exc)) from None
    probes = []
    for spec in args.probe:
        try:
            probes.append(parse_probe(spec, image))
        except ConfigError as exc:
            raise ConfigError("--probe", exc.allowed, exc.got) from None
        if [p.name for p in probes].count(probes[-1].name) > 1:
            raise ConfigError("--probe", "each NAME once (a trace keeps one value per name)",
                              spec)
    try:
        with progress_to(cfg.n_samples(), "ISS", enabled=not args.json) as progress:
            return simulate_image(image, cfg, probes=probes, desired=args.desired == "paper",
                                  progress=progress, name=str(args.image))
    except CPUFault as exc:
        sys.stderr.write(f"smc68k run: fault in the image's start-up: {exc}\n")
        return None


def judged(verdict: dict, args) -> dict:
    """The verdict, its tracking check not judged with ``--desired none``."""
    if args.desired == "paper":
        return verdict
    checks = dict(verdict["checks"], tracking={"ok": True, "value": None,
                                               "limit": "none (--desired none)"})
    failed = [name for name in verdict["failed"] if name != "tracking"]
    return {"ok": not failed, "failed": failed, "checks": checks}


def annotate(report, trace) -> None:
    """What the image's run adds to ``smc68k run``'s report: the probes' figures, the
    image and its handler's clocks (the format's exception events are not seen here)."""
    m, iss = trace.meta["image"], trace.meta["iss"]
    report.tables[:] = [t for t in report.tables if not t.title.startswith("exception")]
    if trace.probes:
        rows = []
        for name, (kind, scale, address) in m["probes"].items():
            v = trace.probes[name]
            rows.append([name, f"{address:#x}", kind, f"{scale:g}",
                         *([float(v.min()), float(v.max()), float(v[-1])] if len(v) else
                           ["-", "-", "-"])])
        report.tables.append(Table("probes (by ELF symbol, scaled)",
                                   ["probe", "address", "type", "scale", "min", "max", "last"],
                                   rows))

    def span(a):                        # -1: a sample that stored no code on that channel
        a = a[a >= 0]
        return f"{int(a.min())}..{int(a.max())}" if a.size else "-"
    stores = np.asarray(iss["dac_stores"], np.int64).reshape(-1, 2)
    taken = np.asarray(iss["taken"], np.int64)
    report.notes.append(
        f"image {trace.meta['firmware']}: {m['bytes']} bytes of EPROM ({m['source']}), start-up "
        f"{m['startup_clocks']} clocks, EPROM intact {m['rom_intact']}; the handler "
        f"{span(trace.cycles)} clocks from the interrupt to RTE, taken {span(taken)} "
        f"clocks after the tick, D/A1 / D/A2 stored {span(stores[:, 0])} / "
        f"{span(stores[:, 1])} clocks after it; {m['wall_s']:.2f} s wall")
    if trace.meta["desired"] == "none":
        report.notes.append("no desired path (--desired none): the tracking error is not "
                            "computed")
    report.data["engine"] = {"engine": "iss", "image": m}
    report.data["desired"] = trace.meta["desired"]
