"""``smc68k bench --sweep``: what a study's runs cost, in one run of the benchmark.

- Per number format, runs per second of the paper's 4-s experiment done in-process, one
  after the other (the bare loop: what one worker can do at best), with payloads drawn
  from [0, 2] kg (a seeded sample, each run distinct; ``--sweep-format-runs`` of them);
- the sweep of ``--sweep-runs`` such runs in FFP on 1 and on 2 worker processes, timed from
  warm workers (each has loaded the loop) to the last part file written, so the ratios are
  what a long sweep pays per run: 2 workers against 1, and 1 worker's cost per task
  against the bare loop (:func:`tools.studies.sweep_run.run_batch` over the same runs in
  this process, after a warm-up);
- with ``--sweep-preset``, the wall time of the quantization preset (``smc68k
  quantization``'s sweep, every run) on 2 workers.
"""
from __future__ import annotations

import tempfile
import time
import tomllib
from importlib import resources

from smc68k.tools.cli.options import integer_range

__all__ = ["study", "bare_seconds", "sweep_seconds", "preset_seconds", "add_args", "main",
           "MAX_RUNS", "SPEEDUP_TARGET", "OVERHEAD_TARGET"]

MAX_RUNS = 100_000
SPEEDUP_TARGET = 1.8      # 2 workers against 1, runs per second
OVERHEAD_TARGET = 0.05    # 1 worker's wall time over the bare loop's, less 1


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


def preset_seconds(workers: int = 2) -> tuple[float, int]:
    """(wall time, runs) of the quantization preset's sweep on ``workers`` processes."""
    from smc68k.tools.studies.sweep import run_sweep
    from smc68k.tools.studies.sweep_report import PRESET
    from smc68k.tools.studies.sweep_spec import parse_spec
    doc = tomllib.loads(resources.files("smc68k.tools.studies").joinpath(PRESET).read_text())
    spec = parse_spec(doc)
    with tempfile.TemporaryDirectory() as out:
        r = run_sweep(spec, out, workers=workers, progress=False)
    return r["wall_s"], len(spec.runs)


def add_args(p) -> None:
    p.add_argument("--sweep", action="store_true",
                   help="instead: a sweep's runs per second on 1 and 2 workers, and its "
                        "overhead against the bare loop")
    p.add_argument("--sweep-runs", type=integer_range(1, MAX_RUNS), default=600, metavar="N",
                   help=f"runs of the --sweep benchmark, 1 to {MAX_RUNS:,} (default %(default)s)")
    p.add_argument("--sweep-format-runs", type=integer_range(1, MAX_RUNS), default=40,
                   metavar="N", help="in-process runs per number format (default %(default)s)")
    p.add_argument("--sweep-preset", action="store_true",
                   help="also time the quantization preset's sweep on 2 workers (minutes)")


def main(args) -> int:
    from smc68k.emulator import formats
    print(f"runs per second of the paper's 4-s experiment, in-process ({args.sweep_format_runs} "
          f"runs each, warm)")
    print(f"{'format':12s} {'runs/s':>8s}")
    for name in formats.names():
        per = study(args.sweep_format_runs, name)
        print(f"{name:12s} {len(per.runs) / bare_seconds(per):8.1f}")
    s = study(args.sweep_runs)
    bare = bare_seconds(s)
    one, batch = sweep_seconds(s, 1)
    two, _ = sweep_seconds(s, 2)
    n = len(s.runs)
    print(f"\nsweep benchmark: {n} runs of the paper's 4-s experiment in ffp, {batch} runs per "
          f"task (timed from warm workers to the last part file)")
    print(f"{'':28s} {'wall s':>8s} {'runs/s':>8s}")
    for name, t in (("bare loop (in-process)", bare), ("sweep, 1 worker", one),
                    ("sweep, 2 workers", two)):
        print(f"{name:28s} {t:8.3f} {n / t:8.1f}")
    print(f"2 workers / 1 worker (runs per second): {one / two:.2f}x  "
          f"(target >= {SPEEDUP_TARGET})")
    print(f"overhead per task, 1 worker against the bare loop: {100 * (one / bare - 1):+.1f} %"
          f"  (target <= {100 * OVERHEAD_TARGET:g} %)")
    if args.sweep_preset:
        wall, runs = preset_seconds()
        print(f"\nthe quantization preset: {runs} runs on 2 workers in {wall:.1f} s (from the "
              f"cluster's start)")
    return 0
