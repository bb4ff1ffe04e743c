"""Measure the bus cycles of the ieee32 runtime (lb1sf68) for boards with wait states.

``smc68k ieee32-bus [--samples N] [--seed S]`` runs every REAL opcode of the
ieee32 format on the operands ``smc68k calibrate`` samples (seeded, plus the directed
boundary pairs and the clock search's worst-case pair of ``lb1sf68.json``) on two
boards, one with zero-wait-state memory and one with one wait state; a wait state adds
one clock per bus cycle, so the difference of the two clocks is the bus read + write
count (the manual's ``r + w``) of the routine and of the statement around it.  A run
counts the routine's bus cycles as its code runs (emulator.formats.ieee32.replay); the
file keeps the statements' counts in both code profiles and the routines' measured
range and mean (the static worst case's bound), with the replay's largest error
against the ISS (0), in ``emulator/formats/ieee32/lb1sf68_bus.json``.
"""
from __future__ import annotations

import datetime
import json

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.calibration import harness, ieee32, sampling
from smc68k.emulator.calibration import measure as cal
from smc68k.emulator.costs import profiles
from smc68k.emulator.formats.ieee32 import costs
from smc68k.emulator.iss import target
from smc68k.tools.cli.options import SEEDS, integer_range

__all__ = ["add_args", "run", "measure"]


def _pascal_wrappers(bench0, bench1) -> dict:
    """Bus cycles of each pascal statement (its Pascal entry included), the routine's off."""
    statements, board, regs = ieee32.calls_board(profiles.get("pascal", True))
    out = {}
    for op in ieee32.OPS:
        found = set()
        for a, b in ieee32.directed_pairs(op):
            routine = bench1.one(op, a, b)[1] - bench0.one(op, a, b)[1]
            r = board.call(f"pcall_{ops.NAMES[op]}", a=regs, memory={"in_a": a, "in_b": b})
            found.add(r.bus_cycles - sum(harness.STUB_RTS.bus) - routine)
        if len(found) != 1:
            raise RuntimeError(f"{ops.NAMES[op]}: pascal statement bus cycles vary: {found}")
        out[ops.NAMES[op]] = found.pop()
    return out


def measure(samples: int = 1000, seed: int = 1, log=print) -> dict:
    """The table :mod:`emulator.formats.ieee32.costs` reads for wait states (a dict)."""
    bench0, bench1 = cal.Bench(), cal.Bench()
    bench1.board = target.Board(bench1.image, wait_states=1)
    clocks = costs.load_json()["ops"]
    table = costs.load_table()
    doc = {"source": "bus read + write cycles (r + w) of lb1sf68's routines and their "
                     "statements: clocks at 1 wait state less clocks at 0, on the ISS",
           "provenance": {"command": f"smc68k ieee32-bus --samples {samples} "
                                     f"--seed {seed}",
                          "date": datetime.date.today().isoformat()},
           "ops": {}}
    pascal = _pascal_wrappers(bench0, bench1)
    for op in ieee32.OPS:
        name = ops.NAMES[op]
        ra, rb = sampling.operands(op, samples, seed)
        da, db = sampling.directed(op)
        worst = clocks[name].get("worst_case", {})
        a = np.concatenate([ra, da, [worst.get("a", 0)]])
        b = np.concatenate([rb, db, [worst.get("b", 0)]])
        m0, m1 = bench0.run(op, a, b), bench1.run(op, a, b)
        routine = m1.routine - m0.routine
        wrappers = np.unique(m1.wrapper - m0.wrapper)
        if len(wrappers) != 1:
            raise RuntimeError(f"{name}: statement bus cycles vary: {wrappers}")
        replayed = costs.routines(table, op, a, b)[:, 2:].sum(axis=1)
        err = np.abs(replayed - routine)
        doc["ops"][name] = {"opcode": op, "wrapper_bus": {"gcc": int(wrappers[0]),
                                                          "pascal": int(pascal[name])},
                            "n": int(len(a)),
                            "routine_min": int(routine.min()), "routine_max": int(routine.max()),
                            "routine_mean": round(float(routine.mean()), 3),
                            "model_max_error": int(err.max()),
                            "model_mae": round(float(err.mean()), 3)}
        log(f"ieee32 {name:4s} bus: statement {int(wrappers[0])} (pascal {pascal[name]}), routine "
            f"{routine.min()}..{routine.max()} mean {routine.mean():.1f}, replay max error "
            f"{int(err.max())}")
    return doc


def add_args(p) -> None:
    """The options of ``smc68k ieee32-bus``."""
    p.add_argument("--samples", type=integer_range(1, 100_000), default=1000,
                   help="random operand pairs per opcode (1 to 100,000; default %(default)s)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=1)


def run(args) -> int:
    """``smc68k ieee32-bus``: measure and write the package's table."""
    doc = measure(args.samples, args.seed)
    costs.BUS_PATH.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"wrote {costs.BUS_PATH}")
    return 0
