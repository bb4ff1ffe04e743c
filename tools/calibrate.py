"""``smc68k calibrate``: measure the 68000 cost tables on the instruction-level 68000.

Writes four tables into a directory: by default the user's
(``~/.local/share/smc68k/costs``, emulator.costs.tables.user_dir), or ``--out DIR``,
or with ``--package`` into the package itself (its read-only defaults: for the
project's maintainers).  A run reads a user's tables only when told to
(``SMC68K_COSTS=DIR`` or ``--costs DIR``).  The measured content is
deterministic (the same options give the same tables); each file's
``provenance`` records how it was made (command, seed and sample counts, the
cross-toolchain and machine68k versions, the date).

- ``lb1sf68.json`` (package: emulator/formats/ieee32/): the ieee32 REAL operations as compiled code
  calls GCC's lb1sf68 (rewritten for the 68000, see emulator/iss/lb1sf68.py).
  Per operation: the call statement and its clocks, the fitted per-class model
  (emulator/formats/ieee32/costs.py), measured mean/min/max, Musashi's total
  beside the exact one, the worst case found, and the model's error on the
  calibration sample.  Samples: ``--samples`` seeded operand pairs
  (emulator/calibration/sampling.py) plus the directed boundary cases, plus a seeded
  worst-case search (``--search`` bit-flip steps from the slowest cases found).
- ``m68000_inline.json`` (package: emulator/costs/): the inline integer opcodes
  (IADD .. IEQ0) as the 68000 code a compiler emits for them, each with its
  instruction sequence, clocks per branch path, and the maximum.
- ``ffp_calls.json`` (package: emulator/formats/ffp/): the statement around each
  FFP routine call (emulator/formats/ffp/costs.py ``CALLS``).
- ``fixed_costs.json`` (package: emulator/formats/fixed/): the clocks of every
  instruction form the fixed-point statements are made of, and the per-bit rates
  of ``MULU.W``, ``MULS.W`` and register-count shifts
  (emulator/formats/fixed/forms.py).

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
from emulator.costs.statements import INLINE, sequence
from emulator.formats.ffp import costs as ffp_costs
from emulator.formats.fixed import costs as fixed_costs
from emulator.formats.ieee32 import costs as ieee32_costs

__all__ = ["main", "INLINE", "inline_routine", "calibrate_ieee32", "calibrate_inline", "calibrate_ffp_calls", "calibrate_fixed",
           "compare_results", "PACKAGE_TABLES"]

# file name -> its read-only default in the package
PACKAGE_TABLES = {p.name: p for p in (ieee32_costs.TABLE_PATH, inline_costs.INLINE_PATH,
                                      ffp_costs.TABLE_PATH, fixed_costs.TABLE_PATH)}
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


def _search(bench, opcode: int, a: np.ndarray, b: np.ndarray, total: np.ndarray,
            steps: int, seed: int) -> tuple[int, int, int]:
    """Bit-flip hill climb from the slowest cases: (worst total, a, b)."""
    rng = np.random.default_rng([int(seed), int(opcode), 7])
    order = np.argsort(-total, kind="stable")[:8]
    pool = [(int(total[i]), int(a[i]), int(b[i])) for i in order]
    binary = opcode in (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.CMP)
    for _ in range(steps):
        t, x, y = pool[int(rng.integers(len(pool)))]
        for _ in range(int(rng.integers(1, 4))):
            if binary and rng.random() < 0.5:
                y ^= 1 << int(rng.integers(32))
            else:
                x ^= 1 << int(rng.integers(32))
        _, routine, wrapper, _ = bench.one(opcode, x, y)
        cand = routine + wrapper
        worst = min(range(len(pool)), key=lambda k: pool[k][0])
        if cand > pool[worst][0]:
            pool[worst] = (cand, x, y)
    return max(pool)


def calibrate_ieee32(samples: int, seed: int, search: int, log=print) -> dict:
    """Measure, fit and search every REAL opcode of the ieee32 runtime; the table as a dict."""
    from emulator.calibration import fit, measure, sampling

    bench = measure.Bench()
    doc = {"format": "ieee32",
           "library": "libgcc lb1sf68 (GCC soft-float for m68k), rewritten for the MC68000",
           "model": "emulator.formats.ieee32.costs (classes and features: "
                    "emulator.formats.ieee32.features)",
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
        coef, classes = fit.fit_classes(op, a, b, m.routine)
        pred = np.floor(fit.predict(op, coef, ra, rb) + 0.5)
        err = np.abs(pred - m.routine[:samples])
        worst, wa, wb = _search(bench, op, a, b, m.total, search, seed)
        worst = max(worst, int(m.total.max()))
        total = m.total
        for cls in classes:
            cls["coef"] = coef[cls["class"]].tolist()
        entry = {
            "opcode": op,
            "routine": measure.ROUTINES[op],
            "wrapper": {"text": bench.wrapper_text(op), "cycles": int(wrappers[0])},
            "classes": classes,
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
            "model_mae_relative": round(float(err.mean() / total[:samples].mean()), 5),
            "model_max_error": int(err.max()),
        }
        doc["ops"][ops.NAMES[op]] = entry
        log(f"{ops.NAMES[op]:4s} {m.routine.size:6d} runs  total mean {total.mean():8.1f}  "
            f"min {total.min():5d}  max {total.max():5d}  wcet {worst:5d}  "
            f"MAE {entry['model_mae_relative'] * 100:5.2f} %  "
            f"Musashi/exact {entry['measured']['musashi_over_exact']:.4f}  "
            f"ieee32 mismatches {mismatches}  ({time.perf_counter() - t0:.1f} s)")
    return doc


def inline_routine(op: int, c: int = 0) -> str:
    """The label of the routine that runs inline ``op``'s text for constant operand ``c``
    (one routine per opcode; IDIFF: one per port width)."""
    return f"inl_{ops.NAMES[op]}" + (str(int(c)) if op == ops.IDIFF else "")


def _inline_routines() -> dict:
    """``{label: text}`` of every inline routine calibrate measures."""
    out = {}
    for op, (_, paths) in INLINE.items():
        for _label, _a, _b, c in paths:
            out[inline_routine(op, c)] = sequence(op, c)
    return out


def _inline_source() -> str:
    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_c, in_r",
             "in_a:\t.long 0", "in_b:\t.long 0", "in_c:\t.long 0", "in_r:\t.long 0",
             "in_tab:\t.space 16", "\t.text"]
    for name, seq in _inline_routines().items():
        lines += [f"\t.globl {name}", f"{name}:"]
        lines += ["\t" + part.strip() for part in seq.split(";")]
        lines += ["\trts"]
    return "\n".join(lines) + "\n"


def calibrate_inline(log=print) -> dict:
    """Clocks of each inline integer opcode's sequence, per branch path."""
    from emulator.iss import target, toolchain

    img = toolchain.assemble([("inline.s", _inline_source())])
    board = target.Board(img)
    doc = {"cpu": "MC68000, no wait states",
           "source": "m68k-linux-gnu-gcc -m68000 -O2 output for 32-bit variables in memory "
                     "(absolute long addresses); clocks by emulator.iss.timing",
           "provenance": {**_made_by("smc68k calibrate"),
                          "paths_per_op": {ops.NAMES[o]: len(p) for o, (_, p) in INLINE.items()}},
           "ops": {}}
    for op, (seq, paths) in INLINE.items():
        measured = []
        for label, a, b, c in paths:
            r = board.call(inline_routine(op, c), memory={"in_a": a, "in_b": b, "in_c": c})
            measured.append({"path": label, "cycles": r.cycles - 16,
                             "musashi": r.musashi_cycles - 16})
            if sequence(op, c) != seq:                 # a text per path (IDIFF: the width)
                measured[-1]["sequence"] = sequence(op, c)
        cyc = [p["cycles"] for p in measured]
        doc["ops"][ops.NAMES[op]] = {"opcode": op, "sequence": seq, "paths": measured,
                                     "cycles": max(cyc), "min": min(cyc)}
        log(f"{ops.NAMES[op]:8s} {min(cyc):3d}..{max(cyc):3d}  {seq}")
    return doc


def calibrate_ffp_calls(log=print) -> dict:
    """Clocks of the statement around each FFP routine: the call minus the routine itself."""
    from emulator.formats.ffp import kernels
    from emulator.iss import target, toolchain
    from tools import verify_ffp

    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_r, in_s",
             "in_a:\t.long 0", "in_b:\t.long 0", "in_r:\t.long 0", "in_s:\t.long 0", "\t.text"]
    for op, (name, seq) in ffp_costs.CALLS.items():
        lines += [f"\t.globl call_{name}", f"call_{name}:"]
        lines += ["\t" + part.strip() for part in seq.split(";")] + ["\trts"]
    img = toolchain.assemble(list(verify_ffp.sources()) + [("ffpcalls.s", "\n".join(lines) + "\n")])
    board = target.Board(img)
    one, two = 0x80000041, 0xC0000042          # FFP 1.0 and 3.0 (any valid words will do)
    doc = {"cpu": "MC68000, no wait states",
           "source": "statements as compiled code would call firmware/runtime/ffp on 32-bit "
                     "variables at absolute long addresses; clocks by emulator.iss.timing; "
                     "wrapper = statement - routine (entry through RTS) - the stub's own RTS",
           "provenance": {**_made_by("smc68k calibrate"),
                          "operands": {"a": f"{one:#010x}", "b": f"{two:#010x}", "i2f": 3}},
           "ops": {}}
    for op, (name, seq) in ffp_costs.CALLS.items():
        a = 3 if op == ops.I2F else one
        r = board.call(f"call_{name}", memory={"in_a": a, "in_b": two})
        routine = int(kernels.cycles_op(op, a, two))
        wrapper = r.cycles - 16 - routine
        doc["ops"][name] = {"opcode": op, "sequence": seq, "wrapper_cycles": wrapper}
        log(f"ffp {name:7s} statement {wrapper:3d} + routine {routine}  {seq}")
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

    p = argparse.ArgumentParser(prog="smc68k calibrate", description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=4000, help="random operand pairs per op")
    p.add_argument("--seed", type=int, default=1, help="seed of the operand sample")
    p.add_argument("--search", type=int, default=2000, help="worst-case search steps per op")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", metavar="DIR",
                       help="directory for the four tables (default: the user's, "
                            "~/.local/share/smc68k/costs; runs read it with --costs DIR)")
    where.add_argument("--package", action="store_true",
                       help="overwrite the package's default tables (maintainers)")
    p.add_argument("--only", choices=sorted(PACKAGE_TABLES), action="append", metavar="TABLE",
                   help="measure only this table (repeatable; one of "
                        f"{', '.join(sorted(PACKAGE_TABLES))}; default: all four)")
    args = p.parse_args(argv)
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
              "fixed_costs.json": calibrate_fixed}
    chosen = [name for name in makers if not args.only or name in args.only]
    t0 = time.perf_counter()
    for name in chosen:
        _write(makers[name](), paths[name])
    print(f"wrote {', '.join(str(paths[n]) for n in chosen)} in {time.perf_counter() - t0:.1f} s")
    if out is not None:
        print(f"runs use them with --costs {out} (or SMC68K_COSTS={out})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
