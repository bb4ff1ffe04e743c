"""One sweep run (or a batch of them) on a worker: settings in, one table row out, never an
exception.

Plain Python and numpy (no Dask here): the sweep sends :func:`run_batch` to its workers,
and ``smc68k bench --sweep`` calls the same function in-process for its bare loop.
"""
from __future__ import annotations

import math
import traceback

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.ultimate_bound import run_s_bound, s_max
from smc68k.hostsim.verdict import verdict
from smc68k.tools.studies.sweep_spec import apply_settings

__all__ = ["METRICS", "STATUSES", "NO_RUN", "failed", "run_one", "run_batch", "warm_up"]

# metric columns of a row, each (name, kind); "_j1"/"_j2" are joint 1 and 2
_PER_JOINT = ("max_error_rad", "rms_error_rad", "max_abs_volts", "chattering_codes",
              "chattering_volts", "dac_saturations")
METRICS = tuple((f"{m}_j{j}", "int" if m == "dac_saturations" else "float")
                for m in _PER_JOINT for j in (1, 2)) + (
    ("steps", "int"), ("cycles_max", "int"), ("cycles_mean", "float"), ("overruns", "int"),
    ("overflows", "int"), ("exceptions", "int"), ("s_max", "float"), ("s_bound", "float"))
# "ok"; "diverged" (the plant left its bounds: the row has the figures up to then);
# "config-error" (the configuration refused the settings); "error" (anything else)
STATUSES = ("ok", "diverged", "config-error", "error")
# a run's ``verdict`` (hostsim.verdict, default thresholds): "ok", or the checks it failed
# joined by commas (e.g. "tracking,overruns"); "no run" where the row has no figures
NO_RUN = "no run"


def failed(status: str, message: str) -> dict:
    """The row of a run that gave no figures: NaN (or -1 for counts) in every metric."""
    row = {name: (math.nan if kind == "float" else -1) for name, kind in METRICS}
    return dict(row, status=status, message=message, verdict=NO_RUN)


def _chattering_volts(summary, cfg) -> list:
    """Per joint, volts per sample: the summary's own figure where it has one, else its
    codes figure at the board's volts per code."""
    if "chattering_volts" in summary:
        return list(summary["chattering_volts"])
    return [c * cfg.board.dac_volts / cfg.board.dac_mid for c in summary["chattering_codes"]]


def _metrics(summary, cfg) -> dict:
    row = {}
    per_joint = dict(summary, chattering_volts=_chattering_volts(summary, cfg))
    for m in _PER_JOINT:
        for j in (0, 1):
            row[f"{m}_j{j + 1}"] = per_joint[m][j]
    row.update(steps=summary["steps"], cycles_max=summary["cycles"]["max"],
               cycles_mean=summary["cycles"]["mean"], overruns=summary["overruns"],
               overflows=summary["overflows"], exceptions=int(sum(summary["exceptions"].values())))
    return row


def run_one(base, settings: dict) -> dict:
    """The metrics, ``status``, ``message`` and ``verdict`` of one run of ``base`` with
    ``settings``."""
    try:
        cfg, kw = apply_settings(base, settings)
        trace = simulate(cfg, **kw)
        summary = trace.summary()
        row = _metrics(summary, cfg)
        row["verdict"] = ",".join(verdict(summary)["failed"]) or "ok"
        row.update(s_max=s_max(trace), s_bound=run_s_bound(cfg))   # Theorem 4.3's, beside
        ok = trace.status == "ok"
        row.update(status="ok" if ok else "diverged", message="" if ok else trace.status)
    except ConfigError as exc:
        row = failed("config-error", str(exc))
    except Exception as exc:          # noqa: BLE001 - a failed run is a row, never a lost sweep
        where = traceback.extract_tb(exc.__traceback__)[-1]
        row = failed("error", f"{type(exc).__name__}: {exc} ({where.filename}:{where.lineno})")
    return row


def run_batch(base, runs) -> list:
    """``[(key, row)]`` for ``runs``, a list of ``(key, settings)``."""
    return [(key, run_one(base, settings)) for key, settings in runs]


def warm_up(base, variants) -> None:
    """Load (or compile) the loop of every format once, by a run of a few samples of each
    variant (settings of ``scenario.arith`` and ``delay_of``), so that no task pays for it."""
    for variant in variants:
        few = dict(variant, **{"scenario.duration_s": 3 * base.board.period_s})
        try:
            cfg, kw = apply_settings(base, few)
            simulate(cfg, **kw)
        except Exception:             # noqa: BLE001 - the runs themselves will say why, in rows
            continue
