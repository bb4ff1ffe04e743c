"""``smc68k bench --sweep``: runs per second of a sweep on 1 and on 2 worker processes, and
its cost per task against the same runs done in-process (the bare loop), in one run.

The runs: the paper's 4-s experiment in FFP with payloads drawn from [0, 2] kg (a seeded
sample, each run distinct).  Timed from warm workers (each has loaded the loop) to the
last part file written, so the ratios are what a long sweep pays per run; the bare loop is
:func:`tools.studies.sweep_run.run_batch` over the same runs in this process, after a warm-up.
"""
from __future__ import annotations

import tempfile
import time

from smc68k.tools.cli.options import integer_range

__all__ = ["study", "bare_seconds", "sweep_seconds", "add_args", "main", "MAX_RUNS"]

MAX_RUNS = 100_000


def study(n_runs: int, arith: str = "ffp"):
    """The benchmark's study: ``n_runs`` payloads drawn from [0, 2] kg."""
    from smc68k.tools.studies.sweep_spec import parse_spec
    return parse_spec({"sweep": {"name": "bench"},
                       "base": {"scenario": {"arith": arith}},
                       "sample": [{"n": n_runs, "seed": 1,
                                   "scenario": {"payload_kg": {"uniform": [0.0, 2.0]}}}]})


def bare_seconds(s) -> float:
    """Wall time of the study's runs in this process, one after the other (warm)."""
    from smc68k.hostsim.config import Config
    from smc68k.tools.studies.sweep_run import run_batch, warm_up
    base = Config()
    warm_up(base, [{"scenario.arith": s.runs[0]["scenario.arith"], "delay_of": None}])
    t0 = time.perf_counter()
    run_batch(base, list(zip(s.keys, s.runs)))
    return time.perf_counter() - t0


def sweep_seconds(s, workers: int, batch=None) -> tuple[float, int]:
    """(wall time of the tasks on ``workers`` warm processes, runs per task)."""
    from smc68k.tools.studies.sweep import run_sweep
    with tempfile.TemporaryDirectory() as out:
        r = run_sweep(s, out, workers=workers, batch=batch, progress=False)
    return r["tasks_s"], r["batch"]


def add_args(p) -> None:
    p.add_argument("--sweep", action="store_true",
                   help="instead: a sweep's runs per second on 1 and 2 workers, and its "
                        "overhead against the bare loop")
    p.add_argument("--sweep-runs", type=integer_range(1, MAX_RUNS), default=600, metavar="N",
                   help=f"runs of the --sweep benchmark, 1 to {MAX_RUNS:,} (default %(default)s)")


def main(args) -> int:
    s = study(args.sweep_runs)
    bare = bare_seconds(s)
    one, batch = sweep_seconds(s, 1)
    two, _ = sweep_seconds(s, 2)
    n = len(s.runs)
    print(f"sweep benchmark: {n} runs of the paper's 4-s experiment in ffp, {batch} runs per "
          f"task (timed from warm workers to the last part file)")
    print(f"{'':28s} {'wall s':>8s} {'runs/s':>8s}")
    for name, t in (("bare loop (in-process)", bare), ("sweep, 1 worker", one),
                    ("sweep, 2 workers", two)):
        print(f"{name:28s} {t:8.3f} {n / t:8.1f}")
    print(f"2 workers / 1 worker (runs per second): {one / two:.2f}x  (target >= 1.7)")
    print(f"overhead per task, 1 worker against the bare loop: {100 * (one / bare - 1):+.1f} %"
          f"  (target <= 10 %)")
    return 0
