"""What bus wait states cost the REAL runtimes, measured on the instruction-level 68000.

``smc68k wait-states [--samples N] [--seed S] [--wait-states K]`` runs every FFP
routine (firmware/runtime/ffp, on the typical operands of ``verify-ffp``) and every
lb1sf68 routine of the ieee32 format (on the operands ``calibrate`` samples) on two
boards, one with zero-wait-state memory and one whose memory adds ``K`` clocks to each
bus cycle (``emulator.iss.target.Board(wait_states=K)``), and prints per routine the
mean and the largest clocks on each, their ratio, the mean bus cycles (the manual's
``r + w``, emulator.iss.timing) and the share of the zero-wait-state clocks spent on the
bus (``4 (r + w) / n``).  Routine clocks are entry through ``RTS``, the caller's ``JSR``
and argument pushes excluded.

Every case is also checked: clocks at ``K`` wait states = clocks at 0 + ``K (r + w)``;
any case that differs is counted in the ``mismatches`` column (exit status 1).
The executor and the budget price wait states from the stored bus-cycle tables
(emulator.overheads); this command measures what they stand for on the routines.
"""
from __future__ import annotations

import random

from smc68k.emulator import ops
from smc68k.emulator.calibration import measure as cal
from smc68k.emulator.calibration import sampling
from smc68k.emulator.iss import lb1sf68, target, toolchain
from smc68k.emulator.peripherals import MAX_WAIT_STATES
from smc68k.tools.checks import verify_ffp
from smc68k.tools.cli.options import SEEDS, integer_range
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "measure", "report", "FFP", "IEEE32"]

FFP = ("add", "sub", "mul", "div", "cmp", "neg", "abs", "i2f", "f2i", "sincos")
IEEE32 = ("add", "sub", "mul", "div", "cmp", "i2f", "f2i")     # NEG/ABS are inline code


def _ffp_runs(samples, seed):
    """(label, symbol, Board.call keyword arguments) per FFP case."""
    rng = random.Random(seed)
    for routine in FFP:
        for _ in range(samples):
            a, b = verify_ffp.typical_operands(routine, rng)
            yield f"ffp {routine}", verify_ffp.SYMBOLS[routine], {
                "d": [a & 0xFFFFFFFF, b & 0xFFFFFFFF]}


def _ieee32_runs(samples, seed):
    for name in IEEE32:
        op = getattr(ops, name.upper())
        a, b = sampling.operands(op, samples, seed)
        unary = op in (ops.I2F, ops.F2I)
        for x, y in zip(a.tolist(), b.tolist()):
            stack = [x & 0xFFFFFFFF] if unary else [x & 0xFFFFFFFF, y & 0xFFFFFFFF]
            yield f"ieee32 {name}", cal.ROUTINES[op], {"stack": stack}


def measure(samples: int = 300, seed: int = 1, wait_states: int = 1) -> list[dict]:
    """Per routine: n, mean/max clocks at 0 and ``wait_states``, mean bus cycles, mismatches."""
    ffp_img = toolchain.assemble([str(p) for p in verify_ffp.sources()])
    suites = [(ffp_img, _ffp_runs(samples, seed))]
    if toolchain.missing() is None:
        suites.append((lb1sf68.image(), _ieee32_runs(samples, seed)))
    rows: dict[str, dict] = {}
    for img, runs in suites:
        zero, slow = target.Board(img), target.Board(img, wait_states=wait_states)
        for label, symbol, kwargs in runs:
            r0, rk = zero.call(symbol, **kwargs), slow.call(symbol, **kwargs)
            row = rows.setdefault(label, {"routine": label, "symbol": symbol, "n": 0, "sum0": 0,
                                          "sumk": 0, "max0": 0, "maxk": 0, "bus": 0,
                                          "mismatches": 0})
            row["n"] += 1
            row["sum0"] += r0.cycles
            row["sumk"] += rk.cycles
            row["max0"] = max(row["max0"], r0.cycles)
            row["maxk"] = max(row["maxk"], rk.cycles)
            row["bus"] += r0.bus_cycles
            row["mismatches"] += rk.cycles != r0.cycles + wait_states * r0.bus_cycles
    out = []
    for row in rows.values():
        n = row["n"]
        mean0, meank = row["sum0"] / n, row["sumk"] / n
        out.append({"routine": row["routine"], "symbol": row["symbol"], "n": n,
                    "mean_0": round(mean0, 1), "mean_ws": round(meank, 1),
                    "ratio_mean": round(meank / mean0, 4),
                    "max_0": row["max0"], "max_ws": row["maxk"],
                    "ratio_max": round(row["maxk"] / row["max0"], 4),
                    "bus_mean": round(row["bus"] / n, 1),
                    "bus_share": round(4 * row["bus"] / row["sum0"], 4),
                    "mismatches": row["mismatches"]})
    return out


def report(rows: list[dict], samples: int, seed: int, wait_states: int) -> Report:
    cols = ["routine", "n", "mean @0", f"mean @{wait_states}", "ratio", "max @0",
            f"max @{wait_states}", "ratio max", "bus r+w", "bus share", "mismatches"]
    table = Table(f"routine clocks at 0 and {wait_states} wait state(s)", cols,
                  [[r["routine"], r["n"], r["mean_0"], r["mean_ws"], r["ratio_mean"], r["max_0"],
                    r["max_ws"], r["ratio_max"], r["bus_mean"], r["bus_share"], r["mismatches"]]
                   for r in rows])
    data = {"samples": samples, "seed": seed, "wait_states": wait_states, "routines": rows}
    notes = [f"{samples} operands per routine (seed {seed}): FFP typical operands "
             "(verify-ffp), ieee32 calibration operands; clocks entry through RTS.",
             "bus share = 4 (r + w) / clocks at 0 wait states: the part of the time a wait "
             "state stretches."]
    return Report("Wait states on the REAL runtimes (ISS)", data, [table], notes)


def add_args(p) -> None:
    """The options of ``smc68k wait-states``."""
    p.add_argument("--samples", type=integer_range(1, 100_000), default=300,
                   help="operands per routine (1 to 100,000; default %(default)s)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=1)
    p.add_argument("--wait-states", type=integer_range(1, MAX_WAIT_STATES), default=1,
                   help=f"wait states of the slow board (1 to {MAX_WAIT_STATES}; "
                        "default %(default)s)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict:
    """The ISS and the cross assembler; lb1sf68's routines are measured where libgcc is
    installed too."""
    return {"libgcc": False}


def run(args) -> int:
    """``smc68k wait-states``: exit 0 when every case obeys the wait-state rule, 1 if not."""
    rows = measure(args.samples, args.seed, args.wait_states)
    print(report(rows, args.samples, args.seed, args.wait_states).render(args.format))
    return 0 if all(r["mismatches"] == 0 for r in rows) else 1
