"""The sweep's results on disk: Parquet part files in one folder, read back as one table.

``DIR/part-0000.parquet``, ``part-0001.parquet``, ...: one per finished batch, each
written to a temporary name and renamed, so a folder never holds half a part; an
interrupted sweep keeps every part it finished.  ``DIR/sweep.json`` holds the SPEC the
folder was made with (``--resume`` checks it) and the factors' scales (for the report).
"""
from __future__ import annotations

import glob
import json
import os

from smc68k.emulator.errors import ConfigError
from smc68k.tools.studies.sweep_run import METRICS

__all__ = ["arrow", "schema", "rows_table", "write_part", "read_table", "done_keys", "next_part",
           "write_meta", "read_meta", "META", "PART_GLOB"]

META = "sweep.json"
PART_GLOB = "part-*.parquet"


def arrow():
    """``(pyarrow, pyarrow.parquet)``, or a ConfigError naming the extra that brings them."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:
        raise ConfigError("sweep", "run with the sweep extra installed: pip install -e "
                                   "'.[sweep]'", str(exc)) from None
    return pa, pq


def _column_type(values):
    pa, _ = arrow()
    seen = [v for v in values if v is not None]
    if seen and all(isinstance(v, bool) for v in seen):
        return pa.bool_()
    if seen and all(isinstance(v, int) and not isinstance(v, bool) for v in seen):
        return pa.int64()
    if seen and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in seen):
        return pa.float64()
    if all(isinstance(v, str) for v in seen):
        return pa.string()
    return None                       # lists and mixed values: stored as JSON text


def schema(study):
    """The table's columns: the factors (types from every run's values), ``key``, the
    metrics, ``status``, ``message`` and ``verdict``."""
    pa, _ = arrow()
    cols = [pa.field("key", pa.string())]
    for c in study.columns:
        t = _column_type([study.values(s)[c] for s in study.runs])
        cols.append(pa.field(c, t if t is not None else pa.string(),
                             metadata={"json": "1"} if t is None else None))
    kinds = {"int": pa.int64(), "float": pa.float64()}
    cols += [pa.field(name, kinds[kind]) for name, kind in METRICS]
    cols += [pa.field("status", pa.string()), pa.field("message", pa.string()),
             pa.field("verdict", pa.string())]
    return pa.schema(cols)


def rows_table(study, sch, results):
    """A table of ``results`` (``[(key, metrics row)]``) with each run's factor values."""
    pa, _ = arrow()
    settings = dict(zip(study.keys, study.runs))
    rows = []
    for key, metrics in results:
        row = {"key": key}
        for c, v in study.values(settings[key]).items():
            as_json = sch.field(c).metadata is not None
            row[c] = json.dumps(v) if as_json and v is not None else v
        row.update(metrics)
        rows.append(row)
    return pa.Table.from_pylist(rows, schema=sch)


def next_part(out_dir) -> int:
    """The number of the next part file in ``out_dir``."""
    taken = [int(os.path.basename(p)[5:9]) for p in glob.glob(os.path.join(out_dir, PART_GLOB))]
    return max(taken, default=-1) + 1


def write_part(out_dir, number: int, table) -> str:
    """Write ``table`` as part ``number``, atomically (a temporary name, then a rename)."""
    _, pq = arrow()
    path = os.path.join(out_dir, f"part-{number:04d}.parquet")
    tmp = path + ".tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path


def read_table(out_dir):
    """Every part in ``out_dir`` as one table, its rows sorted by key (so the same SPEC gives
    the same table however its runs were split into parts)."""
    pa, pq = arrow()
    parts = sorted(glob.glob(os.path.join(out_dir, PART_GLOB)))
    if not parts:
        raise ConfigError("DIR", "a folder written by smc68k sweep (part-*.parquet)", out_dir)
    table = pa.concat_tables([pq.read_table(p) for p in parts])
    return table.sort_by("key")


def done_keys(out_dir) -> set:
    """The keys of the runs the parts in ``out_dir`` hold."""
    _, pq = arrow()
    keys = set()
    for p in glob.glob(os.path.join(out_dir, PART_GLOB)):
        keys.update(pq.read_table(p, columns=["key"]).column("key").to_pylist())
    return keys


def write_meta(out_dir, study) -> None:
    path = os.path.join(out_dir, META)
    with open(path + ".tmp", "w") as f:
        json.dump({"name": study.name, "spec": study.doc, "scales": study.scales,
                   "columns": list(study.columns), "runs": len(study.runs)}, f, indent=1,
                  default=str)          # TOML dates as text
    os.replace(path + ".tmp", path)


def read_meta(out_dir) -> dict:
    try:
        with open(os.path.join(out_dir, META)) as f:
            return json.load(f)
    except (OSError, ValueError):
        raise ConfigError("DIR", f"a folder written by smc68k sweep (with {META})",
                          out_dir) from None
