"""Instruction coverage of 68000 routines: which instructions of each routine ever ran.

A runtime is verified only as far as its cases reach: a path no case takes is not
checked against its model.  :func:`code_map` lists the instructions of each global
routine of an image, statically, from the sources' labels and the timing model's
decoder (:func:`emulator.iss.timing.decode` gives each instruction's length);
:func:`coverage` sets the addresses a :class:`~emulator.iss.target.Board` executed
against it.

A routine's code runs from its global label to the next global label, the first
data label (a label whose first statement is ``.word``/``.long``/``.byte``, a
ROM table placed in ``.text``) or the end of the code, whichever comes first.
Code shared by two entry points (``ffp_sub`` falls into ``ffp_add``) belongs to
the entry it follows.  The image must be assembled with ``asflags=["-L"]`` so that
the local data labels (``.L…``) are in its symbol table.
"""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Iterable, Mapping

from . import timing
from .toolchain import Image

__all__ = ["Coverage", "code_map", "coverage", "KEEP_LABELS"]

KEEP_LABELS = ("-L",)      # assembler flag: keep the local labels in the symbol table

_LABEL = re.compile(r"^\s*([.A-Za-z_$][\w.$]*):")
_GLOBL = re.compile(r"^\s*\.globl\s+(.+?)\s*(\|.*)?$")
_DATA = re.compile(r"^\s*\.(word|long|byte|short|ascii|asciz)\b")


def _statement(line: str) -> str:
    """``line`` without its label and its ``|`` comment."""
    text = line.split("|", 1)[0]
    m = _LABEL.match(text)
    return (text[m.end():] if m else text).strip()


def _labels(sources: Iterable[str | Path]) -> tuple[list[str], list[str]]:
    """(global routine names, data label names) declared in the sources."""
    routines, data = [], []
    for path in sources:
        lines = Path(path).read_text().splitlines()
        for i, line in enumerate(lines):
            g = _GLOBL.match(line)
            if g:
                routines += [n.strip() for n in g.group(1).split(",") if n.strip()]
                continue
            m = _LABEL.match(line.split("|", 1)[0])
            if not m:
                continue
            # the label's first statement: on its own line or the next non-empty ones
            rest = [_statement(line)] + [_statement(x) for x in lines[i + 1:]]
            first = next((s for s in rest if s), "")
            if _DATA.match(first):
                data.append(m.group(1))
    return routines, data


def code_map(image: Image, sources: Iterable[str | Path]) -> dict[str, tuple[int, ...]]:
    """Per global routine of ``sources``, the addresses of its instructions in ``image``.

    Raises ``ValueError`` if a data label is missing from the image (assemble with
    :data:`KEEP_LABELS`) and :class:`~emulator.iss.timing.UnknownInstruction` if the
    code holds an instruction the timing model does not know.
    """
    sources = list(sources)
    routines, data = _labels(sources)
    missing = [n for n in data if n not in image.symbols]
    if missing:
        raise ValueError(f"data labels {missing} are not in the image's symbols: assemble "
                         f"with asflags={list(KEEP_LABELS)}")
    starts = sorted((image.address(n), n) for n in routines)
    ends = sorted({a for a, _ in starts} | {image.address(n) for n in data} | {image.writable})

    def read16(addr):
        off = addr - image.base
        return int.from_bytes(image.data[off:off + 2], "big")

    out = {}
    for start, name in starts:
        end = min(a for a in ends if a > start)
        pcs, pc = [], start
        while pc < end:
            length = timing.decode(read16, pc).length
            if pc + length > end:         # the linker's alignment filler after the code
                break
            pcs.append(pc)
            pc += length
        out[name] = tuple(pcs)
    return out


@dataclasses.dataclass(frozen=True)
class Coverage:
    """One routine's coverage: its instructions, how many ran, and the ones that never did."""

    routine: str
    instructions: int
    executed: int
    missed: tuple[int, ...]

    @property
    def percent(self) -> float:
        return 100.0 * self.executed / self.instructions if self.instructions else 100.0


def coverage(code: Mapping[str, tuple[int, ...]], executed: Iterable[int]) -> dict[str, Coverage]:
    """Per routine of ``code`` (:func:`code_map`), the share of its instructions in ``executed``."""
    ran = set(executed)
    out = {}
    for name, pcs in code.items():
        missed = tuple(pc for pc in pcs if pc not in ran)
        out[name] = Coverage(name, len(pcs), len(pcs) - len(missed), missed)
    return out
