"""``smc68k sweep SPEC.toml --out DIR``: every run of a study a task on Dask, results in Parquet.

The runs of the SPEC (tools.studies.sweep_spec) are cut into batches; each batch is one task
(tools.studies.sweep_run.run_batch) on a Dask cluster: a local one of ``--workers`` processes by
default, or the one at ``--scheduler``.  Each worker first runs a few samples of every
format the sweep uses (so no task loads numba's code), and the base configuration is sent
to every worker once.  Each finished batch becomes a part file in DIR
(tools.studies.sweep_table), so an interrupted sweep keeps what it finished and ``--resume``
runs only the keys not yet there.
"""
from __future__ import annotations

import json
import math
import os
import sys
import time

from smc68k.emulator.errors import ConfigError, integer_within, require
from smc68k.hostsim.config import Config
from smc68k.tools.cli.options import integer_range
from smc68k.tools.studies import sweep_table as tables
from smc68k.tools.studies.sweep_run import failed, run_batch
from smc68k.tools.studies.sweep_spec import Study, field_default, load_spec

__all__ = ["run_sweep", "batches", "add_args", "report_line", "main", "MAX_WORKERS", "MAX_BATCH"]

MAX_WORKERS = 256
MAX_BATCH = 10_000
# batches per worker when the size is not given: enough to share the work out evenly and
# to lose little to an interruption, few enough that a task's cost stays the loop's
BATCHES_PER_WORKER = 8
MAX_AUTO_BATCH = 64


def batches(todo: list, size: int) -> list:
    """``todo`` cut into lists of at most ``size`` runs, in order."""
    return [todo[i:i + size] for i in range(0, len(todo), size)]


def _variants(study, todo) -> list:
    """The distinct (format, delay format) pairs of the runs to do: what each worker warms."""
    seen = []
    for _, s in todo:
        v = {"scenario.arith": s.get("scenario.arith", field_default("scenario.arith")),
             "delay_of": s.get("delay_of")}
        if v not in seen:
            seen.append(v)
    return seen


def _same_spec(out_dir, study) -> bool:
    stored = tables.read_meta(out_dir)["spec"]
    return stored == json.loads(json.dumps(study.doc, default=str))


def _prepare_dir(out_dir, study, resume: bool) -> set:
    from smc68k.tools.cli.paths import writable_dir
    writable_dir(out_dir, "--out")
    done = tables.done_keys(out_dir)
    has_parts = tables.next_part(out_dir) > 0
    if resume:
        if has_parts or os.path.exists(os.path.join(out_dir, tables.META)):
            require(_same_spec(out_dir, study), "--resume",
                    f"the SPEC {out_dir} was made with (its {tables.META}); a changed study "
                    f"needs a new --out", out_dir)
    else:
        require(not has_parts, "--out", "a folder without sweep results (or --resume to "
                                        "finish the sweep in it)", out_dir)
    tables.write_meta(out_dir, study)
    return done


def run_sweep(spec, out_dir, *, scheduler=None, workers: int = 2, resume: bool = False,
              batch: int | None = None, progress: bool = True,
              stop_after_parts: int | None = None, base: Config | None = None) -> dict:
    """Run the study ``spec`` (a SPEC path or a :class:`~tools.studies.sweep_spec.Study`) into
    ``out_dir``.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running Dask scheduler; default: a local cluster of ``workers``
        processes on 127.0.0.1.
    resume : bool
        Run only the runs whose keys ``out_dir`` does not hold yet.
    batch : int, optional
        Runs per task (default: the runs to do over 8 tasks per worker, at most 64).
    progress : bool
        A progress bar on stderr when it is a terminal.
    stop_after_parts : int, optional
        Stop after writing this many part files (the rest stays to ``--resume``): a sweep in
        slices, and the tests' interruption.
    base : Config, optional
        The configuration the settings apply to (default ``Config()``, the paper's).

    Returns
    -------
    dict
        ``runs``, ``done_before``, ``ran``, ``parts`` (written now), ``statuses`` (of the
        runs done now), ``wall_s`` (all of it), ``tasks_s`` (from warm workers to the last
        part), ``workers``, ``batch``, ``stopped`` (runs left).
    """
    from smc68k.tools.cli.progress import progress_bar
    study = spec if isinstance(spec, Study) else load_spec(spec)
    integer_within("--workers", workers, 1, MAX_WORKERS)
    if batch is not None:
        integer_within("--batch", batch, 1, MAX_BATCH)
    if stop_after_parts is not None:
        integer_within("stop_after_parts", stop_after_parts, 1, 10**9)
    base = Config() if base is None else base
    tables.arrow()                    # the sweep extra: pyarrow for the table, Dask for the runs
    try:
        from distributed import as_completed
        from smc68k.tools.studies.sweep_cluster import WarmUp, client_for
    except ImportError as exc:
        raise ConfigError("sweep", "run with the sweep extra installed: pip install -e '.[sweep]'",
                          str(exc)) from None
    done = _prepare_dir(out_dir, study, resume)
    todo = [(k, s) for k, s in zip(study.keys, study.runs) if k not in done]
    result = {"runs": len(study.runs), "done_before": len(study.runs) - len(todo), "ran": 0,
              "parts": 0, "statuses": {}, "wall_s": 0.0, "tasks_s": 0.0, "workers": workers,
              "batch": batch, "stopped": 0}
    if not todo:
        return result
    sch = tables.schema(study)
    t0 = time.perf_counter()
    with client_for(scheduler, workers) as client:
        n_workers = max(1, len(client.scheduler_info()["workers"]))
        size = batch or min(MAX_AUTO_BATCH,
                            max(1, math.ceil(len(todo) / (BATCHES_PER_WORKER * n_workers))))
        client.register_plugin(WarmUp(base, _variants(study, todo)), name="smc68k-warm-up")
        shared = client.scatter(base, broadcast=True)
        t_tasks = time.perf_counter()         # the workers are warm from here on
        chunks = batches(todo, size)
        futures = {client.submit(run_batch, shared, chunk, pure=False): chunk for chunk in chunks}
        number = tables.next_part(out_dir)
        with progress_bar(len(todo), f"sweep {study.name}", enabled=progress) as advance:
            for future in as_completed(futures):
                chunk = futures.pop(future)
                try:
                    rows = future.result()
                except Exception as exc:      # noqa: BLE001 - a lost task is rows, not a lost sweep
                    rows = [(k, failed("error", f"task failed: {type(exc).__name__}: {exc}"))
                            for k, _ in chunk]
                tables.write_part(out_dir, number, tables.rows_table(study, sch, rows))
                number += 1
                result["parts"] += 1
                result["ran"] += len(rows)
                for _, row in rows:
                    result["statuses"][row["status"]] = result["statuses"].get(row["status"], 0) + 1
                advance(len(rows))
                if stop_after_parts is not None and result["parts"] >= stop_after_parts:
                    client.cancel(list(futures))
                    result["stopped"] = sum(len(c) for c in futures.values())
                    break
        t_last = time.perf_counter()          # the last part written (the cluster's
    t1 = time.perf_counter()                  # shutdown is not the tasks' cost)
    result.update(wall_s=t1 - t0, tasks_s=t_last - t_tasks, workers=n_workers, batch=size)
    return result


def add_args(p) -> None:
    """The options of ``smc68k sweep`` after the SPEC (shared with ``smc68k quantization``)."""
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (e.g. tcp://HOST:8786) instead of a local "
                        "cluster")
    p.add_argument("--workers", type=integer_range(1, MAX_WORKERS), default=2,
                   help=f"worker processes of the local cluster, 1 to {MAX_WORKERS} "
                        f"(default %(default)s)")
    p.add_argument("--resume", action="store_true",
                   help="run only what DIR does not hold yet (the same SPEC)")
    p.add_argument("--batch", type=integer_range(1, MAX_BATCH), metavar="N",
                   help=f"runs per task, 1 to {MAX_BATCH:,} (default: {BATCHES_PER_WORKER} tasks "
                        f"per worker, at most {MAX_AUTO_BATCH} runs each)")
    p.add_argument("--keep-going", action="store_true",
                   help="exit 0 even when settings of the SPEC were refused (config-error "
                        "rows); without it such a sweep exits 2 after writing its table")


def report_line(name, out_dir, result) -> str:
    """One line saying what a sweep did."""
    st = ", ".join(f"{k} {v}" for k, v in sorted(result["statuses"].items())) or "-"
    text = (f"sweep {name}: {result['runs']} runs, {result['done_before']} already in {out_dir}, "
            f"{result['ran']} run now ({st}) in {result['parts']} parts on {result['workers']} "
            f"workers, batch {result['batch'] or '-'}, {result['wall_s']:.1f} s")
    if result["stopped"]:
        text += f"; {result['stopped']} left (--resume)"
    return text


def main(args) -> int:
    """``smc68k sweep``."""
    from smc68k.tools.cli.paths import readable_file
    readable_file(args.spec, "SPEC")
    if args.scheduler:                  # a malformed address is told before any work
        from smc68k.tools.studies.sweep_cluster import scheduler_address
        scheduler_address(args.scheduler)
    study = load_spec(args.spec)
    try:
        result = run_sweep(study, args.out, scheduler=args.scheduler, workers=args.workers,
                           resume=args.resume, batch=args.batch)
    except KeyboardInterrupt:
        sys.stderr.write(f"smc68k sweep: interrupted; the finished runs are in {args.out} "
                         f"(--resume runs the rest)\n")
        return 130
    print(report_line(study.name, args.out, result))
    refused = result["statuses"].get("config-error", 0)
    if refused and not args.keep_going:
        # settings out of range are the SPEC's mistake: the table keeps them as rows (with
        # the configuration's message), the exit status says the study is not what was meant
        sys.stderr.write(f"smc68k sweep: {refused} of {result['ran']} runs have settings the "
                         f"configuration refuses (status config-error, the reason in each "
                         f"row's message): mend the SPEC, or give --keep-going\n")
        return 2
    return 0
