"""``smc68k bench``: real-time factors of the closed loop per number format, and the warm CLI time.

Each format's cost per sample is also printed as a ratio to the hand-written loop of
:mod:`hostsim.reference_loop` (the same law and plant in plain numba float64): the
speed limit of the executor.

Figures, not tests: the machine is shared and noisy, so compare the ratios
printed by one run rather than bare times across runs.
"""
from __future__ import annotations

import subprocess
import sys
import time

from emulator import formats

__all__ = ["MAX_REPEATS", "realtime_factor", "reference_seconds", "warm_cli_seconds", "add_args",
           "main"]

# best of N: past a hundred or so the best time no longer improves on a shared machine
MAX_REPEATS = 1000


def realtime_factor(arith: str, duration_s: float, repeats: int) -> tuple[float, float, int]:
    """(simulated seconds per wall second, best wall time of one run, samples), JIT excluded.

    A format whose step overruns the period computes fewer samples per simulated
    second; the samples are returned so that the cost per sample can be compared too.
    """
    from hostsim.simulate import simulate
    simulate(duration_s=0.1, arith=arith)                       # compile / load the cache
    best, steps = float("inf"), 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        steps = simulate(duration_s=duration_s, arith=arith).steps
        best = min(best, time.perf_counter() - t0)
    return duration_s / best, best, steps


def reference_seconds(duration_s: float, repeats: int) -> tuple[float, int]:
    """(best wall time of one run, samples) of the hand-written loop (hostsim.reference_loop:
    the paper's law and plant in plain numba float64, no executor), JIT excluded."""
    from dataclasses import replace

    from hostsim.config import Config
    from hostsim.reference_loop import reference_run
    cfg = Config()
    reference_run(replace(cfg, scenario=replace(cfg.scenario, duration_s=0.1)))
    cfg = replace(cfg, scenario=replace(cfg.scenario, duration_s=duration_s))
    best, steps = float("inf"), 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        steps = len(reference_run(cfg).t)
        best = min(best, time.perf_counter() - t0)
    return best, steps


def warm_cli_seconds() -> float:
    """Wall time of a second ``smc68k run`` in a fresh process (the first one warms the cache)."""
    cmd = [sys.executable, "-m", "tools.cli", "run"]
    subprocess.run(cmd, check=True, capture_output=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def add_args(p):
    p.add_argument("--duration", type=float, default=40.0, metavar="S",
                   help="simulated seconds per timed run (default %(default)s)")
    p.add_argument("--repeats", type=int, default=5, help="timed runs per format, best kept")
    p.add_argument("--arith", action="append", choices=formats.names(),
                   help="formats to time (default: all available)")
    p.add_argument("--no-cli", action="store_true", help="skip the warm `smc68k run` timing")


def main(args) -> int:
    from emulator.errors import integer_within, positive
    positive("--duration", args.duration)          # the upper bound: the trace's memory (Config)
    integer_within("--repeats", args.repeats, 1, MAX_REPEATS)
    names = args.arith or list(formats.available())
    rows = {}
    for name in names:
        rows[name] = realtime_factor(name, args.duration, args.repeats)
    ref_wall, ref_steps = reference_seconds(args.duration, args.repeats)
    ref_per = ref_wall / ref_steps * 1e6
    base = rows.get("float64")
    print(f"closed loop, {args.duration:g} s simulated, best of {args.repeats} (one process, one core)")
    print(f"hand-written loop (hostsim.reference_loop, the speed limit): {ref_per:.2f} µs/sample "
          f"({ref_steps} samples, {ref_wall:.4f} s)")
    print(f"{'arith':8s} {'real-time factor':>17s} {'wall s':>9s} {'wall / float64':>15s} "
          f"{'samples':>8s} {'µs/sample':>10s} {'per sample / float64':>21s} "
          f"{'per sample / hand-written':>26s}")
    for name, (rtf, wall, steps) in rows.items():
        ratio = f"{wall / base[1]:.2f}" if base else "-"
        per = wall / steps * 1e6
        per_ratio = f"{per / (base[1] / base[2] * 1e6):.2f}" if base else "-"
        print(f"{name:8s} {rtf:17,.0f} {wall:9.4f} {ratio:>15s} {steps:8d} {per:10.2f} "
              f"{per_ratio:>21s} {per / ref_per:26.2f}")
    if not args.no_cli:
        print(f"warm `smc68k run` (second run, fresh process): {warm_cli_seconds():.2f} s")
    return 0
