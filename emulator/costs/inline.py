"""Clocks of the inline integer opcodes (IADD .. IEQ0) on the 68000.

Each opcode is the short 68000 sequence a compiler emits for it on 32-bit
variables in memory (m68k-linux-gnu-gcc -m68000 -O2 style; the sequences are in
emulator/costs/statements.py and, with their clocks per branch path, in
``emulator/costs/m68000_inline.json``, measured by ``smc68k calibrate``).
They cost the same in every number format.

``load_paths()`` gives the clocks of each opcode's branch paths (the executor
charges the path an operation takes); ``load_inline()`` an int64 array indexed
by opcode: the clocks of the slowest path (-1 for opcodes that are not inline
integer operations), the static worst case; ``load_inline(worst=False)`` the fastest.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.costs import tables
from smc68k.emulator.costs.statements import INLINE, MAX_PATHS, inline_path
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.program import C_C, C_OP

__all__ = ["INLINE_PATH", "table_path", "INLINE_OPS", "MAX_PATHS", "load_inline", "load_paths", "load_json",
           "cycles", "path_label", "worst_paths"]

INLINE_PATH = Path(__file__).resolve().parent / "m68000_inline.json"
INLINE_OPS = ops.INLINE_OPS


def table_path(profile=None) -> Path:
    """The package's inline table of code ``profile`` (emulator.costs.profiles; None: gcc)."""
    return INLINE_PATH if profile is None else INLINE_PATH.with_name(
        profile.table_name(INLINE_PATH.name))


def load_json(path: str | None = None, profile=None) -> dict:
    """The inline table as stored (sequence text and clocks per path) of code ``profile``."""
    return tables.load(Path(path) if path else table_path(profile), "inline cost")


def load_inline(path: str | None = None, worst: bool = True, profile=None) -> np.ndarray:
    """int64 clocks per opcode (``ops.N_OPCODES`` entries, -1 where not inline)."""
    doc = load_json(str(path) if path else None, profile)
    out = np.full(ops.N_OPCODES, -1, np.int64)
    for name, entry in doc["ops"].items():
        op = entry["opcode"]
        if ops.NAMES.get(op) != name:
            raise ValueError(f"inline table: opcode {op} is not {name!r} in emulator.ops")
        out[op] = entry["cycles"] if worst else entry["min"]
    return out


def load_paths(path: str | None = None, profile=None) -> np.ndarray:
    """int64 clocks per (opcode, branch path), paths in the order of ``statements.INLINE``
    (the index :func:`emulator.costs.statements.inline_path` gives); -1 where none;
    ``profile``: the code profile's table (None: gcc)."""
    doc = load_json(str(path) if path else None, profile)
    out = np.full((ops.N_OPCODES, MAX_PATHS), -1, np.int64)
    for op, (_, paths) in INLINE.items():
        measured = {p["path"]: p["cycles"] for p in doc["ops"][ops.NAMES[op]]["paths"]}
        for i, (label, *_operands) in enumerate(paths):
            out[op, i] = measured[label]
    return out


def cycles(op) -> int:
    """Worst-path clocks of inline opcode ``op`` (opcode or name)."""
    code = ops.BY_NAME.get(op) if isinstance(op, str) else op
    if code not in INLINE_OPS:
        names = [ops.NAMES[o] for o in INLINE_OPS]
        raise ConfigError("op", f"an inline integer opcode {names}", op)
    return int(load_inline()[code])


def path_label(op: int, a: int, b: int, c: int) -> str:
    """The label (in ``statements.INLINE``) of the branch path inline ``op`` takes on a, b, c."""
    return INLINE[op][1][inline_path(op, a, b, c)][0]


def worst_paths(code: np.ndarray, paths: np.ndarray) -> np.ndarray:
    """Static worst-case clocks per operation of ``code`` (columns ``emulator.program.C_*``)
    from the per-path table ``paths`` (:func:`load_paths`): the slowest path an operation
    can take; IDIFF takes the one path of its constant port width.  -1 for RUNTIME rows."""
    ops_ = code[:, C_OP]
    out = paths[ops_].max(axis=1).astype(np.int64)
    for k in np.flatnonzero(ops_ == ops.IDIFF):
        out[k] = paths[ops.IDIFF, inline_path(ops.IDIFF, 0, 0, int(code[k, C_C]))]
    return out
