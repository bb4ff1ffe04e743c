"""``smc68k verify-ffp``: the FFP runtime on the instruction-level 68000 against its model.

Assembles firmware/runtime/ffp/*.s, runs every routine on the 68000 (machine68k
with the project's exact timing model, emulator.iss) and compares, case by case,
with emulator.formats.ffp: the result word(s), the V flag (and for ffp_cmp the N/Z
flags it documents), the exact clocks (entry through RTS), the registers each
routine must preserve, and the derived worst case (no case may exceed it).

Cases per routine (seeded): ``--samples`` "typical" operands (the distributions in
``TYPICAL``; the reported mean/min/max are over these), ``--samples // 2`` words drawn
uniformly from all valid FFP words (or int32 values), and the directed boundary
cases (zero, smallest and largest magnitudes, exponent overflow and underflow,
cancellation, rounding carries, int32 limits, multiples of pi/2), and the directed
operands of :mod:`tools.checks.ffp_paths` that reach the paths random operands almost never
take (mul's rounding carry, div's overflowing second quotient digit).

Instruction coverage: every instruction of each routine that some case executed
(:mod:`emulator.iss.coverage`); an instruction no case reached is a failure, so no
path of the runtime goes unverified (the runtime has no dead code: the block sincos
once kept for a zero top long after its reduction, which no FFP word reaches, is
removed, :func:`tools.checks.ffp_paths.least_reduced_top_long` the proof).

Exit status 0 only if there is no mismatch of any kind; 2 if the toolchain or
machine68k is missing (the message says how to install them).
"""
from __future__ import annotations

import argparse
import math
import random
from pathlib import Path

from smc68k.emulator.formats import ffp
from smc68k.emulator.formats.ffp import kernels as K
from smc68k.emulator.iss import coverage, target, toolchain
from smc68k.tools.checks import ffp_paths
from smc68k.tools.cli.options import SEEDS, integer_range
from smc68k.tools.cli.progress import progress_bar
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "cases", "verify", "mismatches", "report", "sources", "case_count", "routine_coverage", "typical_operands",
           "ROUTINES", "SYMBOLS", "TYPICAL", "MAX_SAMPLES"]

RUNTIME = Path(__file__).resolve().parents[2] / "firmware" / "runtime" / "ffp"
ROUTINES = ("add", "sub", "mul", "div", "cmp", "neg", "abs", "i2f", "f2i", "sincos")
SYMBOLS = {"add": "ffp_add", "sub": "ffp_sub", "mul": "ffp_mul", "div": "ffp_div",
           "cmp": "ffp_cmp", "neg": "ffp_neg", "abs": "ffp_abs", "i2f": "ffp_from_int",
           "f2i": "ffp_to_int", "sincos": "ffp_sincos"}
# registers a routine may change (0..7 = D0..D7, 8..15 = A0..A7); everything else is checked
SCRATCH = {"add": {0, 1, 8, 9}, "sub": {0, 1, 8, 9}, "mul": {0, 1, 8, 9}, "div": {0, 1, 8, 9},
           "cmp": {0}, "neg": {0}, "abs": {0}, "i2f": {0, 1}, "f2i": {0, 1},
           "sincos": {0, 1, 8, 9}}
TYPICAL = {
    "add": "exponents 56..72 (|a| in 2^-8..2^8), eb = ea + U(-8..8), random signs",
    "sub": "as add",
    "mul": "exponents 56..72, random signs",
    "div": "exponents 56..72, random signs",
    "cmp": "exponents 56..72, random signs",
    "neg": "exponents 56..72, random signs",
    "abs": "exponents 56..72, random signs",
    "i2f": "bit length U(1..31), random sign",
    "f2i": "|a| in [1, 2^31): exponents 65..95, random signs",
    "sincos": "x uniform in (-8, 8)",
}
M32 = 0xFFFFFFFF
# 10^6 typical operands per routine: 1.5 x 10^6 cases each, about an hour for all ten at the
# ISS's few thousand cases a second; the README's thorough check uses 30,000
MAX_SAMPLES = 10**6
_FILL = [0, 0, 0x22222222, 0x33333333, 0x44444444, 0x55555555, 0x66666666, 0x77777777]
_AFILL = [0x00088880, 0x00099990, 0x000AAAA0, 0x000BBBB0, 0x000CCCC0, 0x000DDDD0, 0x000EEEE0]


def sources() -> list[Path]:
    """The runtime's assembly sources."""
    return sorted(RUNTIME.glob("*.s"))


# --- operands -----------------------------------------------------------------------------
def _word(rng, e, sign=None):
    s = rng.getrandbits(1) if sign is None else sign
    return ((rng.getrandbits(23) | (1 << 23)) << 8) | (s << 7) | e


def _any_word(rng):
    return 0 if rng.random() < 0.02 else _word(rng, rng.randint(0, 127))


def _int32(rng, bits):
    v = rng.getrandbits(bits) | (1 << (bits - 1)) if bits else 0
    return -v if rng.getrandbits(1) else v


def _typical(routine, rng):
    if routine in ("add", "sub"):
        ea = rng.randint(56, 72)
        return _word(rng, ea), _word(rng, min(127, max(0, ea + rng.randint(-8, 8))))
    if routine in ("mul", "div", "cmp"):
        return _word(rng, rng.randint(56, 72)), _word(rng, rng.randint(56, 72))
    if routine in ("neg", "abs"):
        return _word(rng, rng.randint(56, 72)), 0
    if routine == "i2f":
        v = _int32(rng, rng.randint(1, 31))
        return v, 0
    if routine == "f2i":
        return _word(rng, rng.randint(65, 95)), 0
    return ffp.encode(rng.uniform(-8.0, 8.0)), 0


def typical_operands(routine: str, rng: random.Random) -> tuple[int, int]:
    """One typical operand pair (a, b) of ``routine`` (the distributions of ``TYPICAL``)."""
    return _typical(routine, rng)


def _uniform(routine, rng):
    if routine == "i2f":
        v = rng.getrandbits(32)
        return (v - (1 << 32) if v >> 31 else v), 0
    a = _any_word(rng)
    if routine in ("add", "sub") and rng.random() < 0.5:      # near exponents, cancellation
        b = _word(rng, min(127, max(0, (a & 0x7F) + rng.randint(-27, 27))))
        if rng.random() < 0.2:
            b = (a ^ 0x80) ^ (rng.getrandbits(3) << 8) if a else 0
        return a, b
    return a, _any_word(rng)


_SPECIAL = [0, 0x80000000, 0x80000080, 0xFFFFFF7F, 0xFFFFFFFF, 0x80000041, 0x800000C1,
            0x80000040, 0xFFFFFF40, 0xFFFFFF41, 0x80000001, 0x80000081, 0xFFFFFF00, 0xFFFFFF80,
            0x8000007F, 0xFFFFFF3F, 0xC90FDA41, 0xB504F340, 0x80000060, 0xFFFFFF60]
_INTS = [0, 1, -1, 2, -2, 0x7FFFFFFF, -0x80000000, -0x7FFFFFFF, 1 << 24, -(1 << 24),
         (1 << 24) + 1, (1 << 24) - 1, (1 << 25) - 1, (1 << 25) + 1, 0x7FFFFF80, 0x7FFFFFC0,
         0x7FFFFF7F, 65535, 65536, -65536, 0xFFFFFF, 0x1000000, 255, 256, 12345678]


def _boundary(routine):
    if routine == "i2f":
        return [(i, 0) for i in _INTS]
    if routine == "f2i":
        cases = [(w, 0) for w in _SPECIAL]
        for e in (63, 64, 65, 66, 87, 88, 89, 95, 96, 97, 127):
            for m in (0x800000, 0xFFFFFF, 0xC00001):
                for s in (0, 0x80):
                    cases.append(((m << 8) | s | e, 0))
        return cases
    if routine == "sincos":
        cases = [(w, 0) for w in _SPECIAL]
        for e in (51, 52, 53, 54, 63, 64, 65, 71, 72, 73, 74, 100, 127):
            for m in (0x800000, 0xFFFFFF, 0xA2F983):
                cases.append(((m << 8) | e, 0))
        for k in range(1, 12):                      # neighbours of k * pi/2
            w = ffp.encode(k * math.pi / 2)
            for d in (-1, 0, 1):
                v = w + (d << 8)
                if v >> 31 and not v >> 32:
                    cases += [(v, 0), (v | 0x80, 0)]
        return cases
    if routine in ("neg", "abs"):
        return [(w, 0) for w in _SPECIAL]
    cases = [(a, b) for a in _SPECIAL for b in _SPECIAL]
    if routine in ("add", "sub"):
        for a in (0x80000040, 0xFFFFFF40, 0xABCDEF55, 0x80000001, 0x8000007F, 0xFFFFFF7F):
            for d in range(0, 4):
                b = (a ^ 0x80) + (d << 8) if (a >> 8) + d < 1 << 24 else a ^ 0x80
                cases += [(a, b), (b, a), (a, (a ^ 0x80) & 0xFFFFFFFF)]
            for db in (1, 2, 24, 25, 26, 27):
                e = (a & 0x7F) - db
                if e >= 0:
                    cases += [(a, (0xFFFFFF00 | e)), (a, (0xFFFFFF80 | e)), (a, 0x80000080 | e)]
    return cases


# --- running ------------------------------------------------------------------------------
def _model(routine, a, b):
    """(result tuple, V, clocks) from the numba model."""
    if routine == "add":
        return (K.add(a, b),), K.add_v(a, b), K.cycles_add(a, b)
    if routine == "sub":
        return (K.sub(a, b),), K.sub_v(a, b), K.cycles_sub(a, b)
    if routine == "mul":
        return (K.mul(a, b),), K.mul_v(a, b), K.cycles_mul(a, b)
    if routine == "div":
        return (K.div(a, b),), K.div_v(a, b), K.cycles_div(a, b)
    if routine == "cmp":
        return (K.cmp(a, b),), 0, K.cycles_cmp(a, b)
    if routine == "neg":
        return (K.neg(a),), 0, K.cycles_neg(a)
    if routine == "abs":
        return (K.abs_(a),), 0, K.cycles_abs(a)
    if routine == "i2f":
        return (K.from_int(a),), 0, K.cycles_from_int(a)
    if routine == "f2i":
        return (K.to_int(a),), K.to_int_v(a), K.cycles_to_int(a)
    s, c = K.sincos(a)
    return (s, c), 0, K.cycles_sincos(a)


def _on_68000(board, routine, a, b):
    """(result tuple, V, clocks, CCR-contract ok, clobbered registers) on the 68000."""
    d = list(_FILL)
    d[0], d[1] = a & M32, b & M32
    r = board.call(SYMBOLS[routine], d=d, a=_AFILL)
    v = (r.ccr >> 1) & 1
    if routine == "cmp":
        res = (r.d0_signed(),)
        n, z = (r.ccr >> 3) & 1, (r.ccr >> 2) & 1
        ccr_ok = n == (res[0] < 0) and z == (res[0] == 0)
    elif routine == "f2i":
        res, ccr_ok = (r.d0_signed(),), True
    elif routine == "sincos":
        res, ccr_ok = (r.d0, r.d[1]), True
    else:
        res, ccr_ok = (r.d0,), True
    before = d + _AFILL
    after = list(r.d) + list(r.a[:7])
    clobbered = [i for i in range(15) if i not in SCRATCH[routine] and after[i] != before[i]]
    return res, v, r.cycles, ccr_ok, clobbered


def _directed(routine):
    return _boundary(routine) + ffp_paths.directed(routine)


def case_count(samples: int, routines=ROUTINES) -> int:
    """Cases :func:`verify` runs: per routine the typical, the uniform and the directed ones."""
    return sum(samples + samples // 2 + len(_directed(r)) for r in routines)


def _board():
    return target.Board(toolchain.assemble([str(p) for p in sources()],
                                           asflags=coverage.KEEP_LABELS))


def routine_coverage(board, routines=ROUTINES) -> dict:
    """Per routine: instructions, reached, and the missed addresses.

    ``board`` is the one :func:`verify` ran the cases on (its image assembled with the
    local labels kept); a routine's code is its global label's block
    (:func:`emulator.iss.coverage.code_map`), ``ffp_sub``'s included in ``sub``.
    """
    img = board.image
    code = coverage.code_map(img, sources())
    ran = board.executed
    out = {}
    for routine in routines:
        pcs = code[SYMBOLS[routine]]
        missed = [pc for pc in pcs if pc not in ran]
        reached = len(pcs) - len(missed)
        out[routine] = {"instructions": len(pcs), "reached": reached, "missed": len(missed),
                        "missed_at": [img.symbol_at(pc) for pc in missed[:5]],
                        "percent": 100.0 * reached / max(1, len(pcs))}
    return out


def cases(routine: str, samples: int, seed: int) -> tuple[list, list]:
    """``(typical, rest)``: the operand pairs of ``routine``, seeded per routine:
    ``samples`` typical ones, then ``samples // 2`` uniform words and the directed
    boundary cases."""
    rng = random.Random(f"{seed}:{routine}")
    typical = [_typical(routine, rng) for _ in range(samples)]
    return typical, [_uniform(routine, rng) for _ in range(samples // 2)] + _directed(routine)


def verify(samples: int = 2000, seed: int = 1, routines=ROUTINES, board=None,
           advance=None) -> dict:
    """Run the comparison; returns per-routine statistics and mismatch examples.

    ``advance(n)``, if given, is called after each case with n = 1 (a progress bar).
    """
    if board is None:
        board = _board()
    out = {}
    for routine in routines:
        typical, rest = cases(routine, samples, seed)
        stats = {"cases": 0, "result": 0, "v": 0, "cycles": 0, "ccr": 0, "clobbered": 0,
                 "over_wcet": 0, "examples": [], "wcet": ffp.wcet(routine),
                 "motorola": ffp.motorola_cycles(routine)}
        cyc_typ, cyc_all = [], []
        for k, (a, b) in enumerate(typical + rest):
            want, wv, wc = _model(routine, a, b)
            got, gv, gc, ccr_ok, clob = _on_68000(board, routine, a, b)
            stats["cases"] += 1
            bad = []
            if tuple(got) != tuple(want):
                stats["result"] += 1
                bad.append("result")
            if gv != wv:
                stats["v"] += 1
                bad.append("V")
            if gc != wc:
                stats["cycles"] += 1
                bad.append("cycles")
            if not ccr_ok:
                stats["ccr"] += 1
                bad.append("CCR")
            if clob:
                stats["clobbered"] += 1
                bad.append("registers " + ",".join(("D%d" % i) if i < 8 else ("A%d" % (i - 8))
                                                   for i in clob))
            if gc > stats["wcet"]:
                stats["over_wcet"] += 1
                bad.append("above WCET")
            if bad and len(stats["examples"]) < 5:
                stats["examples"].append({"a": a, "b": b, "what": bad,
                                          "68000": list(got) + [gv, gc],
                                          "model": list(want) + [wv, wc]})
            cyc_all.append(gc)
            if k < len(typical):
                cyc_typ.append(gc)
            if advance is not None:
                advance(1)
        stats["mean"] = sum(cyc_typ) / len(cyc_typ) if cyc_typ else float("nan")
        stats["min"] = min(cyc_typ) if cyc_typ else 0
        stats["max"] = max(cyc_typ) if cyc_typ else 0
        stats["max_all"] = max(cyc_all)
        stats["min_all"] = min(cyc_all)
        out[routine] = stats
    for routine, cov in routine_coverage(board, routines).items():
        out[routine]["coverage"] = cov
    return out


def mismatches(results: dict) -> int:
    """Mismatches of every kind, and instructions no case reached (an unverified path)."""
    return sum(s[k] for s in results.values()
               for k in ("result", "v", "cycles", "ccr", "clobbered", "over_wcet")) + sum(
        s["coverage"]["missed"] for s in results.values() if "coverage" in s)


def report(results: dict, samples: int, seed: int) -> Report:
    rows, notes = [], []
    for routine, s in results.items():
        mot = s["motorola"]
        rows.append([routine, s["cases"], s["result"] + s["v"] + s["ccr"], s["cycles"],
                     s["clobbered"], s["mean"], s["min"], s["max"], s["max_all"], s["wcet"],
                     "-" if mot is None else mot,
                     "-" if mot is None else f"{100.0 * (s['mean'] / mot - 1):+.1f}%"])
        for ex in s["examples"]:
            notes.append(f"{routine} a={ex['a']:#x} b={ex['b']:#x}: {', '.join(ex['what'])}; "
                         f"68000 {ex['68000']} model {ex['model']}")
    total = mismatches(results)
    title = (f"FFP runtime vs model on the 68000: {total} mismatches "
             f"(seed {seed}, samples {samples})")
    table = Table("clocks at 8 MHz (1 us = 8 clocks), entry through RTS; mean/min/max over "
                  "the typical operands",
                  ["routine", "cases", "result/flag mismatches", "cycle mismatches",
                   "clobbered", "mean", "min", "max", "max (all cases)", "model WCET",
                   "Motorola avg", "mean vs Motorola"], rows)
    typical = Table("typical operands", ["routine", "distribution"],
                    [[r, TYPICAL[r]] for r in results])
    cov_rows = []
    for routine, st in results.items():
        c = st["coverage"]
        cov_rows.append([routine, c["instructions"], c["reached"], c["missed"],
                         f"{c['percent']:.1f} %", ", ".join(c["missed_at"]) or "-"])
    cover = Table("instruction coverage (of every instruction)",
                  ["routine", "instructions", "reached", "missed", "coverage",
                   "first missed"], cov_rows)
    data = {"seed": seed, "samples": samples, "mismatches": total, "routines": results}
    return Report(title, data, [table, cover, typical], notes)


def _routines(text):
    names = [r for r in text.split(",") if r]
    if not names or any(r not in ROUTINES for r in names):
        raise argparse.ArgumentTypeError(f"must be a comma-separated subset of "
                                         f"{','.join(ROUTINES)} (got {text!r})")
    return names


def add_args(p) -> None:
    """The options of ``smc68k verify-ffp``."""
    p.add_argument("--samples", type=integer_range(1, MAX_SAMPLES), default=2000,
                   help=f"typical operands per routine (1 to {MAX_SAMPLES:,}; default %(default)s)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=1)
    p.add_argument("--routines", type=_routines, default=list(ROUTINES),
                   help="comma-separated subset of " + ",".join(ROUTINES))
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict:
    """The ISS and the cross assembler; the FFP runtime is ours, so no libgcc."""
    return {"libgcc": False}


def run(args) -> int:
    """``smc68k verify-ffp``: exit 0 when the runtime and its model agree everywhere, 1
    otherwise."""
    with progress_bar(case_count(args.samples, args.routines), "verify-ffp",
                      enabled=args.format == "text") as advance:
        results = verify(args.samples, args.seed, args.routines, advance=advance)
    print(report(results, args.samples, args.seed).render(args.format))
    return 0 if mismatches(results) == 0 else 1
