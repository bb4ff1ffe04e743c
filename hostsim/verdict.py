"""A run's verdict a script can test: did the loop control the arm, in time?

The summary (:meth:`hostsim.trace.Trace.summary`) holds the figures; :func:`verdict`
holds them against :class:`Thresholds` and says which failed.  ``smc68k run --json``
prints it, ``smc68k run --check`` makes it the exit status.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from smc68k.emulator.errors import integer_within, within

__all__ = ["Thresholds", "verdict", "CHECK_NAMES", "MAX_OVERRUNS"]

CHECK_NAMES = ("divergence", "tracking", "saturation", "overruns")
# far past the samples of any run the trace's memory allows (hostsim.config.TRACE_LIMIT_BYTES)
MAX_OVERRUNS = 2**62


@dataclass(frozen=True)
class Thresholds:
    """What a run may show and still pass.

    ``max_error_rad``: the largest |q − q_d| after the transient, per joint.  0.2 rad
    (11°) is 2.5 times the worst FFP run of the paper's experiment (0.083 rad) and well
    below the errors of a loop that lost the arm (ieee32's overrunning run: 10 rad);
    ``max_saturation_share``: the share of samples a joint's D/A may sit at code 0 or
    full scale; the paper's runs never saturate, and 5 % allows a short burst;
    ``max_overruns``: steps longer than the period; 0, since the firmware's speed
    estimate assumes one period per sample (``--speed-from-ticks`` may allow more).
    """
    max_error_rad: float = 0.2
    max_saturation_share: float = 0.05
    max_overruns: int = 0

    def __post_init__(self):
        within("max_error_rad", self.max_error_rad, 0.0, 2 * math.pi, "rad")
        within("max_saturation_share", self.max_saturation_share, 0.0, 1.0)
        integer_within("max_overruns", self.max_overruns, 0, MAX_OVERRUNS)


def verdict(summary: dict, thresholds: Thresholds | None = None) -> dict:
    """``{"ok": bool, "failed": [names], "checks": {name: {"ok", "value", "limit"}}}``.

    ``summary`` is the dict of :meth:`hostsim.trace.Trace.summary`; the check names
    are ``CHECK_NAMES``: divergence (status not "ok"), tracking (max error after the
    transient, the larger joint; NaN counts as lost), saturation (the larger joint's
    share of saturated D/A writes), overruns.
    """
    th = thresholds or Thresholds()
    steps = max(int(summary["steps"]), 1)
    error = max(summary["max_error_rad"])
    share = max(summary["dac_saturations"]) / steps
    checks = {
        "divergence": {"ok": summary["status"] == "ok", "value": summary["status"],
                       "limit": "ok"},
        "tracking": {"ok": error <= th.max_error_rad, "value": error,
                     "limit": th.max_error_rad},
        "saturation": {"ok": share <= th.max_saturation_share, "value": share,
                       "limit": th.max_saturation_share},
        "overruns": {"ok": summary["overruns"] <= th.max_overruns, "value": summary["overruns"],
                     "limit": th.max_overruns},
    }
    failed = [name for name in CHECK_NAMES if not checks[name]["ok"]]
    return {"ok": not failed, "failed": failed, "checks": checks}
