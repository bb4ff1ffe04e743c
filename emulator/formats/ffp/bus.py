"""Bus cycles of the FFP routines' paths: each block constant of the cycle models gets its
bus read + write count, so a board with wait states is priced exactly.

The cycle models (addsub, multiply, divide, compare, convert, trig) add named block
constants along the path a routine takes.  A 68000 instruction's clocks include its
bus cycles (the manual's ``n(r/w)``) and a wait state adds one clock to each, so a
path's clocks at ``k`` wait states are its clocks plus ``k`` times the bus cycles of
the blocks it ran.  The bus count of each block is not typed in: ``smc68k
ffp-bus`` runs the models with every block constant tagged (Python integers,
one 20-bit counter field per constant above the clocks) beside the routines on the
instruction-level 68000, and solves ``visits @ bus = reads + writes`` over the cases
of ``verify-ffp`` (typical, uniform, directed: every block is reached) for integer
bus counts that reproduce every case; the result is ``ffp_bus.json`` beside this file.

At import each model module calls :func:`pack`: its block constants become
``clocks + (bus << BUS_SHIFT)``, so the unchanged model code accumulates both in one
int64 (the data-dependent internal clocks of MULU, DIVU and shifts add to the low
part only).  :func:`split` takes a model's total apart.  Constants that groups of
blocks always run together share one count (the first of the group carries it).
"""
from __future__ import annotations

import json
from pathlib import Path

__all__ = ["BUS_SHIFT", "CLOCK_MASK", "TABLE_PATH", "MODULES", "pack", "split", "block_names",
           "load"]

BUS_SHIFT = 32
CLOCK_MASK = (1 << BUS_SHIFT) - 1
TABLE_PATH = Path(__file__).resolve().parent / "ffp_bus.json"
MODULES = ("addsub", "multiply", "divide", "compare", "convert", "trig")
_NOT_COSTS = {"M32", "M64", "MANT", "W0"}
_SHARED = ("BCC_S_NOT", "BCC_S_TAKEN", "DB_TRUE", "DB_LOOP", "DB_EXPIRED", "MOVEQ")


def block_names(module_globals: dict) -> list:
    """The block constants (68000 clocks) a model module's paths add up: its public
    upper-case ints except masks and worst cases, and the shared instruction times it
    imported."""
    names = [n for n in module_globals.get("__all__", ()) if n.isupper()
             and isinstance(module_globals.get(n), int) and n not in _NOT_COSTS
             and not n.startswith("WCET")]
    return names + [n for n in _SHARED if n in module_globals and n not in names]


_cache: dict | None = None


def load() -> dict:
    """``{"module.NAME": bus cycles}`` from ``ffp_bus.json`` (empty if absent)."""
    global _cache
    if _cache is None:
        try:
            _cache = json.loads(TABLE_PATH.read_text())["blocks"]
        except FileNotFoundError:
            _cache = {}
    return _cache


def pack(module_globals: dict, module: str) -> None:
    """Give the block constants of model ``module`` their bus counts (see the module doc)."""
    table = load()
    for name in block_names(module_globals):
        bus = table.get(f"{module}.{name}", 0)
        module_globals[name] = module_globals[name] + (bus << BUS_SHIFT)


def split(total: int) -> tuple[int, int]:
    """A packed path total -> (clocks, bus cycles)."""
    return total & CLOCK_MASK, total >> BUS_SHIFT
