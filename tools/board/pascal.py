"""``smc68k pascal``: the paper's firmware in Pascal, compiled by Free Pascal for the 68000.

``--setup`` builds the cross compiler from Debian's Free Pascal packages into a user cache
(emulator.pascal.fpc; once, about ten seconds).  ``--build --out DIR`` compiles
firmware/pascal with the REAL ``--real ffp`` (our FFP runtime through the Pascal entries
``--code pascal`` prices) or ``--real single`` (FPC's own soft float) and links it with the
board support package into ``DIR/smc-REAL.elf`` and ``.s28``, for ``smc68k run --image``.
``--compare`` builds it and runs it in the closed loop with and without the load (or
``--payload KG``), the traced law in the same format on the image's port readings beside
it: the D/A codes sample by sample, the clocks per firmware block (FPC's, measured and
bound, against the profile's on the same readings), and whether each step fits the period.

Exit 0 when done (``--compare``: the codes agree in at least ``--agree`` of the samples and
the runs pass their verdict), 1 when they do not or the compiler refused the units, 2 on a
bad option or a missing package (its name and the install command).
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss.toolchain import ToolchainError
from smc68k.emulator.pascal import fpc
from smc68k.firmware.pascal import build, shapes
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import configure
from smc68k.tools.cli.paths import writable_dir
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "compare_report", "PAYLOADS"]

#: the paper's two experiments: with the 2-kg load and without it
PAYLOADS = (2.0, 0.0)


def add_args(p) -> None:
    """The options of ``smc68k pascal``."""
    p.add_argument("--setup", action="store_true",
                   help="build Free Pascal's 68000 cross compiler into the user cache (once)")
    p.add_argument("--build", action="store_true",
                   help="compile firmware/pascal and link it with the BSP into OUT")
    p.add_argument("--compare", action="store_true",
                   help="build, run in the loop with and without the load, and compare with "
                        "the traced law and the --code pascal profile")
    p.add_argument("--real", choices=build.REALS, default="ffp",
                   help="the REAL: ffp (our FFP runtime) or single (FPC's soft float); "
                        "default %(default)s")
    p.add_argument("--out", metavar="DIR", help="the folder for the image and the compiled "
                                                "units (--build; --compare: default a "
                                                "temporary one)")
    p.add_argument("--payload", action="append", type=float, metavar="KG",
                   help="--compare's payloads (repeatable; default 2 and 0 kg)")
    p.add_argument("--agree", type=float, default=0.99, metavar="SHARE",
                   help="--compare: the least share of samples whose D/A codes must equal "
                        "the traced law's, 0 to 1 (default %(default)s)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict:
    """The cross binutils and gcc (the link), not libgcc; the ISS for --compare."""
    return {"machine": bool(args.compare), "libgcc": False, "cc": True}


def _fail(message: str, status: int) -> int:
    sys.stderr.write(f"smc68k pascal: {message}\n")
    return status


def run(args) -> int:
    """``smc68k pascal``: set up the compiler, build the image, or compare it."""
    if not (args.setup or args.build or args.compare):
        raise ConfigError("--setup, --build or --compare", "one of them", None)
    if args.build and not args.out:
        raise ConfigError("--out", "a folder for the image (with --build)", None)
    if not 0.0 <= args.agree <= 1.0:
        raise ConfigError("--agree", "a share from 0 to 1", args.agree)
    if args.out:
        writable_dir(args.out, "--out")
    try:
        compiler = fpc.setup(progress=lambda m: sys.stderr.write(f"smc68k pascal: {m}\n"))
        if args.setup and not (args.build or args.compare):
            print(f"smc68k pascal: Free Pascal {fpc.VERSION} for the 68000: {compiler.ppc68k}"
                  f" (system unit in {compiler.rtl_units})")
            return 0
        if args.compare:
            return _compare(args, compiler)
        built = build.build(args.out, args.real, compiler=compiler)
    except fpc.FpcMissing as exc:
        return _fail(f"cannot run: {exc}", 2)
    except (fpc.FpcError, ToolchainError) as exc:
        return _fail(f"the build failed: {exc}", 1)
    image = built.image
    print(Report(f"smc68k pascal: {image.elf.name}, {image.bytes} bytes of EPROM",
                 {"elf": str(image.elf), "srec": str(image.srec), "bytes": image.bytes,
                  "real": args.real, "units": str(built.units)}, [],
                 [f"wrote {image.elf}, {image.srec}; the compiler's assembly in {built.units}",
                  f"run it: smc68k run --image {image.elf}"]).render(args.format))
    return 0


def _compare(args, compiler) -> int:
    from smc68k.tools.board import pascal_check

    payloads = tuple(args.payload) if args.payload else PAYLOADS
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.out or tmp)
        built = build.build(out, args.real, compiler=compiler)
        elf = built.image.elf
        bounds = pascal_check.static_bounds(elf)
        runs, default, traced = {}, Config(), None
        for kg in payloads:
            cfg = configure(payload_kg=kg)
            runs[kg] = pascal_check.check_run(elf, args.real, cfg)
            if repr(cfg) == repr(default):  # the budget's run: the paper's experiment
                traced = runs[kg]["traced"]
        worst = pascal_check.profile_worst_cases(default, args.real, traced)
        shape_rows = None
        if args.real == shapes.REAL:     # the profile's statements call its entries
            shaped = build.build(out / "shapes", shapes.REAL, compiler=compiler,
                                 main=shapes.shapes_unit(), name="shapes")
            shape_rows = pascal_check.statement_shapes(shaped.image.elf,
                                                       shapes.profile_statement_clocks())
        report = compare_report(args.real, built.image.bytes, runs, bounds, worst, args.agree,
                                shape_rows)
    print(report.render(args.format))
    return 0 if report.data["ok"] else 1


def compare_report(real, image_bytes, runs: dict, bounds: dict, worst: dict,
                   agree: float, shape_rows=None) -> Report:
    """The comparison of ``smc68k pascal --compare`` as a Report (``runs``: payload ->
    :func:`tools.board.pascal_check.check_run`; ``shape_rows``:
    :func:`tools.board.pascal_check.statement_shapes`'s, or None)."""
    from smc68k.tools.board import pascal_check

    budget = Config().board.budget_cycles
    first = next(iter(runs.values()))
    agreement_rows, ok = [], True
    for kg, r in runs.items():
        a = r["agreement"]
        passed = a["share"] >= agree and r["verdict"]["ok"]
        ok &= passed
        e = r["trace"].summary()["max_error_rad"]
        agreement_rows.append([f"{kg:g} kg", a["samples"], a["equal"], a["share"],
                               "ok" if r["verdict"]["ok"] else
                               "FAILED " + ", ".join(r["verdict"]["failed"]),
                               max(e), int(r["handler"].max())])
    blocks = pascal_check.block_rows(first, bounds, worst["blocks"])
    fpc_max = max(int(r["handler"].max()) for r in runs.values())
    prof_max = max(int(r["profile_total"].max()) for r in runs.values())
    fits = [["FPC's code, measured (interrupt to RTE, max)", fpc_max],
            ["FPC's code, static bound (smc68k wcet)", bounds["total"]],
            ["--code pascal, on the same readings (max)", prof_max],
            ["--code pascal, static worst case (smc68k budget)", worst["total"]]]
    fits = [[what, c, c / budget, "fits" if c <= budget else "DOES NOT FIT"] if c is not None
            else [what, "", "", "no bound"] for what, c in fits]
    differences = [d for r in runs.values() for d in r["agreement"]["differences"]]
    data = {"real": real, "traced_format": build.FORMAT_OF[real], "image_bytes": image_bytes,
            "budget_cycles": budget, "ok": bool(ok), "agree": agree,
            "runs": {f"{kg:g}": {"samples": r["agreement"]["samples"],
                                 "equal": r["agreement"]["equal"],
                                 "verdict": r["verdict"], "differences":
                                     r["agreement"]["differences"],
                                 "handler_max": int(r["handler"].max()),
                                 "handler_mean": float(r["handler"].mean())}
                     for kg, r in runs.items()},
            "blocks": [dict(zip(("block", "calls", "fpc_mean", "fpc_max", "fpc_bound",
                                 "profile_mean", "profile_max", "profile_worst",
                                 "difference", "per_call"), row)) for row in blocks],
            "fit": [dict(zip(("what", "cycles", "of_budget", "verdict"), row)) for row in fits]}
    tables = [
        Table(f"the image's D/A codes against the traced law in {build.FORMAT_OF[real]}, on "
              "the image's readings", ["payload", "samples", "equal", "share", "verdict",
                                       "max |e| rad", "max cycles"], agreement_rows),
        Table(f"clocks per firmware block (the {next(iter(runs)):g}-kg run): FPC's code "
              "against --code pascal's", ["block", "runtime calls", "FPC mean", "FPC max",
                                          "FPC bound", "profile mean", "profile max",
                                          "profile worst", "FPC - profile",
                                          "per call"], blocks),
        Table(f"does a step fit the {budget:,}-clock period?", ["", "cycles", "of period",
                                                               ""], fits)]
    if shape_rows:
        rows = [[st, calls, prof, fpc, fpc - prof] for st, calls, prof, fpc in shape_rows]
        data["shapes"] = [dict(zip(("statement", "profile_statements", "profile", "fpc",
                                    "difference"), r)) for r in rows]
        tables.insert(2, Table("clocks per statement shape, the routines apart (FPC: its "
                               "procedure's code less its frame, and the Pascal entries)",
                               ["statement", "the profile's statements", "profile", "FPC",
                                "FPC - profile"], rows))
    notes = [
        "compiler: Free Pascal 3.2.2 (ppc68k -O2 -Cp68000 -CfSOFT), a modern compiler with "
        "its own choices, not the one-pass compiler of the early 1980s that --code pascal "
        "reconstructs",
        "FPC mean / max: measured on the board model in the closed loop, each block's "
        "procedure with its callees; FPC bound: smc68k wcet of that procedure; profile: the "
        "traced law priced as --code pascal (its procedure frames inside the blocks, the "
        "board overheads apart) on the same port readings (the encoders at the tick, the "
        "timer's count as the image's step read it); step: FPC's timer_handler itself (its "
        "calls, LINK, UNLK, RTS)",
        "the regressor's sin/cos (SINCOS) calls are counted in the regressor here, where the "
        "firmware calls them; the profile prices their frame in the procedure before them",
    ]
    if bounds["reason"]:
        notes.append(f"smc68k wcet proves no bound of this image: {bounds['reason']}")
    if differences:
        notes.append(f"{len(differences)} differing samples listed in --format json "
                     f"(first: sample {differences[0]['sample']}, image {differences[0]['image']}"
                     f", traced {differences[0]['traced']})")
    title = (f"smc68k pascal --compare: the paper's law in Pascal (REAL {real}), "
             f"{image_bytes:,} bytes of EPROM")
    return Report(title, data, tables, notes)
