"""The board support package: C (or assembly) firmware of your own for the smc68k board.

Files (shipped with the package, in this folder; :data:`BSP_DIR`):

- ``board.h``: the memory map of emulator/rom/memory_map.py for C and assembly: the
  encoder registers ``ENC1``/``ENC2`` (16-bit counters latched at the tick), the D/A
  registers ``DAC1``/``DAC2`` (12-bit codes, ``DAC_MID`` = 0 V), the timer (``TIMER_TCR``,
  ``TIMER_TSR``, ``TIMER_TPR``, ``TIMER_TCNT``: ticks since start, the sample's number),
  the fault ``LED``, the vector numbers (``TIMER_VECTOR`` 64, ``VEC_ILLEGAL_INSTRUCTION``,
  ...) and ``SAMPLE_PERIOD_CLOCKS`` (120,000: 15 ms at 8 MHz);
- ``crt0.S``: the vector table (SSP, reset PC, vector 64 to the timer's wrapper, every
  other vector to a stub that writes its number to the LED port and stops) and start-up:
  ``.data`` copied from EPROM, ``.bss`` cleared, ``board_init()`` if defined, the timer
  programmed and started, interrupts on, the background loop ``bsp_idle`` (``BRA.S`` to
  itself, where the board takes the interrupt);
- ``board.ld``: the linker script (EPROM at 0, RAM at 0x10000, the stack at its top).

The image defines ``void timer_handler(void)``: it runs on every tick with the timer's flag
already cleared, reads ``ENC1``/``ENC2`` and writes ``DAC1``/``DAC2``.  Build it with

    m68k-linux-gnu-gcc -m68000 -nostdlib -ffreestanding -O2 -I BSP_DIR -T BSP_DIR/board.ld \\
        BSP_DIR/crt0.S your.c -lgcc -o your.elf

(``-lgcc``: multiplication, division and, for code that uses ``float``, the soft float of
libgcc), or with ``smc68k bsp --build your.c --out DIR`` (:func:`build_image`), which also
writes the EPROM's S-records; run it in the closed loop with ``smc68k run --image
DIR/your.elf``.  ``firmware/c/pd.c`` is a complete example: the PD law of firmware/pd.py in
16-bit fixed point.
"""
from __future__ import annotations

import dataclasses
import subprocess
from pathlib import Path

from smc68k.emulator.iss import toolchain

from ..image_file import load_elf
from ..srec import to_srec

__all__ = ["BSP_DIR", "FILES", "CFLAGS", "BuiltImage", "build_image", "compile_command"]

BSP_DIR = Path(__file__).resolve().parent
FILES = ("board.h", "crt0.S", "board.ld")
# -ffreestanding: no hosted library (no printf, no malloc); -msoft-float: libgcc's float
CFLAGS = ("-m68000", "-msoft-float", "-nostdlib", "-ffreestanding", "-O2", "-Wall",
          "-Wl,--build-id=none")


@dataclasses.dataclass(frozen=True)
class BuiltImage:
    """An image built with the BSP: ``elf`` and ``srec`` (S0/S2/S8) the files written,
    ``bytes`` its EPROM bytes, ``symbols`` its symbols (name -> address)."""
    elf: Path
    srec: Path
    bytes: int
    symbols: dict


def compile_command(sources, elf_out, cflags=()) -> list:
    """The cross compiler's command line for ``sources`` (C, ``.S`` or ``.s``) with the BSP."""
    gcc = toolchain.compiler()
    return [gcc, *CFLAGS, *cflags, "-I", str(BSP_DIR), "-T", str(BSP_DIR / "board.ld"),
            str(BSP_DIR / "crt0.S"), *[str(s) for s in sources], "-lgcc", "-o", str(elf_out)]


def build_image(sources, out_dir, name=None, cflags=()) -> BuiltImage:
    """Compile and link ``sources`` with the BSP into ``out_dir``.

    Parameters
    ----------
    sources : list of path
        C files (and assembly, ``.S`` preprocessed or ``.s``).
    out_dir : path
        Where ``NAME.elf`` and ``NAME.s28`` are written (created if missing).
    name : str, optional
        The files' stem (default: the first source's).
    cflags : sequence of str
        More compiler options (``-DSAMPLE_PERIOD_CLOCKS=...``, ``-O1``, ...).

    Returns
    -------
    BuiltImage

    Raises
    ------
    emulator.iss.toolchain.ToolchainError
        The compiler's or linker's message when they fail (``ToolchainMissing`` when the
        cross compiler is not installed).
    """
    sources = [Path(s) for s in sources]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = name or sources[0].stem
    elf = out / f"{stem}.elf"
    proc = subprocess.run(compile_command(sources, elf, cflags), capture_output=True, text=True)
    if proc.returncode != 0:
        raise toolchain.ToolchainError(f"{toolchain.PREFIX}gcc failed (exit {proc.returncode}):"
                                       f"\n{proc.stderr.strip() or proc.stdout.strip()}")
    image = load_elf(elf)
    srec = out / f"{stem}.s28"
    srec.write_text(to_srec(image.data, 0, image.reset_pc, header=f"smc68k bsp {stem}"))
    return BuiltImage(elf, srec, len(image.data), dict(image.symbols))
