"""``smc68k budget --sensitivity``: how the step's worst case and mean move with the
assumptions it is priced under.

One row per (number format, firmware shape, code profile, board): the static worst case
(:func:`tools.reports.budget.budget_report`, the board overheads included) and the observed mean
and largest step of a run of the configuration, whether the worst case fits the period, the highest
sample rate the worst case allows at the configuration's clock (clock / worst case) and
the lowest clock at which it still fits the period (worst case / period: below it the
step stops fitting).

The variants (:data:`SHAPES`, :data:`CODES`, :data:`BOARDS`): the firmware as written
and factored with the trajectory in ROM (``--factored --trajectory-table``, the only
shape whose step indexes a table, so the only one where Pascal's range checks cost
anything); the ``gcc`` and ``pascal`` code profiles (pascal with range checks on, and
off where they matter); 0 and 1 bus wait states; no overheads and the timer interrupt
with the paper's data logging (6 values per sample).  A format's rows run the base
configuration's unit when it is of that format (a configured fixed-point unit, e.g.
``--word-bits 16 --rounding floor``), else the format as registered.
"""
from __future__ import annotations

from dataclasses import replace

from smc68k.emulator import formats
from smc68k.emulator.overheads import LOG_PROBES
from smc68k.hostsim.config import Config
from smc68k.tools.reports.budget import budget_report
from smc68k.tools.reports.report import Report, Table

__all__ = ["arith_names", "available_ariths", "SHAPES", "CODES", "BOARDS", "variants", "measure",
           "report"]

SHAPES = {"as written": {"factored": False, "trajectory_table": False},
          "factored + ROM trajectory": {"factored": True, "trajectory_table": True}}
# (label, code, range checks, the shapes it is run for)
CODES = (("gcc", "gcc", False, tuple(SHAPES)),
         ("pascal", "pascal", True, ("as written",)),
         ("pascal, checks on", "pascal", True, ("factored + ROM trajectory",)),
         ("pascal, checks off", "pascal", False, ("factored + ROM trajectory",)))
# (label, wait states, interrupt, logged values)
BOARDS = (("none", 0, False, 0), ("1 wait state", 1, False, 0),
          (f"interrupt + logging {len(LOG_PROBES)}", 0, True, len(LOG_PROBES)),
          (f"1 wait state, interrupt + logging {len(LOG_PROBES)}", 1, True, len(LOG_PROBES)))


def arith_names() -> tuple:
    """The formats the table prices: every registered format that costs 68000 time
    (``timed``), each followed by its variants (``NumberFormat.variants``)."""
    out = []
    for name in formats.names():
        unit = formats.get(name)
        if unit.timed:
            out += [name, *unit.variants()]
    return tuple(out)


def available_ariths() -> tuple:
    """``(here, left out)``: the names of :func:`arith_names` whose format's cost tables load
    here (emulator.formats.available), and the others."""
    here = formats.available()
    names = arith_names()
    ok = tuple(a for a in names if a in here or formats.variant_names().get(a) in here)
    return ok, tuple(a for a in names if a not in ok)


def variants(ariths=None, shapes=tuple(SHAPES), codes=None, boards=None) -> list:
    """``[(arith, shape, code label, code, range checks, board label, ws, irq, log)]``
    (``ariths``: the formats' names; default :func:`arith_names`)."""
    ariths = arith_names() if ariths is None else ariths
    codes = [c for c in CODES if codes is None or c[0] in codes]
    boards = [b for b in BOARDS if boards is None or b[0] in boards]
    return [(a, s, cl, c, rc, *b) for a in ariths for s in shapes
            for cl, c, rc, for_shapes in codes if s in for_shapes for b in boards]


def _config(base, arith, shape, code, checks, ws, irq, log):
    return replace(base, firmware=replace(base.firmware, **SHAPES[shape]),
                   scenario=replace(base.scenario, arith=_unit_of(base, arith), code=code,
                                    range_checks=checks),
                   board=replace(base.board, wait_states=ws, interrupt=irq, logging=log))


def _unit_of(base, arith):
    """The unit a row of ``arith`` runs: ``base``'s own when it is of that format (a
    configured one, e.g. ``--rounding floor``, prices the fixed-point rows), or that unit's
    variant of the name (``fixed16``), else the format or variant of the name."""
    own = formats.get(base.scenario.arith)
    if own.name == arith:
        return base.scenario.arith
    if arith in own.variants():
        return own.variants()[arith]
    return formats.get(arith) if arith in formats.variant_names() else arith


def measure(base=None, rows=None, advance=None) -> list[dict]:
    """One dict per variant of ``rows`` (default: :func:`variants`), each from a run of
    ``base`` (hostsim.config.Config; default the paper's experiment) changed to it;
    ``advance()`` after each run."""

    base = Config() if base is None else base
    out = []
    for arith, shape, code_label, code, checks, board_label, ws, irq, log in (
            variants() if rows is None else rows):
        cfg = _config(base, arith, shape, code, checks, ws, irq, log)
        d = budget_report(cfg).data
        wcet, clock, period = d["wcet_cycles"], d["clock_hz"], d["period_s"]
        out.append({"arith": arith, "label": formats.get(cfg.scenario.arith).label,
                    "firmware": shape, "code": code_label,
                    "code_profile": code, "range_checks": checks, "board": board_label,
                    "wait_states": ws, "interrupt": irq, "logging": log,
                    "wcet_cycles": wcet, "utilization": d["utilization"],
                    "observed_mean": d["observed"]["mean"], "observed_max": d["observed"]["max"],
                    "fits": d["fits"], "max_sample_rate_hz": clock / wcet,
                    "min_clock_hz": wcet / period, "clock_hz": clock, "period_s": period,
                    "assumed": d["overheads"]["assumed"],
                    "arith_description": d.get("arith_description")})
        if advance is not None:
            advance()
    return out


def report(rows: list[dict]) -> Report:
    """The table of :func:`measure`'s rows."""
    clock = rows[0]["clock_hz"] if rows else 8e6
    period = rows[0]["period_s"] if rows else 0.015
    cols = ["runtime", "firmware", "code", "board overheads", "worst case", "of period",
            "observed mean / max", "fits", "rate (Hz)", "fits from (MHz)"]
    table = Table(f"worst case and mean per assumption ({clock / 1e6:g} MHz, "
                  f"{period * 1e3:g} ms)", cols,
                  [[r.get("label", r["arith"]), r["firmware"], r["code"], r["board"],
                    r["wcet_cycles"], f"{100 * r['utilization']:.1f} %",
                    f"{round(r['observed_mean']):,} / {r['observed_max']:,}",
                    "yes" if r["fits"] else "no", round(r["max_sample_rate_hz"], 1),
                    round(r["min_clock_hz"] / 1e6, 2)] for r in rows])
    notes = [f"worst case: the static worst case of the step with the board overheads "
             f"(smc68k budget); observed: the steps of a run of the experiment; rate: the clock over "
             f"the worst case (the highest sample rate with no clock change); fits from: the "
             f"worst case over the period (the slowest clock at which it fits "
             f"{period * 1e3:g} ms, the memory's wait states the same).",
             f"interrupt: the EPROM's timer handler (emulator.handler): exception entry "
             f"44(5/3), MOVEM.L of the registers the step uses, the port reads, the first "
             f"sample's latches, JSR/RTS, the D/A stores, RTE, and the worst wait for the "
             f"idle loop's BRA.S; logging: {len(LOG_PROBES)} values ({', '.join(LOG_PROBES)}) to a RAM ring "
             f"buffer per sample (emulator.overheads).",
             "FFP: exact per run; its worst case with wait states is each routine's worst "
             "path chosen and priced with its own bus cycles at those wait states (attained "
             "for cmp, neg, abs, f2i; for the others the models' bound, as at 0 wait "
             "states); ieee32: exact per run (lb1sf68's code replayed), worst case the "
             "largest the calibration's search found, with wait states plus the largest "
             "routine bus count measured; fixed point: exact per statement (the native code: the "
             "slowest path of each statement, every multiplier bit and DIVU.W at its worst)."]
    described = {r.get("label", r["arith"]): r["arith_description"] for r in rows
                 if r.get("arith_description")}
    if described:
        notes.append("number formats: " + "; ".join(f"{k}: {v}" for k, v in described.items()))
    return Report("smc68k budget --sensitivity", {"rows": rows}, [table], notes)
