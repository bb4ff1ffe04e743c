"""The clocks of the native fixed-point statements: one number per path, and the data rates.

A statement of :mod:`.native` is a list of instructions, each on the paths whose
condition bits match its ``(mask, value)``.  Its cost row holds the clocks of every
combination of condition bits (:data:`.native.N_PATHS`), each the sum of its
instructions' forms as measured on the instruction-level 68000 (:mod:`.forms`,
``fixed_costs.json``), then the data-dependent parts: clocks per one bit of the
``MULU.W`` sources and per bit change of the ``MULS.W`` sources (the measured
rates), the most of each the statement can take (16 per instruction), and its
count of ``DIVU.W``, whose clocks the kernel takes from the divider's rule
(:mod:`emulator.formats.clocks68k`).  The executor charges
``row[cond] + ones · per_one + changes · per_change + divu clocks``.
"""
from __future__ import annotations

import functools

import numpy as np

from smc68k.emulator.formats.clocks68k import DIVU_MAX

from . import forms
from .costs import clocks, clocks_of
from .native import N_PATHS, path_clocks

__all__ = ["PER_ONE", "PER_CHANGE", "MAX_ONES", "MAX_CHANGES", "N_DIVU", "ROW", "row", "bus_row",
           "wcet"]

PER_ONE, PER_CHANGE, MAX_ONES, MAX_CHANGES, N_DIVU = range(N_PATHS, N_PATHS + 5)
ROW = N_DIVU + 1
# the multiplies whose source is data (a constant source's bits are in the paths)
_MUL_DATA = {"mulu.w dn,dn": MAX_ONES, "muls.w dn,dn": MAX_CHANGES, "muls.w abs,dn": MAX_CHANGES}


def row(instrs) -> np.ndarray:
    """The cost row of a statement (``ROW`` int64: paths, rates, maxima, DIVU count)."""
    return _row(tuple(instrs), tuple(sorted(clocks().items())))


@functools.lru_cache(maxsize=4096)
def _row(instrs: tuple, c: tuple) -> np.ndarray:
    c = dict(c)
    out = np.zeros(ROW, np.int64)
    out[:N_PATHS] = path_clocks(instrs, lambda e: clocks_of(e, c))
    out[PER_ONE], out[PER_CHANGE] = c["mulu.w per one"], c["muls.w per bit change"]
    for _, form, _, _, times in instrs:
        if form in _MUL_DATA:
            out[_MUL_DATA[form]] += 16 * times
        elif form == "divu.w dn,dn":
            out[N_DIVU] += times
    return out


def bus_row(instrs) -> np.ndarray:
    """Bus cycles (``r + w``) per path, as measured for each form (``smc68k
    bus-counts``); rates are internal clocks and add none."""
    from smc68k.emulator.costs import bus_counts
    bus = bus_counts.load()["fixed_forms"]
    out = np.zeros(ROW, np.int64)
    out[:N_PATHS] = path_clocks(instrs, lambda e: e[4] * bus[e[1]] if e[1] in forms.FORMS
                                else 0)
    return out


def wcet(r) -> int:
    """The slowest path with every data bit at its worst and every DIVU.W at its slowest."""
    r = [int(v) for v in r]
    return (max(r[:N_PATHS]) + r[PER_ONE] * r[MAX_ONES] + r[PER_CHANGE] * r[MAX_CHANGES]
            + DIVU_MAX * r[N_DIVU])
