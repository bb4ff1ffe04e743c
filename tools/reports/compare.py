"""``smc68k compare``: the same experiment in every number format, side by side.

The first table runs each format with its own computation delay (float64: none),
so it mixes what the arithmetic does with what the delay does; the second runs
every format with one common delay (by default FFP's: the FFP program on the
same port readings, in lockstep, times each D/A write), so the tracking there
differs by the arithmetic alone.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.evaluate import run_steps
from smc68k.hostsim.config import DEFAULT_ARITH
from smc68k.hostsim.simulate import simulate
from smc68k.tools.reports.budget import budget_report, profile
from smc68k.tools.reports.report import Report, Table

__all__ = ["available_formats", "compare_report", "common_delay_table"]


def available_formats():
    return list(formats.available())


def compare_report(cfg, names=None, common_delay=DEFAULT_ARITH) -> Report:
    """Every format of ``names`` (default: every available one) beside the reference
    (emulator.formats.REFERENCE), and with ``common_delay``'s computation delay."""
    names = names or available_formats()
    if formats.REFERENCE not in names:
        names = [formats.REFERENCE] + list(names)
    results = {}
    for name in names:
        c = replace(cfg, scenario=replace(cfg.scenario, arith=name))
        prof = profile(c)
        results[name] = (prof[0], budget_report(c, prof).data)
    ref = results[formats.REFERENCE][0]
    rows, data = [], []
    for name, (trace, b) in results.items():
        s = trace.summary()
        n = min(trace.steps, ref.steps)
        same_ticks = np.array_equal(trace.ticks[:n], ref.ticks[:n])
        dcode = (int(np.max(np.abs(trace.codes[:n] - ref.codes[:n]))) if same_ticks and n else None)
        open_loop = _open_loop_dcode(trace.program, name, ref)
        entry = {"arith": name, "status": trace.status, "max_error_rad": s["max_error_rad"],
                 "rms_error_rad": s["rms_error_rad"], "max_abs_dcode_vs_float64": dcode,
                 "max_abs_dcode_same_readings": open_loop, "overflows": s["overflows"],
                 "cycles": s["cycles"], "wcet_cycles": b["wcet_cycles"], "fits": b["fits"],
                 "utilization": b["utilization"], "max_sample_rate_hz": b["max_sample_rate_hz"],
                 "overruns": trace.overruns}
        data.append(entry)
        rate = b["max_sample_rate_hz"]
        rows.append([name, s["max_error_rad"][0], s["max_error_rad"][1], s["rms_error_rad"][0],
                     s["rms_error_rad"][1], "-" if dcode is None else dcode, open_loop,
                     s["overflows"],
                     s["cycles"]["min"], s["cycles"]["mean"], s["cycles"]["max"], b["wcet_cycles"],
                     "yes" if b["fits"] else "NO", "∞" if rate is None else rate, trace.overruns])
    table = Table("per number format", [
        "arith", "max|e| j1", "max|e| j2", "rms j1", "rms j2", "max|Δcode| vs f64",
        "same readings", "overflows",
        "cyc min", "mean", "max", "worst case", "fits", "max rate Hz", "overruns"], rows)
    tables = [table]
    if common_delay is not None:
        tables.append(common_delay_table(cfg, list(results), common_delay, data))
    sc, board = cfg.scenario, cfg.board
    title = (f"smc68k compare: payload {sc.payload_kg:g} kg, {board.clock_hz / 1e6:g} MHz, "
             f"period {board.period_s * 1e3:g} ms, errors in rad after {sc.transient_s:g} s")
    notes = ["max|Δcode| compares each sample's D/A codes with the float64 run's; '-' where the "
             "runs sample at different ticks (overruns).  'same readings': the format's program "
             "run open loop on the float64 run's port readings, its codes against float64's "
             "(the arithmetic alone)."]
    if common_delay is not None:
        notes.append(f"'with {common_delay}'s delay': every format's D/A codes written after "
                     f"{common_delay}'s computation time on the same readings (its program run "
                     f"in lockstep): the arithmetic apart from the delay.")
    return Report(title, {"formats": data, "common_delay": common_delay}, tables, notes)


def _open_loop_dcode(program, name, ref) -> int:
    """Max |Δ D/A code| of ``program`` in format ``name`` on ``ref``'s port readings."""
    readings = {"encoder1": ref.counts[:, 0], "encoder2": ref.counts[:, 1], "tick": ref.ticks}
    out, _ = run_steps(program, name, {k: v for k, v in readings.items() if k in program.inputs})
    codes = np.stack([out["dac1"], out["dac2"]], axis=1)
    return int(np.max(np.abs(codes - ref.codes))) if len(codes) else 0


def common_delay_table(cfg, names, common: str, data: list) -> Table:
    """Tracking of every format with ``common``'s computation delay (adds it to ``data``)."""

    rows = []
    for name, entry in zip(names, data):
        c = replace(cfg, scenario=replace(cfg.scenario, arith=name))
        s = simulate(c, delay_of=common).summary()
        entry[f"with_{common}_delay"] = {"max_error_rad": s["max_error_rad"],
                                         "rms_error_rad": s["rms_error_rad"]}
        rows.append([name, s["max_error_rad"][0], s["max_error_rad"][1], s["rms_error_rad"][0],
                     s["rms_error_rad"][1]])
    return Table(f"with {common}'s delay (the same computation time for every format)",
                 ["arith", "max|e| j1", "max|e| j2", "rms j1", "rms j2"], rows)
