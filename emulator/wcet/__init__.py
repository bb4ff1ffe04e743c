"""Static worst-case execution time of a linked 68000 image (``smc68k wcet``).

The image's ELF (:mod:`.elf`) is decoded instruction by instruction with the project's
timing model (:mod:`.instructions`); each function's control-flow graph (:mod:`.cfg`), the
known bits of its data registers (:mod:`.values`), its loops (:mod:`.loops`) with their
bounds (a DBcc count the value analysis bounds, else a flow fact, :mod:`.facts`), every
instruction's worst clocks (:mod:`.price`) and the worst path as an integer linear program
(:mod:`.ipet`) give a bound per function and for the entry (:mod:`.analysis`).
:func:`runtime_facts` are the annotations of the package's own assembly (its runtimes'
``| @bound N`` comments) and its facts files (lb1sf68's, whose source is generated), which
apply wherever those routines are linked, checked against their instruction words.
"""
from __future__ import annotations

from pathlib import Path

from .analysis import FunctionBound, Result, analyse, timer_handler
from .elf import Binary, ElfError, read_elf
from .errors import WcetError
from .facts import Fact, FactError, from_sources, parse, resolve

__all__ = ["analyse", "Result", "FunctionBound", "timer_handler", "Binary", "ElfError",
           "read_elf", "WcetError", "Fact", "FactError", "from_sources", "parse", "resolve",
           "runtime_sources", "runtime_facts"]

_ROOT = Path(__file__).resolve().parents[2]


def runtime_sources() -> list:
    """The package's assembly (every ``.s`` under firmware/runtime and emulator/: the FFP
    runtime, the ieee32 conversions and call sequences, the fixed-point table read)."""
    return sorted([*(_ROOT / "firmware" / "runtime").rglob("*.s"),
                   *(_ROOT / "emulator").rglob("*.s")])


def runtime_facts() -> list:
    """The flow facts of :func:`runtime_sources` and of the package's facts files (every
    ``.facts`` under emulator/: those of libgcc's lb1sf68)."""
    facts = from_sources(runtime_sources())
    for path in sorted((_ROOT / "emulator").rglob("*.facts")):
        facts += parse(path.read_text(), path.name)
    return facts
