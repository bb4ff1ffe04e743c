"""``smc68k scale``: propose a fixed-point scaling from float64 range logs, check it, write JSON.

Runs the experiment in float64 with range logging (with and without the 2-kg
load, plus any ``--scenario FIELD=VALUE`` set the user names), proposes a
fraction length per value for ``--word-bits`` and ``--margin-bits``, runs the
fixed format with it (closed loop, and open loop on the float64 port readings)
and prints/writes per value: firmware name, range, word/fraction length,
overflow count and error against float64.  ``add_fixed_args`` gives the
fixed-format options to any command; ``fixed_unit(args)`` builds the unit.
"""
from __future__ import annotations

import argparse
import json
import sys

from emulator.errors import ConfigError
from emulator.formats.fixed.specialize import OVERFLOW, ROUNDING
from emulator.formats.fixed.unit import CODES, FixedFormat

__all__ = ["add_fixed_args", "fixed_unit", "arith_from_args", "main"]


def add_fixed_args(p) -> None:
    """The fixed-point options (word length, margin, rounding, overflow, scaling file, code)."""
    g = p.add_argument_group("fixed point (--arith fixed)")
    g.add_argument("--word-bits", type=int, default=None, choices=(16, 32),
                   help="word length of every value (default: per value, 16 bits unless the "
                        "value needs 32)")
    g.add_argument("--margin-bits", type=int, default=2,
                   help="integer bits beyond the largest magnitude logged (default 2)")
    g.add_argument("--rounding", default=None, choices=tuple(ROUNDING),
                   help="rounding of every value (default: the scaling's, else nearest)")
    g.add_argument("--overflow", default=None, choices=tuple(OVERFLOW),
                   help="overflow action of every value (default: the scaling's, else "
                        "saturate)")
    g.add_argument("--scaling", metavar="FILE", default=None,
                   help="word and fraction lengths written by smc68k scale (default: from the "
                        "range logs of the experiment with and without the load)")
    g.add_argument("--fixed-code", default="native", choices=CODES,
                   help="native: the statements a 68000 programmer writes (default); exact: "
                        "the exact rational result rounded once, by 64-bit statements")


def fixed_unit(args) -> FixedFormat:
    """The fixed unit the options describe."""
    return FixedFormat(args.word_bits, args.margin_bits, args.rounding, args.overflow,
                       args.scaling, code=args.fixed_code)


_OPTIONS = ("word_bits", "margin_bits", "rounding", "overflow", "scaling", "code")


def arith_from_args(args):
    """``args.arith``, or the fixed unit of the fixed options when they are not the defaults."""
    arith = getattr(args, "arith", "float64")
    if not hasattr(args, "word_bits"):
        return arith
    unit = fixed_unit(args)
    default = FixedFormat()
    changed = [k for k in _OPTIONS if getattr(unit, k) != getattr(default, k)]
    if arith != "fixed":
        if changed:
            raise ConfigError("--arith", "fixed for the options " + ", ".join(
                "--" + ("fixed-code" if k == "code" else k.replace("_", "-")) for k in changed),
                arith)
        return arith
    return unit if changed else "fixed"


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


def main(argv=None) -> int:
    from hostsim.config import Config
    from hostsim.scaling import propose_scaling, report
    from tools.options import summary
    p = argparse.ArgumentParser(prog="smc68k scale", description=summary(__doc__))
    add_fixed_args(p)
    p.add_argument("--scenario", type=_scenario, action="append", default=[],
                   help="one more float64 run to log, FIELD=VALUE of a Scenario "
                        "(e.g. 'disturbance=[[0.5,0,0],[0,0,0]]'); repeatable")
    p.add_argument("--duration", type=float, default=None, help="seconds per run")
    p.add_argument("--out", "-o", default="scaling.json", help="the JSON file to write")
    args = p.parse_args(argv)
    try:
        cfg = Config()
        if args.duration is not None:
            from dataclasses import replace
            cfg = replace(cfg, scenario=replace(cfg.scenario, duration_s=args.duration))
        if args.scaling is not None:
            raise ConfigError("--scaling", "no scaling file: smc68k scale proposes one",
                              args.scaling)
        base = fixed_unit(args)
        scaling, program, max_abs, traces = propose_scaling(cfg, base, args.scenario)
        unit = base.with_scaling(scaling)
        doc = report(cfg, unit, scaling, program, max_abs, traces)
        with open(args.out, "w") as f:
            json.dump(doc, f, indent=1)
    except (ConfigError, OSError) as exc:
        print(f"smc68k scale: {exc}", file=sys.stderr)
        return 2
    _print(doc, sys.stdout)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
