"""``smc68k bench``: real-time factors of the closed loop per number format, and the warm CLI time.

Each format's cost per sample is also printed as a ratio to the hand-written loop of
:mod:`hostsim.reference_loop` (the same law and plant in plain numba float64): the
speed limit of the executor, and the firmware step alone (:mod:`tools.bench.bench_steps`, no plant)
as a ratio to the hand-written law on the same port readings.  Then what a study's short
runs cost: the paper's 4-s experiment and a 1-sample run per format, warm, in the same
process, against the hand-written loop's 4-s run (a run's set-up is kept per process:
:func:`hostsim.simulate.prepare`).

Figures, not tests: the machine is shared and noisy, so compare the ratios
printed by one run rather than bare times across runs.
"""
from __future__ import annotations

import subprocess
import sys
import time

from smc68k.emulator import formats
from smc68k.tools.cli.options import integer_range

__all__ = ["MAX_REPEATS", "SHORT_RUN_S", "SHORT_REPEATS", "realtime_factor", "best_times", "warm_cli_seconds",
           "add_args", "main"]

# best of N: past a hundred or so the best time no longer improves on a shared machine
MAX_REPEATS = 1000
#: The short runs timed beside the long one: the paper's experiment, and one sample.
SHORT_RUN_S = 4.0
#: The fewest timed runs of each short run (a millisecond or less: a few would give the
#: machine's noise, not the run's cost).
SHORT_REPEATS = 100


def _config(duration_s: float, arith: str | None = None):
    """The paper's experiment lasting ``duration_s`` (in ``arith``, default the default)."""
    from smc68k.hostsim.simulate import configure
    return configure(duration_s=duration_s, **({"arith": arith} if arith else {}))


def _simulate_job(arith: str, duration_s: float):
    """A callable running the closed loop of ``arith`` once and returning its samples (the
    configuration built once, as a study builds it before it runs it)."""
    from smc68k.hostsim.simulate import simulate
    cfg = _config(duration_s, arith)
    simulate(cfg)                                # compile / load the cache, set the run up
    return lambda: simulate(cfg).steps


def _one_sample_s(period_s: float) -> float:
    """A duration that takes one sample."""
    return period_s / 2


def _reference_jobs(duration_s: float):
    """Callables running the hand-written loop, and its law alone on that loop's port
    readings (so the difference is the plant, the ports and the loop), returning samples;
    and those readings (counts, ticks)."""
    from smc68k.hostsim.reference_loop import reference_codes, reference_run
    cfg = _config(duration_s)
    run = reference_run(cfg)                                    # compile / load the cache
    reference_codes(cfg.firmware, cfg.board, run.counts, run.ticks)
    return (lambda: len(reference_run(cfg).t),
            lambda: len(reference_codes(cfg.firmware, cfg.board, run.counts, run.ticks)[0]),
            (run.counts, run.ticks))


def best_times(jobs: dict, repeats: int) -> dict:
    """name -> (best wall time, samples) of each callable in ``jobs``, run in turn ``repeats``
    times (interleaved, so a change of the machine's load hits every job alike)."""
    best = {name: (float("inf"), 0) for name in jobs}
    for _ in range(repeats):
        for name, job in jobs.items():
            t0 = time.perf_counter()
            steps = job()
            wall = time.perf_counter() - t0
            if wall < best[name][0]:
                best[name] = (wall, steps)
    return best


def realtime_factor(arith: str, duration_s: float, repeats: int) -> tuple[float, float, int]:
    """(simulated seconds per wall second, best wall time of one run, samples), JIT excluded.

    A format whose step overruns the period computes fewer samples per simulated
    second; the samples are returned so that the cost per sample can be compared too.
    """
    wall, steps = best_times({arith: _simulate_job(arith, duration_s)}, repeats)[arith]
    return duration_s / wall, wall, steps


def warm_cli_seconds() -> float:
    """Wall time of a second ``smc68k run`` in a fresh process (the first one warms the cache)."""
    cmd = [sys.executable, "-m", "smc68k", "run"]
    subprocess.run(cmd, check=True, capture_output=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def add_args(p):
    p.add_argument("--duration", type=float, default=40.0, metavar="S",
                   help="simulated seconds per timed run (default %(default)s)")
    p.add_argument("--repeats", type=integer_range(1, MAX_REPEATS), default=5,
                   help=f"timed runs per format, best kept, 1 to {MAX_REPEATS:,} (default "
                        f"%(default)s)")
    p.add_argument("--arith", action="append", choices=formats.names(),
                   help="formats to time (default: all available)")
    p.add_argument("--no-cli", action="store_true", help="skip the warm `smc68k run` timing")
    from smc68k.tools.bench import bench_sweep
    bench_sweep.add_args(p)


def main(args) -> int:
    from smc68k.emulator.errors import positive
    if args.sweep:
        from smc68k.tools.bench import bench_sweep
        return bench_sweep.main(args)
    positive("--duration", args.duration)          # the upper bound: the trace's memory (Config)
    from smc68k.tools.bench.bench_steps import step_job
    names = args.arith or list(formats.available())
    jobs = {name: _simulate_job(name, args.duration) for name in names}
    jobs["hand-written"], jobs["hand-written law"], readings = _reference_jobs(args.duration)
    jobs.update({f"step {name}": step_job(name, *readings) for name in names})
    one = _one_sample_s(_config(SHORT_RUN_S).board.period_s)
    short_jobs = {"short hand-written": _reference_jobs(SHORT_RUN_S)[0]}
    for name in names:
        short_jobs[f"short {name}"] = _simulate_job(name, SHORT_RUN_S)
        short_jobs[f"one {name}"] = _simulate_job(name, one)
    times = best_times(jobs, args.repeats)
    short_repeats = max(args.repeats, SHORT_REPEATS)
    times.update(best_times(short_jobs, short_repeats))
    ref_wall, ref_steps = times.pop("hand-written")
    law_wall, _ = times.pop("hand-written law")
    ref_per, law_per = ref_wall / ref_steps * 1e6, law_wall / ref_steps * 1e6
    step_per = {name: times.pop(f"step {name}")[0] / ref_steps * 1e6 for name in names}
    short_ref, short_steps = times.pop("short hand-written")
    short = {name: (times.pop(f"short {name}"), times.pop(f"one {name}")) for name in names}
    base = times.get(formats.REFERENCE)
    print(f"closed loop, {args.duration:g} s simulated, best of {args.repeats} interleaved "
          f"(one process, one core)")
    print(f"hand-written loop (hostsim.reference_loop, the speed limit): {ref_per:.2f} µs/sample; "
          f"its law alone {law_per:.2f} µs/sample ({ref_steps} samples)")
    print(f"{'arith':8s} {'real-time factor':>17s} {'wall s':>9s} {'wall / float64':>15s} "
          f"{'samples':>8s} {'µs/sample':>10s} {'per sample / float64':>21s} "
          f"{'per sample / hand-written':>26s} {'step µs':>8s} {'step / hand-written law':>24s}")
    for name, (wall, steps) in times.items():
        ratio = f"{wall / base[0]:.2f}" if base else "-"
        per = wall / steps * 1e6
        per_ratio = f"{per / (base[0] / base[1] * 1e6):.2f}" if base else "-"
        print(f"{name:8s} {args.duration / wall:17,.0f} {wall:9.4f} {ratio:>15s} {steps:8d} "
              f"{per:10.2f} {per_ratio:>21s} {per / ref_per:26.2f} {step_per[name]:8.2f} "
              f"{step_per[name] / law_per:24.1f}")
    print("step: the firmware step alone (tools.bench.bench_steps) on the hand-written loop's port "
          "readings, against the hand-written law on the same readings")
    print(f"short runs, warm, in this process (the configuration built once, then simulate; "
          f"best of {short_repeats} interleaved): the hand-written loop's {SHORT_RUN_S:g}-s run "
          f"{short_ref * 1e3:.3f} ms ({short_steps} samples)")
    print(f"{'arith':8s} {f'{SHORT_RUN_S:g}-s run ms':>11s} {'/ hand-written':>15s} "
          f"{'1-sample run ms':>16s} {'/ hand-written':>15s}")
    for name, ((wall4, _), (wall1, _)) in short.items():
        print(f"{name:8s} {wall4 * 1e3:11.3f} {wall4 / short_ref:15.2f} {wall1 * 1e3:16.3f} "
              f"{wall1 / short_ref:15.2f}")
    print(f"/ hand-written: against the hand-written loop's {SHORT_RUN_S:g}-s run")
    if not args.no_cli:
        print(f"warm `smc68k run` (second run, fresh process): {warm_cli_seconds():.2f} s")
    return 0
