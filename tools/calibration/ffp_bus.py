"""Measure the bus cycles of every FFP block constant on the instruction-level 68000.

``smc68k ffp-bus [--samples N] [--seed S] [--check]`` runs the cases of
``verify-ffp`` (typical, uniform and directed operands per routine) on the assembled
runtime (``Board``: reads + writes per call) and the cycle models in Python with each
block constant tagged (:mod:`emulator.formats.ffp.bus`), solves for the integer bus
count of each constant that reproduces every case, and writes
``emulator/formats/ffp/ffp_bus.json``.  ``--check``: compare with the stored table
instead of writing it (exit 1 on a difference).  Exit 1 if no integer solution
reproduces every case (a block the models merge differently from the code).
"""
from __future__ import annotations

import datetime
import importlib
import json
import sys

import numpy as np

from smc68k.emulator.formats.ffp import bus as B
from smc68k.emulator.iss import target, toolchain
from smc68k.tools.checks import verify_ffp as V
from smc68k.tools.cli.options import SEEDS, integer_range

__all__ = ["add_args", "needs", "run", "measure", "tagged_visits", "solve"]

_FIELD = 20                       # bits per visit counter
_BASE = 64                        # counters start above any clock total


class _Tagged:
    """The model modules with their block constants tagged and their kernels in Python."""

    def __init__(self):
        self.bus = B
        self.mods = {m: importlib.import_module(f"smc68k.emulator.formats.ffp.{m}") for m in B.MODULES}
        self.keys = [f"{m}.{n}" for m, mod in self.mods.items()
                     for n in B.block_names(vars(mod))]

    def __enter__(self):
        self.saved = []
        index = {k: i for i, k in enumerate(self.keys)}
        for m, mod in self.mods.items():
            g = vars(mod)
            for name, v in list(g.items()):
                key = f"{m}.{name}"
                if key in index:
                    self.saved.append((g, name, v))
                    g[name] = self.bus.split(v)[0] + (1 << (_BASE + _FIELD * index[key]))
                elif hasattr(v, "py_func"):
                    self.saved.append((g, name, v))
                    g[name] = v.py_func
        return self

    def __exit__(self, *exc):
        for g, name, v in reversed(self.saved):
            g[name] = v

    def run(self, routine, a, b):
        """(clocks, visit counts per key) of the model of ``routine`` on a, b."""
        M = self.mods
        if routine == "add":
            c = M["addsub"].add_core(a, b, 0)[2]
        elif routine == "sub":
            c = M["addsub"].add_core(a, b ^ 0x80, M["addsub"].SUB_ENTRY)[2]
        elif routine == "mul":
            c = M["multiply"].mul_core(a, b)[2]
        elif routine == "div":
            c = M["divide"].div_core(a, b)[2]
        elif routine == "cmp":
            c = M["compare"].cmp_core(a, b)[1]
        elif routine == "neg":
            c = M["compare"].cost_neg(a)
        elif routine == "abs":
            c = M["compare"].cost_abs(a)
        elif routine == "i2f":
            c = M["convert"].from_int_core(a)[1]
        elif routine == "f2i":
            c = M["convert"].to_int_core(a)[2]
        else:
            c = M["trig"].sincos_core(a)[2]
        c = int(c)
        counts = [(c >> (_BASE + _FIELD * i)) & ((1 << _FIELD) - 1) for i in range(len(self.keys))]
        return c & ((1 << _BASE) - 1), counts


def tagged_visits(cases):
    """[(routine, a, b)] -> (keys, clocks array, visits matrix) from the tagged models."""
    with _Tagged() as t:
        rows, clocks = [], []
        for routine, a, b in cases:
            c, v = t.run(routine, a, b)
            rows.append(v)
            clocks.append(c)
        return t.keys, np.array(clocks, np.int64), np.array(rows, np.int64)


def solve(keys, visits, bus):
    """Integer bus count per key with ``visits @ x == bus`` for every case, or None.

    The visit columns of a routine are not independent (two sides of a branch add to
    the visits of the block before it): the columns that a basis of them, taken in
    the models' order, leaves out get 0, and the basis carries their bus cycles.
    """
    x = np.zeros(len(keys), np.int64)
    cols = []
    for j in range(len(keys)):            # a basis of the visit columns, in their order
        trial = cols + [j]
        if np.linalg.matrix_rank(visits[:, trial].astype(float)) == len(trial):
            cols = trial
    if cols:
        sol, *_ = np.linalg.lstsq(visits[:, cols].astype(float), bus.astype(float), rcond=None)
        x[cols] = np.rint(sol).astype(np.int64)
    if not np.array_equal(visits @ x, bus):
        return None
    return dict(zip(keys, x.tolist()))


def _cases(samples, seed):
    for routine in V.ROUTINES:
        typical, rest = V.cases(routine, samples, seed)
        for a, b in typical + rest:
            yield routine, a, b


def measure(samples=300, seed=1):
    """(table, cases, worst residual) over the verify-ffp cases."""
    board = target.Board(toolchain.assemble([str(p) for p in V.sources()]))
    cases = list(_cases(samples, seed))
    bus = np.array([board.call(V.SYMBOLS[r], d=[a & 0xFFFFFFFF, b & 0xFFFFFFFF]).bus_cycles
                    for r, a, b in cases], np.int64)
    keys, _, visits = tagged_visits(cases)
    return solve(keys, visits, bus), len(cases)


def add_args(p) -> None:
    """The options of ``smc68k ffp-bus``."""
    p.add_argument("--samples", type=integer_range(1, V.MAX_SAMPLES), default=300,
                   help="typical operands per routine, as verify-ffp's (default %(default)s)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=1)
    p.add_argument("--check", action="store_true",
                   help="compare with the stored table instead of writing it")


def needs(args) -> dict:
    """The ISS and the cross assembler (the FFP runtime is ours: no libgcc)."""
    return {"libgcc": False}


def run(args) -> int:
    """``smc68k ffp-bus``: solve the block counts and write (or check) the table."""
    table, n = measure(args.samples, args.seed)
    if table is None:
        sys.stderr.write("smc68k ffp-bus: no integer bus counts reproduce every case\n")
        return 1
    if args.check:
        same = B.load() == table
        print(f"{n} cases: stored table {'matches' if same else 'DIFFERS'}")
        return 0 if same else 1
    doc = {"provenance": {"command": f"smc68k ffp-bus --samples {args.samples} "
                                     f"--seed {args.seed}", "cases": n,
                          "date": datetime.date.today().isoformat()},
           "blocks": table}
    B.TABLE_PATH.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"{n} cases, {sum(1 for v in table.values() if v)} block counts: {B.TABLE_PATH}")
    return 0
