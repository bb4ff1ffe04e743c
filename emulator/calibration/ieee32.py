"""lb1sf68's routines and their call statements (the ieee32 format), measured on the ISS.

- :func:`table`: ``lb1sf68.json``, every REAL opcode of :data:`OPS` run through its gcc
  statement (:mod:`.measure`) on seeded operand pairs and the directed boundary cases
  (:mod:`.sampling`), its results checked bit for bit against emulator.formats.ieee32
  (:func:`compare_results`), the routines' replay checked against the ISS, and a
  seeded worst-case search (:mod:`.search`) confirmed on the ISS;
- :func:`calls_table`: ``lb1sf68.<profile>.json``, the statements of another code
  profile (:func:`calls_board`), each one's total less the routine's clocks on the
  same operands.
"""
from __future__ import annotations

import time

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.costs import profiles
from smc68k.emulator.formats import ieee32
from smc68k.emulator.formats.ieee32 import costs
from smc68k.emulator.formats.ieee32.unit import UNIT
from smc68k.emulator.iss import lb1sf68, toolchain

from . import harness, measure, sampling
from .search import slowest

__all__ = ["OPS", "table", "calls_table", "calls_board", "directed_pairs", "compare_results"]

#: The REAL opcodes measured: those with a statement in emulator/iss/sfcalls.s.
OPS = tuple(measure.STUBS)
_DIRECTED_PAIRS = 16          # the directed pairs a non-gcc statement is checked constant on


def compare_results(opcode: int, a, b, result) -> int:
    """How many results differ from emulator.formats.ieee32 (NaN: NaN-ness only; CMP:
    lb1sf68's __cmpsf2 gives 1 where ieee32.cmp gives 2, unordered)."""
    a = np.asarray(a, np.int64)
    b = np.asarray(b, np.int64)
    got = np.asarray(result, np.int64)
    if opcode in (ops.NEG, ops.ABS):
        want = (ieee32.neg if opcode == ops.NEG else ieee32.abs_)(a)
    elif opcode == ops.I2F:
        want = ieee32.from_int(((a ^ 0x80000000) - 0x80000000))
    elif opcode == ops.F2I:
        want = np.asarray(ieee32.to_int(a), np.int64) & 0xFFFFFFFF
    elif opcode == ops.CMP:
        want = np.asarray(ieee32.cmp(a, b), np.int64)
        want = np.where(want == 2, 1, want) & 0xFFFFFFFF
    else:
        want = getattr(ieee32, {ops.ADD: "add", ops.SUB: "sub", ops.MUL: "mul",
                                ops.DIV: "div"}[opcode])(a, b)
    want = np.asarray(want, np.int64)
    if opcode in (ops.ADD, ops.SUB, ops.MUL, ops.DIV):
        nan = lambda w: (w & 0x7FFFFFFF) > 0x7F800000  # noqa: E731
        same = np.where(nan(want), nan(got), got == want)
    else:
        same = got == want
    return int((~same).sum())


def _provenance(samples: int, seed: int, steps: int) -> dict:
    command = f"smc68k calibrate --samples {samples} --seed {seed} --search {steps}"
    return {
        **harness.made_by(command),
        "generator": command,
        "samples_per_op": samples, "seed": seed, "search_steps": steps,
        "libgcc": toolchain.libgcc_path(),
        "objects": list(lb1sf68.OBJECTS),
        "rewrites": list(lb1sf68.sources()[1]),
        "our_sources": ["emulator/iss/sfconv.s (__floatsisf, __fixsfsi)",
                        "emulator/iss/sfcalls.s (the call statements)"],
        "timing": "emulator.iss.timing: MC68000 user manual tables, Cwik's DIVU/DIVS analysis",
        "samples": samples,
    }


def _slowest(bench, replay_table, opcode: int, a, b, steps: int, seed: int) -> tuple:
    """The slowest pair found (:func:`.search.slowest`, on the replayed routines), its
    clocks confirmed on the ISS: ``(worst total, a, b)``."""
    worst, x, y = slowest(replay_table, opcode, a, b, steps, seed)
    _, routine, wrapper, _ = bench.one(opcode, x, y)
    if routine + wrapper != worst:
        raise RuntimeError(f"{ops.NAMES[opcode]}: the search's slowest pair {x:#x}, {y:#x} "
                           f"takes {routine + wrapper} clocks on the ISS, not {worst}")
    return worst, x, y


def _entry(bench, op: int, m, worst: tuple, err) -> dict:
    """The table's entry of ``op``: the statement, the measured totals, the worst case
    and the replay's error against the ISS."""
    total = m.total
    cycles, wa, wb = worst
    return {
        "opcode": op,
        "routine": measure.ROUTINES[op],
        "wrapper": {"text": bench.wrapper_text(op), "cycles": int(m.wrapper[0])},
        "measured": {"n": int(len(m.a)), "mean": round(float(total.mean()), 3),
                     "min": int(total.min()), "max": int(total.max()),
                     "routine_mean": round(float(m.routine.mean()), 3),
                     "routine_min": int(m.routine.min()),
                     "routine_max": int(m.routine.max()),
                     "musashi_mean": round(float(m.musashi.mean()), 3),
                     "musashi_over_exact": round(float(m.musashi.sum() / total.sum()), 5)},
        "worst_case": {"a": wa, "b": wb, "cycles": cycles},
        "wcet": cycles,
        "model_mae": round(float(err.mean()), 3),
        "model_mae_relative": round(float(err.mean() / total.mean()), 5),
        "model_max_error": int(err.max()),
    }


def table(samples: int, seed: int, search: int, log=print) -> dict:
    """Measure, check and search every REAL opcode of the ieee32 runtime; the table
    ``lb1sf68.json`` as a dict.

    The routines' clocks are their code's (:mod:`emulator.formats.ieee32.replay`); the
    measurement checks the replay against the ISS on every sample (``model_max_error``).
    """
    bench = measure.Bench()
    replay_table = costs.load_table()
    doc = {"format": UNIT.name,
           "library": "libgcc lb1sf68 (GCC soft-float for m68k), rewritten for the MC68000",
           "model": "emulator.formats.ieee32.costs (the routines' code run for its clocks: "
                    "emulator.formats.ieee32.replay)",
           "provenance": _provenance(samples, seed, search), "ops": {}}
    for op in OPS:
        t0 = time.perf_counter()
        ra, rb = sampling.operands(op, samples, seed)
        da, db = sampling.directed(op)
        a, b = np.concatenate([ra, da]), np.concatenate([rb, db])
        m = bench.run(op, a, b)
        mismatches = compare_results(op, a, b, m.result)
        wrappers = np.unique(m.wrapper)
        if len(wrappers) != 1:
            raise RuntimeError(f"{ops.NAMES[op]}: call statement clocks vary: {wrappers}")
        model = costs.routines(replay_table, op, a, b)[:, 1]
        err = np.abs(model - m.routine)         # the replay against the ISS: 0 expected
        worst, wa, wb = _slowest(bench, replay_table, op, a, b, search, seed)
        entry = _entry(bench, op, m, (max(worst, int(m.total.max())), wa, wb), err)
        doc["ops"][ops.NAMES[op]] = entry
        total = m.total
        log(f"{ops.NAMES[op]:4s} {m.routine.size:6d} runs  total mean {total.mean():8.1f}  "
            f"min {total.min():5d}  max {total.max():5d}  wcet {entry['wcet']:5d}  "
            f"model max error {entry['model_max_error']}  "
            f"Musashi/exact {entry['measured']['musashi_over_exact']:.4f}  "
            f"ieee32 mismatches {mismatches}  ({time.perf_counter() - t0:.1f} s)")
    return doc


def calls_board(profile):
    """``(statements, board, registers)``: ``{op: text}`` of ``profile``'s call statements
    and the board running a stub ``pcall_<op>`` per statement (lb1sf68 and the
    profile's entries linked)."""
    statements = costs.call_statements(profile=profile)
    board, img = harness.statement_board(
        UNIT, profile, {f"pcall_{ops.NAMES[op]}": seq for op, seq in statements.items()},
        "sfpcalls.s")
    return statements, board, harness.registers(img, profile)


def directed_pairs(op: int) -> list:
    """The first directed operand pairs of ``op``, on which a statement is checked
    constant."""
    da, db = sampling.directed(op)
    return list(zip(da.tolist(), db.tolist()))[:_DIRECTED_PAIRS]


def calls_table(log=print, profile=None) -> dict:
    """Clocks of the statement around each lb1sf68 routine in a non-gcc code ``profile``
    (None: pascal with range checks): its total on the ISS less the routine's own clocks
    (measured on the same operands through the gcc statement of emulator/iss/sfcalls.s),
    checked constant over the directed operands; the table ``lb1sf68.<profile>.json``."""
    profile = profile or profiles.get("pascal", True)
    bench = measure.Bench()
    statements, board, regs = calls_board(profile)
    doc = {"cpu": "MC68000, no wait states", "profile": profile.name,
           "source": "code profile pascal (emulator/costs/profiles.py): operands pushed from "
                     "d16(A5), the routine's Pascal entry (emulator/costs/pascal/"
                     "ieee32_entries.s), the caller's clean-up; wrapper = the statement's total "
                     "- the routine's clocks on the same operands (emulator/iss/sfcalls.s "
                     "harness); clocks by emulator.iss.timing",
           "provenance": harness.made_by("smc68k calibrate"), "ops": {}}
    for op in OPS:
        wrappers = set()
        for a, b in directed_pairs(op):
            _, routine, _, _ = bench.one(op, a, b)
            r = board.call(f"pcall_{ops.NAMES[op]}", a=regs, memory={"in_a": a, "in_b": b})
            wrappers.add(r.cycles - harness.STUB_RTS.clocks - routine)
        if len(wrappers) != 1:
            raise RuntimeError(f"{ops.NAMES[op]}: pascal statement clocks vary: {wrappers}")
        w = wrappers.pop()
        doc["ops"][ops.NAMES[op]] = {"opcode": op, "wrapper": {"text": statements[op],
                                                               "cycles": w}}
        log(f"ieee32 {profile.name} {ops.NAMES[op]:4s} statement {w:3d}  {statements[op]}")
    return doc
