"""Bus cycles (the manual's ``r + w``) of the statement texts, for boards with wait states.

A wait state adds one clock to every bus cycle, so a statement's clocks on a board with
``k`` wait states are its clocks at zero plus ``k`` times its bus cycles.  The counts of
the inline statements (per branch path, in the order of ``statements.INLINE``) and of
the statements around each FFP routine call are measured on the instruction-level 68000
(``CallResult.reads + writes``, the routine's own bus cycles taken off) by ``smc68k
bus-counts``, which writes ``bus_counts.json`` beside this file: the gcc profile's
at the top level, each other code profile's (and the pascal step's frame: its entry and
exit, a procedure's call + entry and exit) under ``profiles`` by the profile's key.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.costs.statements import INLINE, MAX_PATHS

__all__ = ["TABLE_PATH", "load", "inline_bus", "ffp_call_bus", "frame_bus"]

TABLE_PATH = Path(__file__).resolve().parent / "bus_counts.json"


@lru_cache(maxsize=1)
def load() -> dict:
    """The stored table (``inline``: name -> {path: bus}; ``ffp_calls``: name -> bus)."""
    return json.loads(TABLE_PATH.read_text())


def _section(profile) -> dict:
    """The counts of code ``profile`` (emulator.costs.profiles; None or gcc: the top level)."""
    if profile is None or profile.name == "gcc":
        return load()
    return load()["profiles"][profile.key]


def inline_bus(profile=None) -> np.ndarray:
    """int64 bus cycles per (opcode, branch path) in code ``profile``, 0 where there is no
    inline path."""
    doc = _section(profile)["inline"]
    out = np.zeros((ops.N_OPCODES, MAX_PATHS), np.int64)
    for op, (_, paths) in INLINE.items():
        for i, (label, *_operands) in enumerate(paths):
            out[op, i] = doc[ops.NAMES[op]][label]
    return out


def ffp_call_bus(profile=None) -> np.ndarray:
    """float64 bus cycles of the statement around each FFP call in code ``profile``, per
    opcode (0: none)."""
    out = np.zeros(ops.N_OPCODES)
    for name, bus in _section(profile)["ffp_calls"].items():
        out[ops.BY_NAME[name]] = bus
    return out


def frame_bus(profile) -> dict:
    """Bus cycles of a structured profile's frame pieces, shaped like the inline table's
    ``frame`` section (``{piece: {"cycles": bus}}``, for ``profiles.frame_cycles``)."""
    return {k: {"cycles": v} for k, v in _section(profile)["frame"].items()}
