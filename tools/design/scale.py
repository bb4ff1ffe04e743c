"""``smc68k scale``: propose a fixed-point scaling from float64 range logs, check it, write JSON.

Runs the experiment in float64 with range logging (with and without the 2-kg
load, plus any ``--scenario FIELD=VALUE`` set the user names), proposes a
fraction length per value for ``--word-bits`` and ``--margin-bits``, runs the
fixed format with it (closed loop, and open loop on the float64 port readings)
and prints/writes per value: firmware name, range, word/fraction length,
overflow count and error against float64.  The format is :func:`scaled_format`, the
registered one with a scaling per value to propose; its options are its unit's
(``NumberFormat.add_options``), which every command that takes ``--arith`` offers too
(tools.cli.options).
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace

from smc68k.emulator import formats
from smc68k.emulator.errors import ConfigError
from smc68k.hostsim.config import Config
from smc68k.hostsim.scaling import propose_scaling, report
from smc68k.tools.cli.paths import writable_file

__all__ = ["scaled_format", "add_args", "run"]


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


def _print(doc, out) -> None:
    print(f"{'value':38s} {'kind':6s} {'max |v|':>11s} {'Q':>7s} {'ovf':>4s} {'max err':>10s}"
          f"  why", file=out)
    for v in doc["values"]:
        if v["kind"] == "const" and v["word_bits"] == 16:
            continue
        q = f"{v['word_bits']}.{v['frac_bits']}"
        print(f"{v['name'][:38]:38s} {v['kind']:6s} {v['max_abs']:11.4g} {q:>7s} "
              f"{v['overflows']:4d} {v['max_error']:10.3g}  {v['why']}", file=out)
    words = [v["word_bits"] for v in doc["values"]]
    print(f"word lengths: {words.count(16)} values of 16 bits, {words.count(32)} of 32 "
          f"(constants of 16 bits not listed)", file=out)
    for r in doc["runs"]:
        print(f"payload {r['payload_kg']:g} kg: overflows {r['overflows']}, max |dD/A| "
              f"{r['max_abs_dac_delta']} codes, tracking RMS {r['tracking_rms_rad']} rad "
              f"(float64 {r['float64_tracking_rms_rad']})", file=out)


def add_args(p) -> None:
    """The options of ``smc68k scale``: the scaled format's own, the runs, the file."""
    scaled_format().add_options(p)
    p.add_argument("--scenario", type=_scenario, action="append", default=[],
                   help="one more float64 run to log, FIELD=VALUE of a Scenario "
                        "(e.g. 'disturbance=[[0.5,0,0],[0,0,0]]'); repeatable")
    p.add_argument("--duration", type=float, default=None, help="seconds per run")
    p.add_argument("--out", "-o", default="scaling.json", help="the JSON file to write")


def run(args) -> int:
    """``smc68k scale``: propose, check and write the scaling; 0 on success."""
    cfg = Config()
    if args.duration is not None:
        cfg = replace(cfg, scenario=replace(cfg.scenario, duration_s=args.duration))
    if getattr(args, "scaling", None) is not None:
        raise ConfigError("--scaling", "no scaling file: smc68k scale proposes one",
                          args.scaling)
    writable_file(args.out, "--out")
    base = scaled_format().from_options(args)
    scaling, program, max_abs, traces = propose_scaling(cfg, base, args.scenario)
    unit = base.with_scaling(scaling)
    doc = report(cfg, unit, scaling, program, max_abs, traces)
    try:
        with open(args.out, "w") as f:
            json.dump(doc, f, indent=1)
    except OSError as exc:
        sys.stderr.write(f"smc68k scale: cannot write {args.out!r}: {exc}\n")
        _print(doc, sys.stdout)         # what was computed is not lost
        return 1
    _print(doc, sys.stdout)
    print(f"wrote {args.out}")
    return 0
