"""The m68k cross toolchain: find it, assemble and link flat 68000 images.

``missing()`` is the one check that every ISS-dependent test and command uses
to skip with a reason.  ``assemble()`` turns 68000 assembly sources (and
already-built objects) into an :class:`Image`: the flat bytes of the program
linked at a fixed base address plus its symbol table, read back from the ELF
file that the linker wrote.

The assembler runs with ``-m68000`` (it refuses 68020+ instructions and
addressing modes) and ``--register-prefix-optional`` (so both ``%d0`` and
``d0`` name a register).  Sections are laid out in the order
``.text, .rodata, .data, .bss`` from ``base``; the flat image covers them all
(``.bss`` as zeros), so loading it resets every writable variable.
"""

from __future__ import annotations

import dataclasses
import glob
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Iterable, Mapping, Sequence, Union

__all__ = ["Image", "ToolchainError", "ToolchainMissing", "missing", "tools", "assemble", "objdump",
           "extract_objects", "package_versions", "libgcc_path", "compiler", "PREFIX"]

PREFIX = "m68k-linux-gnu-"
_TOOLS = ("as", "ld", "objcopy", "nm", "objdump", "ar")
_LIBGCC_GLOB = "/usr/lib/gcc-cross/m68k-linux-gnu/*/libgcc.a"
INSTALL_TOOLCHAIN = "apt-get install binutils-m68k-linux-gnu gcc-m68k-linux-gnu"
INSTALL_MACHINE68K = "pip install 'smc68k[iss]'"

Source = Union[str, os.PathLike, tuple]


class ToolchainError(RuntimeError):
    """A cross tool is missing or failed; the message carries its stderr."""


class ToolchainMissing(ToolchainError):
    """A cross tool is not installed (the message says how to install it)."""


def tools() -> dict[str, str]:
    """Paths of the cross tools that are found (``{"as": "/usr/bin/m68k-linux-gnu-as", ...}``)."""
    found = {}
    for t in _TOOLS:
        p = shutil.which(PREFIX + t)
        if p:
            found[t] = p
    return found


def libgcc_path() -> str | None:
    """Path of gcc-m68k-linux-gnu's ``libgcc.a`` (newest GCC version), or None."""
    hits = sorted(glob.glob(_LIBGCC_GLOB), key=lambda p: [int(x) if x.isdigit() else x
                                                           for x in Path(p).parent.name.split(".")])
    return hits[-1] if hits else None


def compiler() -> str:
    """Path of the cross C compiler (``m68k-linux-gnu-gcc``: the board support package's
    images); :class:`ToolchainMissing` saying how to install it."""
    p = shutil.which(PREFIX + "gcc")
    if p is None:
        raise ToolchainMissing(f"{PREFIX}gcc not found ({INSTALL_TOOLCHAIN})")
    return p


def missing(machine: bool = True, libgcc: bool = True, cc: bool = False) -> str | None:
    """Why the instruction-level 68000 cannot run here, or None if everything is installed.

    ``machine`` also requires the machine68k package, ``libgcc`` the m68k ``libgcc.a``
    (the lb1sf68 reference), ``cc`` the cross C compiler.  The reason says how to install
    what is missing.
    """
    reasons = []
    if machine:
        try:
            import machine68k  # noqa: F401
        except ImportError:
            reasons.append(f"machine68k is not installed ({INSTALL_MACHINE68K})")
    have = tools()
    absent = [PREFIX + t for t in _TOOLS if t not in have]
    if absent:
        reasons.append(f"{', '.join(absent)} not found ({INSTALL_TOOLCHAIN})")
    if cc and shutil.which(PREFIX + "gcc") is None:
        reasons.append(f"{PREFIX}gcc not found ({INSTALL_TOOLCHAIN})")
    if libgcc and libgcc_path() is None:
        reasons.append(f"libgcc.a of gcc-m68k-linux-gnu not found at {_LIBGCC_GLOB} "
                       f"({INSTALL_TOOLCHAIN})")
    return "; ".join(reasons) or None


def _tool(name: str) -> str:
    p = tools().get(name)
    if p is None:
        raise ToolchainMissing(f"{PREFIX}{name} not found ({INSTALL_TOOLCHAIN})")
    return p


def _run(args: Sequence[str], what: str, cwd: str | None = None) -> str:
    proc = subprocess.run(list(args), capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        raise ToolchainError(f"{what} failed (exit {proc.returncode}):\n"
                             f"{proc.stderr.strip() or proc.stdout.strip()}")
    return proc.stdout


@dataclasses.dataclass(frozen=True)
class Image:
    """A linked 68000 program: ``data`` is loaded at ``base``.

    ``symbols`` maps every defined label (global and local; the first of
    duplicate local names wins) to its address, ``sizes`` to its ``.size`` if
    the source gave one.  ``writable`` is the address where ``.data`` begins
    (everything below it is code and constants).  ``disassembly`` is
    ``objdump -d`` of the linked program.
    """

    base: int
    data: bytes
    symbols: Mapping[str, int]
    sizes: Mapping[str, int]
    writable: int
    disassembly: str

    @property
    def end(self) -> int:
        """First address after the image."""
        return self.base + len(self.data)

    def address(self, name: str) -> int:
        """Address of symbol ``name``; KeyError naming the symbol if it is not defined."""
        try:
            return self.symbols[name]
        except KeyError:
            raise KeyError(f"symbol {name!r} is not defined in the image") from None

    def symbol_at(self, addr: int) -> str:
        """``name+offset`` of the nearest symbol at or below ``addr`` (for messages)."""
        best, ba = None, -1
        for n, a in self.symbols.items():
            if ba < a <= addr:
                best, ba = n, a
        return f"{best}+{addr - ba:#x}" if best is not None else f"{addr:#x}"


_LINKER_SCRIPT = """\
SECTIONS
{{
  . = {base:#x};
  .text : {{ *(.text .text.*) }}
  .rodata : {{ *(.rodata .rodata.*) }}
  . = ALIGN(4);
  __image_writable = .;
  .data : {{ *(.data .data.*) }}
  .bss : {{ *(.bss .bss.* COMMON) }}
  . = ALIGN(4);
  __image_end = .;
  /DISCARD/ : {{ *(.note.*) *(.comment) *(.eh_frame) }}
}}
"""


def _write_sources(sources: Iterable[Source], tmp: Path) -> list[Path]:
    """Copy (name, text) pairs into ``tmp``; return the list of .s paths to assemble."""
    paths = []
    for i, src in enumerate(sources):
        if isinstance(src, tuple):
            name, text = src
            p = tmp / f"src{i}_{Path(name).name}"
            if p.suffix != ".s":
                p = p.with_suffix(".s")
            p.write_text(text)
            paths.append(p)
        else:
            p = Path(src)
            if not p.is_file():
                raise ToolchainError(f"assembly source {str(p)!r} does not exist")
            paths.append(p)
    return paths


def assemble(sources: Iterable[Source], base: int = 0x1000, objects: Iterable[os.PathLike] = (),
             defsyms: Mapping[str, int] | None = None, asflags: Sequence[str] = (),
             script: str | None = None, elf_out: os.PathLike | None = None) -> Image:
    """Assemble 68000 sources, link them with ``objects`` at ``base``, return the :class:`Image`.

    ``sources``: paths of ``.s`` files, or ``(name, text)`` pairs.  ``defsyms``:
    absolute symbols given to the linker (``--defsym name=value``).  ``asflags``:
    extra assembler options.  ``script``: a linker script instead of the flat layout (it
    defines ``__image_writable`` and ``__image_end``; the image holds the load addresses
    from ``base``, emulator.rom's EPROM); ``elf_out``: keep the linked ELF there.  Raises :class:`ToolchainError` with the tool's
    message on any assembler or linker error (unknown instruction, undefined
    symbol, ...).
    """
    if not 0 <= base < 1 << 24 or base % 2:
        raise ValueError(f"base: must be an even 24-bit address (got {base:#x})")
    asm, ld, objcopy, nm = _tool("as"), _tool("ld"), _tool("objcopy"), _tool("nm")
    script_text = script
    with tempfile.TemporaryDirectory(prefix="smc68k-as-") as td:
        tmp = Path(td)
        objs = []
        for i, src in enumerate(_write_sources(sources, tmp)):
            obj = tmp / f"obj{i}.o"
            _run([asm, "-m68000", "--register-prefix-optional", "-I", str(src.parent),
                  *asflags, "-o", str(obj), str(src)], f"{PREFIX}as {src.name}")
            objs.append(str(obj))
        objs += [str(Path(o)) for o in objects]
        if not objs:
            raise ValueError("sources: nothing to link")
        script = tmp / "image.ld"
        script.write_text(_LINKER_SCRIPT.format(base=base) if script_text is None else script_text)
        elf = tmp / "image.elf"
        extra = []
        for k, v in (defsyms or {}).items():
            extra += ["--defsym", f"{k}={int(v):#x}"]
        _run([ld, "-nostdlib", "-static", "-T", str(script), *extra, "-o", str(elf), *objs],
             f"{PREFIX}ld")
        binf = tmp / "image.bin"
        _run([objcopy, "-O", "binary", "--gap-fill", "0", str(elf), str(binf)], f"{PREFIX}objcopy")
        symbols, sizes = {}, {}
        for line in _run([nm, "-S", "--defined-only", "-n", str(elf)], f"{PREFIX}nm").splitlines():
            parts = line.split()
            if len(parts) == 4:
                addr, size, kind, name = parts
            elif len(parts) == 3:
                (addr, kind, name), size = parts, None
            else:
                continue
            if kind in "aAN":
                continue
            symbols.setdefault(name, int(addr, 16))
            if size is not None:
                sizes.setdefault(name, int(size, 16))
        end = symbols["__image_end"]
        data = binf.read_bytes() if binf.exists() else b""
        start = _first_loaded(elf)
        if data and start != base:
            # objcopy starts the flat file at the lowest loaded section.
            data = bytes(start - base) + data
        data = data[: end - base] + bytes(max(0, end - base - len(data)))
        dis = _run([_tool("objdump"), "-d", str(elf)], f"{PREFIX}objdump")
        if elf_out is not None:
            shutil.copyfile(elf, elf_out)
        return Image(base=base, data=data, symbols=symbols, sizes=sizes,
                     writable=symbols["__image_writable"], disassembly=dis)


def _first_loaded(elf: Path) -> int:
    """Lowest address of a section with contents (where ``objcopy -O binary`` starts)."""
    lines = _run([_tool("objdump"), "-h", str(elf)], f"{PREFIX}objdump -h").splitlines()
    lows = []
    for head, flags in zip(lines, lines[1:]):
        parts = head.split()
        if len(parts) >= 7 and parts[0].isdigit() and "LOAD" in flags and "CONTENTS" in flags \
                and int(parts[2], 16) > 0:
            lows.append(int(parts[3], 16))
    return min(lows, default=0)


def objdump(path: os.PathLike, *flags: str) -> str:
    """``objdump -d -r`` (plus ``flags``) of an object file, as text."""
    return _run([_tool("objdump"), "-d", "-r", *flags, str(path)], f"{PREFIX}objdump")


def extract_objects(archive: os.PathLike, members: Sequence[str], dest: os.PathLike) -> list[Path]:
    """Extract ``members`` of an ``ar`` archive into ``dest``; return their paths."""
    dest = Path(dest)
    _run([_tool("ar"), "x", str(Path(archive).resolve()), *members], f"{PREFIX}ar x", cwd=str(dest))
    out = [dest / m for m in members]
    for p in out:
        if not p.exists():
            raise ToolchainError(f"{p.name} is not a member of {archive}")
    return out


def package_versions(packages: Sequence[str] = ("binutils-m68k-linux-gnu", "gcc-m68k-linux-gnu",
                                                 "libgcc-12-dev-m68k-cross")) -> dict[str, str]:
    """Debian package versions from ``dpkg-query -W`` ("" for a package it does not know)."""
    out = {}
    for p in packages:
        proc = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", p],
                              capture_output=True, text=True)
        out[p] = proc.stdout.strip() if proc.returncode == 0 else ""
    return out
