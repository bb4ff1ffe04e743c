"""``smc68k budget`` and ``smc68k listing``: where the 68000's cycles go in one control step.

Static worst case: the sum of every operation's worst-case cost (the program is
straight-line, so every operation runs every step).  Observed: the cycles of
each step over a run of the paper's experiment.
"""
from __future__ import annotations

import linecache
import os

from smc68k.emulator import codegen, formats
from smc68k.emulator import ops as O
from smc68k.emulator.costs import profiles
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.program import C_BLOCK, C_LINE, C_OP
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import simulate
from smc68k.tools.reports.report import Report, Table

__all__ = ["profile", "run_unit", "budget_report", "ranges_table", "listing_report",
           "asm_texts"]

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def profile(cfg=None, trace=None, log_ranges=False):
    """(trace, program, mean cycles per op, max per op, static worst case per op).

    From a fresh run of ``cfg``, or from a saved ``trace``: it carries its program, its
    per-operation clocks and its static worst case per operation, priced when it ran in
    the unit it ran (a configured one, e.g. a 16-bit fixed-point unit, which the format's
    name in its metadata would not give back).
    """
    trace = simulate(cfg, log_ranges=log_ranges) if trace is None else trace
    if trace.program is None or trace.op_cycles is None or trace.op_wcet is None:
        raise ValueError("trace: it holds no program, per-operation clocks or static worst "
                         "case (saved by an older smc68k?); run it again")
    return trace, trace.program, trace.op_cycles.mean, trace.op_cycles.max, trace.op_wcet


def run_unit(cfg=None, trace=None):
    """The number format unit a run of ``cfg`` uses, or the one a saved ``trace`` ran.

    A saved run names its format; None when its unit was configured apart from the
    registry's (``meta["arith_registered"]``: only the configuration holds such a unit).
    """
    if trace is None or cfg is not None:
        return formats.get((cfg or Config()).scenario.arith)
    if not trace.meta.get("arith_registered", True):
        return None
    return formats.get(trace.meta["arith"])


class _Board:
    """The clock and period a trace was run with (its metadata)."""

    def __init__(self, meta):
        self.clock_hz = float(meta["clock_hz"])
        self.period_s = float(meta["period_s"])
        self.budget_cycles = int(meta["budget_cycles"])


def budget_report(cfg=None, profiled=None, trace=None) -> Report:
    """The budget of ``cfg``'s step, or of a saved ``trace`` (``profiled``: a :func:`profile`
    result to reuse)."""
    trace, prog, mean, _, wcet = profiled or profile(cfg, trace)
    board = _Board(trace.meta)
    arith = trace.meta["arith"]
    budget = board.budget_cycles
    total_wcet = int(wcet.sum())
    extra = trace.meta.get("overheads") or {"worst": 0, "mean": 0.0, "assumed": "board overheads: none"}
    total_wcet += int(extra["worst"])           # board overheads (emulator.overheads), their own row
    # a trace's cycles hold the overheads the loop ran (older traces: add the worst case)
    cyc = trace.cycles if extra.get("in_cycles") else trace.cycles + int(extra["worst"])
    observed = {"min": int(cyc.min()), "mean": float(cyc.mean()) if extra.get("in_cycles")
                else float(trace.cycles.mean() + extra["mean"]), "max": int(cyc.max())}
    blocks = []
    for b, name in enumerate(prog.blocks):
        sel = prog.code[:, C_BLOCK] == b
        if not sel.any():
            continue
        blocks.append({"name": name, "ops": int(sel.sum()),
                       "calls": int(O.IS_RUNTIME[prog.code[sel, C_OP]].sum()),
                       "wcet_cycles": int(wcet[sel].sum()),
                       "mean_cycles": float(mean[sel].sum())})
    fits = total_wcet <= budget
    code = profiles.from_key(trace.meta.get("profile", profiles.DEFAULT))
    data = {
        "arith": arith, "code_profile": code.name, "range_checks": code.range_checks, "firmware": trace.meta.get("firmware"), "clock_hz": board.clock_hz, "period_s": board.period_s,
        "budget_cycles": budget, "wcet_cycles": total_wcet, "observed": observed,
        "fits": fits, "utilization": total_wcet / budget, "margin_cycles": budget - total_wcet,
        "observed_max_utilization": observed["max"] / budget,
        "max_sample_rate_hz": (board.clock_hz / total_wcet) if total_wcet else None,
        "overruns": trace.overruns, "steps": trace.steps, "factored": trace.meta.get("factored"),
        "blocks": blocks, "ops": prog.opcode_counts(),
    }
    rate = data["max_sample_rate_hz"]
    summary = Table("budget", ["", "cycles", "µs", "of budget"], [
        ["budget (clock × period)", budget, budget / board.clock_hz * 1e6, 1.0],
        ["static worst case", total_wcet, total_wcet / board.clock_hz * 1e6, data["utilization"]],
        ["observed min", observed["min"], observed["min"] / board.clock_hz * 1e6, observed["min"] / budget],
        ["observed mean", observed["mean"], observed["mean"] / board.clock_hz * 1e6, observed["mean"] / budget],
        ["observed max", observed["max"], observed["max"] / board.clock_hz * 1e6, observed["max"] / budget],
        ["of which board overheads (worst / mean)", extra["worst"], extra["mean"], extra["worst"] / budget],
    ])
    data["overheads"] = extra
    per_block = Table("per firmware block", ["block", "ops", "runtime calls", "worst case", "mean",
                                             "share of worst case"],
                      [[b["name"], b["ops"], b["calls"], b["wcet_cycles"], b["mean_cycles"],
                        b["wcet_cycles"] / total_wcet if total_wcet else 0.0] for b in blocks])
    verdict = (f"{'FITS' if fits else 'DOES NOT FIT'}: worst case {total_wcet:,} of {budget:,} cycles "
               f"({100 * data['utilization']:.1f} %), margin {budget - total_wcet:,} cycles; "
               + (f"highest sample rate the worst case allows: {rate:,.1f} Hz "
                  f"(period {1e3 / rate:.2f} ms)" if rate else "no 68000 cost in this format"))
    title = (f"smc68k budget: firmware {trace.meta.get('firmware')}, arith {arith}, "
             f"{board.clock_hz / 1e6:g} MHz, period {board.period_s * 1e3:g} ms, code profile "
             f"{code.label}")
    assumed = f"priced as: {_ASSUMED[code.name]}"
    notes = [verdict, assumed, extra["assumed"]]
    described = trace.meta.get("arith_description")
    if described:
        data["arith_description"] = described
        notes.insert(1, f"number format: {described}")
    ws = int((trace.meta.get("board") or {}).get("wait_states", 0))
    # how the format prices wait states: its kind's (a class attribute), which the
    # registry's unit of the name also states when the run's was configured apart from it
    bus_model = getattr(run_unit(cfg, trace) or formats.get(arith), "bus_model", None)
    if ws and bus_model:
        notes.append(bus_model)
    return Report(title, data, [summary, per_block], notes)


_ASSUMED = {
    "gcc": "m68k-linux-gnu-gcc -O2 statements, variables at absolute addresses, operands in "
           "D0/D1 (FFP) or pushed (lb1sf68), no procedures, no register saves (--code gcc)",
    "pascal": "a one-pass Pascal compiler's code: globals at d16(A5), one procedure per "
              "firmware block (LINK/UNLK, MOVEM), REAL arguments pushed and popped by the "
              "caller, runtime entries saving their registers (--code pascal)",
}


def _source(path, line):
    full = path if os.path.isabs(path) else os.path.join(_ROOT, path)
    return linecache.getline(full, line).strip()


def ranges_table(prog) -> Table:
    """Every slot the program computes or keeps, with its observed range (a range-logged run)."""
    rows = []
    for kind, ranges, kinds in (("real", prog.real_range, prog.real_kind),
                                ("int", prog.int_range, prog.int_kind)):
        lines = prog.real_line if kind == "real" else prog.int_line
        for slot in range(len(kinds)):
            if kinds[slot] in ("const", "table"):
                continue
            lo, hi = ranges[slot]
            rows.append([f"{kind} {slot}", prog.slot_name(kind, slot), kinds[slot],
                         prog.where(lines[slot]), lo, hi])
    return Table("value ranges over the run", ["slot", "name", "kind", "line", "min", "max"], rows)


def asm_texts(prog, arith) -> list:
    """The 68000 lines each operation of ``prog`` is priced with in its code profile (as
    emulator.codegen compiles it) in ``arith`` (a format's name or a unit; ConfigError for
    a format without a 68000 form)."""
    unit = formats.get(arith)
    if not unit.has_68000_form:
        raise ConfigError("--asm", f"a format with a 68000 runtime (--arith {unit.name} runs "
                                   f"on the host)", unit.name)
    code = profiles.of_program(prog)
    stmts = code.statements(unit)
    layout = codegen._layout(prog)
    procs = profiles.procedures(prog) if code.structured else []
    out = [codegen.operation_lines(prog, k, stmts, code, layout, procs)
           for k in range(prog.n_ops)]
    # the step's own instructions priced on an operation (the calls, its entry and exit)
    for i, (name, k0, _k1) in enumerate(procs):
        out[k0] = [f"jsr proc_{i}   | in the step: call {name}"] + out[k0]
    if procs:
        out[0] = [f"{profiles.STEP_ENTRY}   | the step's entry"] + out[0]
        out[-1] = out[-1] + [f"{profiles.STEP_EXIT}   | the step's exit"]
    return out


def listing_report(cfg=None, trace=None, ranges=False, asm=False) -> Report:
    """Every firmware line with its operations and their cycles, like a compiler listing.

    From a fresh run of ``cfg`` or a saved ``trace``; ``ranges``: also every value's
    observed range (the run is range-logged); ``asm``: under each line, the 68000 text
    each of its operations was priced with in the run's code profile.
    """
    trace, prog, mean, mx, wcet = profile(cfg, trace, log_ranges=ranges)
    texts = asm_texts(prog, _asm_unit(cfg, trace)) if asm else None
    if ranges and prog.real_range is None:
        raise ValueError("trace: it was not range-logged; run the listing from a configuration")
    rows = []
    for k in range(prog.n_ops):
        op = prog.code[k]
        path, line = prog.lines[op[C_LINE]]
        rows.append((path, line, k, O.NAMES[int(op[C_OP])], prog.blocks[op[C_BLOCK]],
                     mean[k], int(mx[k]), int(wcet[k])))
    rows.sort(key=lambda r: (r[0], r[1], r[2]))
    out, data = [], []
    for (path, line), group in _groupby(rows):
        src = _source(path, line)
        ops = [r[3] for r in group]
        counts = {n: ops.count(n) for n in dict.fromkeys(ops)}
        out.append([f"{path}:{line}", group[0][4], " ".join(f"{n}×{c}" if c > 1 else n
                                                           for n, c in counts.items()),
                    sum(r[5] for r in group), sum(r[7] for r in group), src[:60]])
        data.append({"line": f"{path}:{line}", "block": group[0][4], "ops": counts,
                     "mean_cycles": float(sum(r[5] for r in group)),
                     "wcet_cycles": int(sum(r[7] for r in group)), "source": src})
        if texts is not None:
            data[-1]["asm"] = [{"op": r[2], "opcode": r[3], "wcet_cycles": r[7],
                                "text": texts[r[2]]} for r in group]
            for r in group:
                out += [["", "", f"  op {r[2]} {r[3]}", r[5], r[7], ""]]
                out += [["", "", "", "", "", "    " + t] for t in texts[r[2]]]
    table = Table("operations by firmware line", ["line", "block", "operations", "mean cyc",
                                                  "worst cyc", "source"], out)
    total = Table("total", ["ops", "mean cycles", "worst case"],
                  [[prog.n_ops, float(mean.sum()), int(wcet.sum())]])
    arith = trace.meta["arith"]
    tables = [table, total]
    code = profiles.from_key(trace.meta.get("profile", profiles.DEFAULT))
    out_data = {"arith": arith, "firmware": trace.meta.get("firmware"),
                "code_profile": code.name, "range_checks": code.range_checks, "lines": data}
    if ranges:
        rt = ranges_table(prog)
        tables.append(rt)
        out_data["ranges"] = [dict(zip(["slot", "name", "kind", "line", "min", "max"], r))
                              for r in rt.rows]
    return Report(f"smc68k listing: firmware {trace.meta.get('firmware')}, arith {arith}, "
                  f"code profile {code.label}", out_data, tables)


def _asm_unit(cfg, trace):
    """The unit whose 68000 texts the listing shows (ConfigError for a saved run of a
    configured unit: its texts are that unit's, which the file does not hold)."""
    unit = run_unit(cfg, trace)
    if unit is None:
        ran = trace.meta.get("arith_description", trace.meta["arith"])
        raise ConfigError("--asm", f"given with the run's options instead of --trace (the run "
                                   f"was {ran}: the file holds its clocks, not its unit)",
                          trace.meta["arith"])
    return unit


def _groupby(rows):
    groups = {}
    for r in rows:
        groups.setdefault((r[0], r[1]), []).append(r)
    return groups.items()
