"""``smc68k calibrate``: measure the 68000 cost tables on the instruction-level 68000.

Writes the cost tables into a directory: by default the user's
(``~/.local/share/smc68k/costs``, emulator.costs.tables.user_dir), or ``--out DIR``,
or with ``--package`` into the package itself (its read-only defaults: for the
project's maintainers).  A run reads a user's tables only when told to
(``SMC68K_COSTS=DIR`` or ``--costs DIR``).  The measured content is
deterministic (the same options give the same tables); each file's
``provenance`` records how it was made (command, seed and sample counts, the
cross-toolchain and machine68k versions, the date).

- ``lb1sf68.json`` (package: emulator/formats/ieee32/): the ieee32 REAL operations as compiled code
  calls GCC's lb1sf68 (rewritten for the 68000, see emulator/iss/lb1sf68.py).
  Per operation: the call statement and its clocks, measured mean/min/max,
  Musashi's total beside the exact one, the worst case found, and the error of
  the routines' replay (emulator/formats/ieee32/replay.py, which gives the
  routines' clocks) on the calibration sample: 0.  Samples: ``--samples`` seeded operand pairs
  (emulator/calibration/sampling.py) plus the directed boundary cases, plus a seeded
  worst-case search (``--search`` bit-flip steps on the replayed routines from the slowest
  of the measured cases and 200,000 more seeded pairs, emulator/calibration/search.py; the
  slowest pair's clocks confirmed on the ISS).
- ``m68000_inline.json`` (package: emulator/costs/): the inline integer opcodes
  (IADD .. IEQ0) as the 68000 code a compiler emits for them, each with its
  instruction sequence, clocks per branch path, and the maximum.
- ``ffp_calls.json`` (package: emulator/formats/ffp/): the statement around each
  FFP routine call (emulator/formats/ffp/costs.py ``CALLS``).
- ``fixed_costs.json`` (package: emulator/formats/fixed/): the clocks of every
  instruction form the fixed-point statements are made of, and the per-bit rates
  of ``MULU.W``, ``MULS.W`` and register-count shifts
  (emulator/formats/fixed/forms.py).

Code profiles (emulator/costs/profiles.py, ``--code PROFILE``; default: every
profile): the ``pascal`` profile's texts are measured into tables of their own beside
the gcc ones: ``m68000_inline.pascal.json`` and ``m68000_inline.pascal-unchecked.json``
(the inline texts with and without the range check, operands at ``d16(A5)``, and the
step's ``frame``: the step's and a procedure's entry and exit), ``ffp_calls.pascal.json``
(the statements and the runtime's Pascal entries around each FFP routine) and
``lb1sf68.pascal.json`` (the same for lb1sf68: the statement's clocks, the routine
apart; the routine's clocks are its code's in both).

It also checks that emulator.formats.ieee32 equals the runtime bit for bit on
every sample (NaN results: NaN-ness only; CMP: lb1sf68's __cmpsf2 gives 1 where
ieee32.cmp gives 2, unordered) and prints the mismatches.

The inline tables are calibrate's own; every other is a format's, named by its unit
(``NumberFormat.calibrations``: a registered format's tables are targets too) and
measured by emulator.calibration.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from smc68k.emulator import formats
from smc68k.emulator.calibration import inline
from smc68k.emulator.costs import inline as inline_costs
from smc68k.emulator.costs import profiles, tables
from smc68k.emulator.formats.unit import Calibration
from smc68k.emulator.errors import ConfigError
from smc68k.tools.cli.options import SEEDS, integer_range
from smc68k.tools.cli.paths import writable_dir

__all__ = ["add_args", "run", "targets", "inline_calibrations", "MAX_SAMPLES", "MAX_SEARCH"]

MAX_SAMPLES = 1_000_000        # operand pairs per op: hours of ISS time already
MAX_SEARCH = 100_000_000       # bit-flip steps per op, on the jitted replay


def inline_calibrations() -> tuple:
    """The inline statements' tables, one per code profile and range-check setting: what
    calibrate measures beside the formats' own (emulator.calibration.inline)."""
    pascal = [profiles.get("pascal", checks) for checks in (True, False)]
    return (Calibration(inline_costs.INLINE_PATH, profiles.DEFAULT, inline.table),
            *(Calibration(inline_costs.table_path(p), p.name, inline.table, {"profile": p})
              for p in pascal))


def targets() -> dict:
    """``{table name: Calibration}``: the inline tables and every registered format's
    (``NumberFormat.calibrations``), the default code profile's first."""
    found = list(inline_calibrations())
    for name in formats.names():
        found += formats.get(name).calibrations()
    found.sort(key=lambda c: c.profile != profiles.DEFAULT)
    return {c.name: c for c in found}


def _write(doc: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")


def _out_dir(args) -> Path | None:
    """The directory to write, checked before any work (None: the package's own)."""
    if args.package:
        return None
    return Path(writable_dir(args.out if args.out else tables.user_dir(), "--out"))


def add_args(p) -> None:
    """The options of ``smc68k calibrate`` (``--only``: one of :func:`targets`)."""
    names = sorted(targets())
    p.add_argument("--samples", type=integer_range(10, MAX_SAMPLES), default=4000,
                   help=f"random operand pairs per op (10 to {MAX_SAMPLES:,}; default %(default)s)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=1,
                   help="seed of the operand sample")
    p.add_argument("--search", type=integer_range(0, MAX_SEARCH), default=200_000,
                   help="worst-case search steps per op (bit flips on the replayed routines, "
                        "from the slowest of 200,000 seeded pairs; default %(default)s)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", metavar="DIR",
                       help="directory for the tables (default: the user's, "
                            "~/.local/share/smc68k/costs; runs read it with --costs DIR)")
    where.add_argument("--package", action="store_true",
                       help="overwrite the package's default tables (maintainers)")
    p.add_argument("--only", choices=names, action="append", metavar="TABLE",
                   help="measure only this table (repeatable; one of "
                        f"{', '.join(names)}; default: all)")
    p.add_argument("--code", metavar="PROFILE", default=None,
                   help=f"measure only the tables of this code profile ({', '.join(profiles.PROFILES)}; "
                        f"default: every profile's)")


def run(args) -> int:
    """``smc68k calibrate``: measure the chosen tables and write them; 0 on success."""
    if args.code is not None and args.code not in profiles.PROFILES:
        raise ConfigError("--code", f"one of {', '.join(profiles.PROFILES)}", args.code)
    out = _out_dir(args)
    chosen = [c for name, c in targets().items() if (not args.only or name in args.only)
              and (args.code is None or c.profile == args.code)]
    paths = {c.name: (out / c.name if out is not None else Path(c.path)) for c in chosen}
    t0 = time.perf_counter()
    for c in chosen:
        _write(c.run(samples=args.samples, seed=args.seed, search=args.search), paths[c.name])
    print(f"wrote {', '.join(str(paths[c.name]) for c in chosen)} in "
          f"{time.perf_counter() - t0:.1f} s")
    if out is not None:
        print(f"runs use them with --costs {out} (or SMC68K_COSTS={out})")
    return 0
