"""``smc68k calibrate``: measure the 68000 cost tables on the instruction-level 68000.

Writes the cost tables into a directory: by default the user's
(``~/.local/share/smc68k/costs``, emulator.costs.tables.user_dir), or ``--out DIR``,
or with ``--package`` into the package itself (its read-only defaults: for the
project's maintainers).  A run reads a user's tables only when told to
(``SMC68K_COSTS=DIR`` or ``--costs DIR``).  The measured content is
deterministic (the same options give the same tables); each file's
``provenance`` records how it was made (command, seed and sample counts, the
cross-toolchain and machine68k versions, the date).

- ``lb1sf68.json`` (package: emulator/formats/ieee32/): the ieee32 REAL operations as compiled code
  calls GCC's lb1sf68 (rewritten for the 68000, see emulator/iss/lb1sf68.py).
  Per operation: the call statement and its clocks, measured mean/min/max,
  Musashi's total beside the exact one, the worst case found, and the error of
  the routines' replay (emulator/formats/ieee32/replay.py, which gives the
  routines' clocks) on the calibration sample: 0.  Samples: ``--samples`` seeded operand pairs
  (emulator/calibration/sampling.py) plus the directed boundary cases, plus a seeded
  worst-case search (``--search`` bit-flip steps on the replayed routines from the slowest
  of the measured cases and 200,000 more seeded pairs, emulator/calibration/search.py; the
  slowest pair's clocks confirmed on the ISS).
- ``m68000_inline.json`` (package: emulator/costs/): the inline integer opcodes
  (IADD .. IEQ0) as the 68000 code a compiler emits for them, each with its
  instruction sequence, clocks per branch path, and the maximum.
- ``ffp_calls.json`` (package: emulator/formats/ffp/): the statement around each
  FFP routine call (emulator/formats/ffp/costs.py ``CALLS``).
- ``fixed_costs.json`` (package: emulator/formats/fixed/): the clocks of every
  instruction form the fixed-point statements are made of, and the per-bit rates
  of ``MULU.W``, ``MULS.W`` and register-count shifts
  (emulator/formats/fixed/forms.py).

Code profiles (emulator/costs/profiles.py, ``--code PROFILE``; default: every
profile): the ``pascal`` profile's texts are measured into tables of their own beside
the gcc ones: ``m68000_inline.pascal.json`` and ``m68000_inline.pascal-unchecked.json``
(the inline texts with and without the range check, operands at ``d16(A5)``, and the
step's ``frame``: the step's and a procedure's entry and exit), ``ffp_calls.pascal.json``
(the statements and the runtime's Pascal entries around each FFP routine) and
``lb1sf68.pascal.json`` (the same for lb1sf68: the statement's clocks, the routine
apart; the routine's clocks are its code's in both).

It also checks that emulator.formats.ieee32 equals the runtime bit for bit on
every sample (NaN results: NaN-ness only; CMP: lb1sf68's __cmpsf2 gives 1 where
ieee32.cmp gives 2, unordered) and prints the mismatches.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from emulator import ops
from emulator.costs import inline as inline_costs
from emulator.costs import profiles
from emulator.costs.statements import INLINE
from emulator.formats.ffp import costs as ffp_costs
from emulator.formats.fixed import costs as fixed_costs
from emulator.formats.ieee32 import costs as ieee32_costs

__all__ = ["main", "INLINE", "inline_routine", "calibrate_ieee32", "calibrate_inline", "calibrate_ffp_calls", "calibrate_fixed",
           "calibrate_ieee32_calls",
           "compare_results", "PACKAGE_TABLES"]

_PASCAL = profiles.get("pascal", True)
_PASCAL_UNCHECKED = profiles.get("pascal", False)
# file name -> (its read-only default in the package, the code profile it belongs to)
_TABLES = {p.name: (p, prof) for p, prof in (
    (ieee32_costs.TABLE_PATH, "gcc"), (inline_costs.INLINE_PATH, "gcc"),
    (ffp_costs.TABLE_PATH, "gcc"), (fixed_costs.TABLE_PATH, "gcc"),
    (inline_costs.table_path(_PASCAL), "pascal"),
    (inline_costs.table_path(_PASCAL_UNCHECKED), "pascal"),
    (ffp_costs.table_path(_PASCAL), "pascal"), (ieee32_costs.table_path(_PASCAL), "pascal"))}
PACKAGE_TABLES = {name: path for name, (path, _) in _TABLES.items()}
MEASURED_OPS = (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.NEG, ops.ABS, ops.CMP, ops.I2F, ops.F2I)

def _made_by(command: str) -> dict:
    """How a table was made: the command, the tools' versions, the date."""
    import datetime
    from importlib import metadata

    from emulator.iss import toolchain

    try:
        m68k = metadata.version("machine68k")
    except metadata.PackageNotFoundError:  # pragma: no cover
        m68k = ""
    try:
        ours = metadata.version("smc68k")
    except metadata.PackageNotFoundError:  # pragma: no cover
        ours = ""
    return {"command": command, "smc68k": ours, "machine68k": m68k,
            "packages": toolchain.package_versions(),
            "timing_model": "emulator.iss.timing (MC68000 user manual tables, exact MULU/MULS, "
                            "DIVU/DIVS)",
            "date": datetime.date.today().isoformat()}


def _provenance(samples: int, seed: int, search: int) -> dict:
    from emulator.iss import lb1sf68, toolchain

    return {
        **_made_by(f"smc68k calibrate --samples {samples} --seed {seed} --search {search}"),
        "generator": f"smc68k calibrate --samples {samples} --seed {seed} --search {search}",
        "samples_per_op": samples, "seed": seed, "search_steps": search,
        "libgcc": toolchain.libgcc_path(),
        "objects": list(lb1sf68.OBJECTS),
        "rewrites": list(lb1sf68.sources()[1]),
        "our_sources": ["emulator/iss/sfconv.s (__floatsisf, __fixsfsi)",
                        "emulator/iss/sfcalls.s (the call statements)"],
        "timing": "emulator.iss.timing: MC68000 user manual tables, Cwik's DIVU/DIVS analysis",
        "samples": samples,
        "seed": seed,
        "search_steps": search,
    }


def compare_results(opcode: int, a, b, result) -> int:
    """How many results differ from emulator.formats.ieee32 (NaN: NaN-ness only)."""
    from emulator.formats import ieee32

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


def _search(bench, table, opcode: int, a: np.ndarray, b: np.ndarray, steps: int,
            seed: int) -> tuple[int, int, int]:
    """The slowest pair found (emulator.calibration.search, on the replayed routines),
    its clocks confirmed on the ISS: (worst total, a, b)."""
    from emulator.calibration import search
    worst, x, y = search.slowest(table, opcode, a, b, steps, seed)
    _, routine, wrapper, _ = bench.one(opcode, x, y)
    if routine + wrapper != worst:
        raise RuntimeError(f"{ops.NAMES[opcode]}: the search's slowest pair {x:#x}, {y:#x} "
                           f"takes {routine + wrapper} clocks on the ISS, not {worst}")
    return worst, x, y


def calibrate_ieee32(samples: int, seed: int, search: int, log=print) -> dict:
    """Measure, check and search every REAL opcode of the ieee32 runtime; the table as a dict.

    The routines' clocks are their code's (:mod:`emulator.formats.ieee32.replay`); the
    measurement checks the replay against the ISS on every sample (``model_max_error``)."""
    from emulator.calibration import measure, sampling
    from emulator.formats.ieee32 import costs

    bench = measure.Bench()
    table = costs.load_table()
    doc = {"format": "ieee32",
           "library": "libgcc lb1sf68 (GCC soft-float for m68k), rewritten for the MC68000",
           "model": "emulator.formats.ieee32.costs (the routines' code run for its clocks: "
                    "emulator.formats.ieee32.replay)",
           "provenance": _provenance(samples, seed, search), "ops": {}}
    for op in MEASURED_OPS:
        t0 = time.perf_counter()
        ra, rb = sampling.operands(op, samples, seed)
        da, db = sampling.directed(op)
        a, b = np.concatenate([ra, da]), np.concatenate([rb, db])
        m = bench.run(op, a, b)
        mismatches = compare_results(op, a, b, m.result)
        wrappers = np.unique(m.wrapper)
        if len(wrappers) != 1:
            raise RuntimeError(f"{ops.NAMES[op]}: call statement clocks vary: {wrappers}")
        model = costs.routines(table, op, a, b)[:, 1]
        err = np.abs(model - m.routine)         # the replay against the ISS: 0 expected
        worst, wa, wb = _search(bench, table, op, a, b, search, seed)
        worst = max(worst, int(m.total.max()))
        total = m.total
        entry = {
            "opcode": op,
            "routine": measure.ROUTINES[op],
            "wrapper": {"text": bench.wrapper_text(op), "cycles": int(wrappers[0])},
            "measured": {"n": int(len(a)), "mean": round(float(total.mean()), 3),
                         "min": int(total.min()), "max": int(total.max()),
                         "routine_mean": round(float(m.routine.mean()), 3),
                         "routine_min": int(m.routine.min()),
                         "routine_max": int(m.routine.max()),
                         "musashi_mean": round(float(m.musashi.mean()), 3),
                         "musashi_over_exact": round(float(m.musashi.sum() / total.sum()), 5)},
            "worst_case": {"a": wa, "b": wb, "cycles": worst},
            "wcet": worst,
            "model_mae": round(float(err.mean()), 3),
            "model_mae_relative": round(float(err.mean() / total.mean()), 5),
            "model_max_error": int(err.max()),
        }
        doc["ops"][ops.NAMES[op]] = entry
        log(f"{ops.NAMES[op]:4s} {m.routine.size:6d} runs  total mean {total.mean():8.1f}  "
            f"min {total.min():5d}  max {total.max():5d}  wcet {worst:5d}  "
            f"model max error {entry['model_max_error']}  "
            f"Musashi/exact {entry['measured']['musashi_over_exact']:.4f}  "
            f"ieee32 mismatches {mismatches}  ({time.perf_counter() - t0:.1f} s)")
    return doc


def inline_routine(op: int, c: int = 0) -> str:
    """The label of the routine that runs inline ``op``'s text for constant operand ``c``
    (one routine per opcode; IDIFF: one per port width)."""
    return f"inl_{ops.NAMES[op]}" + (str(int(c)) if op == ops.IDIFF else "")


def _inline_routines(profile) -> dict:
    """``{label: text}`` of every inline routine calibrate measures in ``profile``."""
    out = {}
    for op, (_, paths) in profile.inline().items():
        for _label, _a, _b, c in paths:
            out[inline_routine(op, c)] = profile.sequence(op, c).replace("{bound}", "3")
    return out


# the harness's variables: (label, bytes), then ``pframe``, the globals' base (A5) in pascal
_VARIABLES = (("in_a", 4), ("in_b", 4), ("in_c", 4), ("in_r", 4), ("in_s", 4), ("in_tab", 16))


def _operands(profile) -> dict:
    """``{placeholder: (label, offset from pframe)}`` of the harness's variables."""
    out, off = {}, -sum(n for _, n in _VARIABLES)
    for label, n in _VARIABLES:
        out[label[3:]] = (label, off if profile.structured else None)
        off += n
    return out


def _harness_data() -> list:
    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_c, in_r, in_s, in_tab, pframe"]
    lines += [f"{label}:\t.space {n}" for label, n in _VARIABLES]
    return lines + ["pframe:", "\t.text"]


def _routine(name: str, text: str, profile) -> list:
    from emulator.codegen import fill_operands
    body = [fill_operands(part.strip(), _operands(profile), profile)
            for part in text.split(";") if part.strip()]
    return [f"\t.globl {name}", f"{name}:"] + ["\t" + b for b in body] + ["\trts"]


def _inline_source(profile=None) -> str:
    profile = profile or profiles.get()
    lines = _harness_data()
    for name, seq in _inline_routines(profile).items():
        lines += _routine(name, seq, profile)
    if profile.structured:      # the step's structure: one procedure called by the step
        lines += ["\t.globl frm_step", "frm_step:", f"\t{profiles.STEP_ENTRY}", "frm_call:",
                  "\t" + profiles.PROC_ENTRY.split("; ", 1)[0].format(proc="frm_proc"),
                  "frm_after:", f"\t{profiles.STEP_EXIT}", "frm_end:", "\trts", "frm_proc:"]
        lines += ["\t" + t for t in profiles.PROC_ENTRY.split("; ")[1:]]
        lines += ["frm_body:"] + ["\t" + t for t in profiles.PROC_EXIT.split("; ")]
        lines += ["frm_done:"]
    return "\n".join(lines) + "\n"


def _frame(board, img) -> dict:
    """Clocks of the step's entry and exit and of a procedure's call + entry and exit."""
    sym = img.symbols
    r = board.call("frm_step", trace=True)
    parts = {"step_entry": [(sym["frm_step"], sym["frm_call"])],
             "proc_entry": [(sym["frm_call"], sym["frm_after"]), (sym["frm_proc"], sym["frm_body"])],
             "proc_exit": [(sym["frm_body"], sym["frm_done"])],
             "step_exit": [(sym["frm_after"], sym["frm_end"])]}
    texts = {"step_entry": profiles.STEP_ENTRY, "proc_entry": profiles.PROC_ENTRY,
             "proc_exit": profiles.PROC_EXIT, "step_exit": profiles.STEP_EXIT}
    return {name: {"text": texts[name],
                   "cycles": int(sum(c for pc, c in r.trace if any(a <= pc < b for a, b in spans)))}
            for name, spans in parts.items()}


def calibrate_inline(log=print, profile=None) -> dict:
    """Clocks of each inline integer opcode's sequence, per branch path, in code ``profile``
    (pascal: and the step's frame)."""
    from emulator.iss import target, toolchain

    profile = profile or profiles.get()
    img = toolchain.assemble([("inline.s", _inline_source(profile))])
    board = target.Board(img)
    regs = (0, 0, 0, 0, 0, img.symbols["pframe"]) if profile.structured else ()
    where = ("the globals at d16(A5) (A5 = pframe)" if profile.structured else
             "32-bit variables in memory (absolute long addresses)")
    doc = {"cpu": "MC68000, no wait states", "profile": profile.key,
           "source": f"code profile {profile.label} (emulator/costs/profiles.py) for {where}; "
                     f"clocks by emulator.iss.timing",
           "provenance": {**_made_by("smc68k calibrate"),
                          "paths_per_op": {ops.NAMES[o]: len(p) for o, (_, p) in INLINE.items()}},
           "ops": {}}
    if profile.name == "gcc":
        doc["source"] = ("m68k-linux-gnu-gcc -m68000 -O2 output for 32-bit variables in memory "
                         "(absolute long addresses); clocks by emulator.iss.timing")
        del doc["profile"]
    for op, (seq, paths) in profile.inline().items():
        measured = []
        for label, a, b, c in paths:
            r = board.call(inline_routine(op, c), a=regs,
                           memory={"in_a": a, "in_b": b, "in_c": c})
            measured.append({"path": label, "cycles": r.cycles - 16,
                             "musashi": r.musashi_cycles - 16})
            text = profile.sequence(op, c).replace("{bound}", "3")
            if text != seq:                 # a text per path (IDIFF: the width)
                measured[-1]["sequence"] = text
        cyc = [p["cycles"] for p in measured]
        doc["ops"][ops.NAMES[op]] = {"opcode": op, "sequence": seq, "paths": measured,
                                     "cycles": max(cyc), "min": min(cyc)}
        log(f"{profile.key:8s} {ops.NAMES[op]:8s} {min(cyc):3d}..{max(cyc):3d}  {seq}")
    if profile.structured:
        doc["frame"] = _frame(board, img)
        log(f"{profile.key:8s} frame " + ", ".join(f"{k} {v['cycles']}"
                                                    for k, v in doc["frame"].items()))
    return doc


def calibrate_ffp_calls(log=print, profile=None) -> dict:
    """Clocks of the statement around each FFP routine in code ``profile``: the call minus
    the routine itself (pascal: the runtime's Pascal entry is part of the statement)."""
    from emulator.formats.ffp import kernels
    from emulator.iss import target, toolchain
    from tools import verify_ffp

    profile = profile or profiles.get()
    calls = ffp_costs.calls(profile)
    lines = _harness_data()
    for op, (name, seq) in calls.items():
        lines += _routine(f"call_{name}", seq, profile)
    img = toolchain.assemble(list(verify_ffp.sources()) + profile.runtime_sources(_unit("ffp"))
                             + [("ffpcalls.s", "\n".join(lines) + "\n")])
    board = target.Board(img)
    regs = (0, 0, 0, 0, 0, img.symbols["pframe"]) if profile.structured else ()
    one, two = 0x80000041, 0xC0000042          # FFP 1.0 and 3.0 (any valid words will do)
    doc = {"cpu": "MC68000, no wait states",
           "source": "statements as compiled code would call firmware/runtime/ffp on 32-bit "
                     "variables at absolute long addresses; clocks by emulator.iss.timing; "
                     "wrapper = statement - routine (entry through RTS) - the stub's own RTS",
           "provenance": {**_made_by("smc68k calibrate"),
                          "operands": {"a": f"{one:#010x}", "b": f"{two:#010x}", "i2f": 3}},
           "ops": {}}
    if profile.structured:
        doc["profile"] = profile.name
        doc["source"] = ("code profile pascal (emulator/costs/profiles.py): operands pushed from "
                         "d16(A5), the routine's Pascal entry (emulator/costs/pascal/"
                         "ffp_entries.s), the caller's clean-up; clocks by emulator.iss.timing; "
                         "wrapper = statement with the entry - routine (entry through RTS) - "
                         "the stub's own RTS")
    for op, (name, seq) in calls.items():
        a = 3 if op == ops.I2F else one
        r = board.call(f"call_{name}", a=regs, memory={"in_a": a, "in_b": two})
        routine = int(kernels.cycles_op(op, a, two))
        wrapper = r.cycles - 16 - routine
        doc["ops"][name] = {"opcode": op, "sequence": seq, "wrapper_cycles": wrapper}
        log(f"ffp {profile.name:6s} {name:7s} statement {wrapper:3d} + routine {routine}  {seq}")
    return doc


def _unit(name):
    from emulator import formats
    return formats.get(name)


def calibrate_ieee32_calls(log=print, profile=None) -> dict:
    """Clocks of the statement around each lb1sf68 routine in a non-gcc code ``profile``:
    its total on the ISS minus the routine's own clocks (measured on the same operands
    through the gcc statement of emulator/iss/sfcalls.s), checked constant over the
    directed operands."""
    from emulator.calibration import measure, sampling
    from emulator.iss import lb1sf68, target, toolchain

    profile = profile or _PASCAL
    bench = measure.Bench()
    rewritten, _ = lb1sf68.sources()
    lines = _harness_data()
    stmts = ieee32_costs.call_statements(profile=profile)
    for op, seq in stmts.items():
        lines += _routine(f"pcall_{ops.NAMES[op]}", seq, profile)
    img = toolchain.assemble([*rewritten, *lb1sf68.our_sources(),
                              *profile.runtime_sources(_unit("ieee32")),
                              ("sfpcalls.s", "\n".join(lines) + "\n")])
    board = target.Board(img)
    regs = (0, 0, 0, 0, 0, img.symbols["pframe"])
    doc = {"cpu": "MC68000, no wait states", "profile": profile.name,
           "source": "code profile pascal (emulator/costs/profiles.py): operands pushed from "
                     "d16(A5), the routine's Pascal entry (emulator/costs/pascal/"
                     "ieee32_entries.s), the caller's clean-up; wrapper = the statement's total "
                     "- the routine's clocks on the same operands (emulator/iss/sfcalls.s "
                     "harness); clocks by emulator.iss.timing",
           "provenance": _made_by("smc68k calibrate"), "ops": {}}
    for op in MEASURED_OPS:
        da, db = sampling.directed(op)
        wrappers = set()
        for a, b in list(zip(da.tolist(), db.tolist()))[:16]:
            _, routine, _, _ = bench.one(op, a, b)
            r = board.call(f"pcall_{ops.NAMES[op]}", a=regs, memory={"in_a": a, "in_b": b})
            wrappers.add(r.cycles - 16 - routine)
        if len(wrappers) != 1:
            raise RuntimeError(f"{ops.NAMES[op]}: pascal statement clocks vary: {wrappers}")
        w = wrappers.pop()
        doc["ops"][ops.NAMES[op]] = {"opcode": op, "wrapper": {"text": stmts[op], "cycles": w}}
        log(f"ieee32 {profile.name} {ops.NAMES[op]:4s} statement {w:3d}  {stmts[op]}")
    return doc


def calibrate_fixed(log=print) -> dict:
    """Clocks of the fixed-point statements' instruction forms and rates, on the ISS."""
    from emulator.formats.fixed import forms

    got = forms.measure()
    doc = {"cpu": "MC68000, no wait states",
           "source": "each form after setup instructions that give the registers and flags "
                     "named (emulator/formats/fixed/forms.py); the clocks of that one "
                     "instruction by emulator.iss.timing; a rate: (clocks at n - clocks at 0) "
                     "/ n, checked equal at every point of forms.RATE_POINTS",
           "provenance": {**_made_by("smc68k calibrate"),
                          "rate_points": list(forms.RATE_POINTS)},
           "forms": {name: {"text": instr, "setup": setup, "cycles": got[name]}
                     for name, (setup, instr) in forms.FORMS.items()},
           "rates": {name: {"of": form, "cycles": got[name]}
                     for name, (form, _, _) in forms.RATES.items()}}
    log(f"fixed: {len(forms.FORMS)} instruction forms, rates "
        + ", ".join(f"{n} {got[n]}" for n in forms.RATES))
    return doc


def _write(doc: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")


def _out_dir(args) -> Path | None:
    """The directory to write, checked before any work (None with a message on failure)."""
    import tempfile

    from emulator.costs import tables

    if args.package:
        return None
    d = Path(args.out) if args.out else tables.user_dir()
    try:
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=d):
            pass
    except OSError as exc:
        raise SystemExit(f"smc68k calibrate: error: --out {str(d)!r}: must be a directory this "
                         f"user can write ({exc.strerror or exc})") from None
    return d


def main(argv=None) -> int:
    """Run the calibration; 0 on success, 2 on bad options or if the ISS is not installed."""
    from emulator.iss import toolchain

    from tools.options import summary

    p = argparse.ArgumentParser(prog="smc68k calibrate", description=summary(__doc__))
    p.add_argument("--samples", type=int, default=4000, help="random operand pairs per op")
    p.add_argument("--seed", type=int, default=1, help="seed of the operand sample")
    p.add_argument("--search", type=int, default=200_000,
                   help="worst-case search steps per op (bit flips on the replayed routines, "
                        "from the slowest of 200,000 seeded pairs; default %(default)s)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", metavar="DIR",
                       help="directory for the tables (default: the user's, "
                            "~/.local/share/smc68k/costs; runs read it with --costs DIR)")
    where.add_argument("--package", action="store_true",
                       help="overwrite the package's default tables (maintainers)")
    p.add_argument("--only", choices=sorted(PACKAGE_TABLES), action="append", metavar="TABLE",
                   help="measure only this table (repeatable; one of "
                        f"{', '.join(sorted(PACKAGE_TABLES))}; default: all)")
    p.add_argument("--code", metavar="PROFILE", default=None,
                   help=f"measure only the tables of this code profile ({', '.join(profiles.PROFILES)}; "
                        f"default: every profile's)")
    args = p.parse_args(argv)
    if args.code is not None and args.code not in profiles.PROFILES:
        sys.stderr.write(f"smc68k calibrate: error: --code: must be one of "
                         f"{', '.join(profiles.PROFILES)} (got {args.code!r})\n")
        return 2
    if args.samples < 10 or args.search < 0:
        sys.stderr.write("smc68k calibrate: error: --samples must be >= 10, --search >= 0\n")
        return 2
    try:
        out = _out_dir(args)
    except SystemExit as exc:
        sys.stderr.write(f"{exc}\n")
        return 2
    reason = toolchain.missing()
    if reason:
        sys.stderr.write(f"smc68k calibrate: cannot run the instruction-level 68000: {reason}\n")
        return 2
    paths = {name: (out / name if out is not None else default)
             for name, default in PACKAGE_TABLES.items()}
    makers = {"lb1sf68.json": lambda: calibrate_ieee32(args.samples, args.seed, args.search),
              "m68000_inline.json": calibrate_inline, "ffp_calls.json": calibrate_ffp_calls,
              "fixed_costs.json": calibrate_fixed,
              inline_costs.table_path(_PASCAL).name: lambda: calibrate_inline(profile=_PASCAL),
              inline_costs.table_path(_PASCAL_UNCHECKED).name:
                  lambda: calibrate_inline(profile=_PASCAL_UNCHECKED),
              ffp_costs.table_path(_PASCAL).name: lambda: calibrate_ffp_calls(profile=_PASCAL),
              ieee32_costs.table_path(_PASCAL).name: lambda: calibrate_ieee32_calls(
                  profile=_PASCAL)}
    chosen = [name for name in makers if (not args.only or name in args.only)
              and (args.code is None or _TABLES[name][1] == args.code)]
    t0 = time.perf_counter()
    for name in chosen:
        _write(makers[name](), paths[name])
    print(f"wrote {', '.join(str(paths[n]) for n in chosen)} in {time.perf_counter() - t0:.1f} s")
    if out is not None:
        print(f"runs use them with --costs {out} (or SMC68K_COSTS={out})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
