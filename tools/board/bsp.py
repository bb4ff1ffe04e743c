"""``smc68k bsp``: the board support package, and firmware of your own built with it.

``smc68k bsp`` prints where the package's ``board.h``, ``crt0.S`` and ``board.ld`` are and
the compiler command they take (emulator/rom/bsp).  ``smc68k bsp --build FILE... --out
DIR`` compiles and links C (and assembly) sources with them, ``m68k-linux-gnu-gcc -m68000``
and libgcc, into ``DIR/NAME.elf`` (every symbol, for ``smc68k run --image`` and its
``--probe``) and ``DIR/NAME.s28`` (the EPROM as S0/S2/S8 records), and prints the memory
it takes.  The complete example: ``smc68k bsp --build firmware/c/pd.c --out build/pd``.
Exit 0 when built, 1 when the compiler or linker refused the sources (their message
printed), 2 on a bad option or a missing cross compiler.
"""
from __future__ import annotations

import sys

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss.toolchain import ToolchainError, ToolchainMissing
from smc68k.emulator.rom import bsp
from smc68k.emulator.rom import memory_map as M
from smc68k.tools.cli.paths import readable_file, writable_dir
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run"]


def add_args(p) -> None:
    """The options of ``smc68k bsp``: the sources, the folder, compiler flags, the format."""
    p.add_argument("--build", nargs="+", metavar="FILE",
                   help="C, .S or .s sources to compile and link with the BSP into "
                        "OUT/NAME.elf and OUT/NAME.s28 (the C PD example: smc68k bsp "
                        "--build firmware/c/pd.c --out build/pd; then smc68k run --image "
                        "build/pd/pd.elf)")
    p.add_argument("--out", metavar="DIR", help="the folder for NAME.elf and NAME.s28 "
                                                "(with --build)")
    p.add_argument("--name", help="the files' name (default: the first source's)")
    p.add_argument("--cflag", action="append", default=[], metavar="FLAG",
                   help="one more compiler option (repeatable; e.g. --cflag=-O1, "
                        "--cflag=-DSAMPLE_PERIOD_CLOCKS=80000)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict | None:
    """The cross compiler and libgcc to build (none to show the package)."""
    return {"machine": False, "libgcc": True, "cc": True} if args.build else None


def run(args) -> int:
    """``smc68k bsp``: show the package, or build an image with it."""
    if not args.build:
        if args.out or args.name or args.cflag:
            raise ConfigError("--build", "given with --out, --name or --cflag (the sources)",
                              None)
        rows = [[name, str(bsp.BSP_DIR / name)] for name in bsp.FILES]
        data = {"dir": str(bsp.BSP_DIR), "files": dict(rows),
                "command": bsp.compile_command(["YOUR.c"], "YOUR.elf")
                if _have_compiler() else None}
        notes = [("build: " + " ".join(data["command"])) if data["command"] else
                 "build: m68k-linux-gnu-gcc is not installed"]
        print(Report("smc68k bsp: the board support package", data,
                     [Table("files", ["file", "path"], rows)], notes).render(args.format))
        return 0
    if not args.out:
        raise ConfigError("--out", "a folder for the image (with --build)", None)
    sources = [readable_file(s, "--build") for s in args.build]
    writable_dir(args.out, "--out")
    try:
        built = bsp.build_image(sources, args.out, name=args.name, cflags=args.cflag)
    except ToolchainMissing as exc:
        sys.stderr.write(f"smc68k bsp: cannot run: {exc}\n")
        return 2
    except ToolchainError as exc:
        sys.stderr.write(f"smc68k bsp: the build failed: {exc}\n")
        return 1
    sym = built.symbols
    ram = sym["__bss_end"] - M.RAM
    rows = [["EPROM", f"{M.EPROM:#08x}", built.bytes, f"of {M.EPROM_BYTES} bytes"],
            ["RAM .data + .bss", f"{M.RAM:#08x}", ram, f"stack from {M.STACK_TOP:#08x} down"]]
    data = {"elf": str(built.elf), "srec": str(built.srec), "bytes": built.bytes,
            "ram_bytes": ram, "reset_pc": sym["bsp_reset"],
            "timer_handler": sym.get("timer_handler")}
    notes = [f"wrote {built.elf}, {built.srec}",
             f"run it: smc68k run --image {built.elf}"]
    print(Report(f"smc68k bsp: {built.elf.name}, {built.bytes} bytes of EPROM", data,
                 [Table("memory", ["region", "address", "bytes", ""], rows)],
                 notes).render(args.format))
    return 0


def _have_compiler() -> bool:
    try:
        bsp.compile_command([], "")
    except ToolchainMissing:
        return False
    return True
