"""The SPEC of ``smc68k sweep``: a study over fields of :class:`hostsim.config.Config`, read from TOML.

A SPEC has up to four kinds of table (README, "Sweeps"):

``[sweep]``
    ``name`` and ``description`` (text, optional); ``series``: factors that the report
    draws as separate lines (beside the format) instead of holding them at the paper's
    value.
``[base]``
    Settings every run shares, e.g. ``scenario.duration_s = 2.0``.
``[[grid]]`` (any number)
    The cartesian product of the listed values of each factor,
    e.g. ``board.dac_bits = [8, 12, 16]``.
``[[sample]]`` (any number)
    ``n`` runs drawn with ``seed``; each factor a distribution:
    ``{ uniform = [lo, hi] }``, ``{ log_uniform = [lo, hi] }`` (lo > 0) or
    ``{ choice = [a, b, ...] }``; ``integer = true`` rounds a drawn number.

A factor is named by its path in the Config, ``SECTION.FIELD[.FIELD]`` with SECTION one
of ``arm``, ``board``, ``firmware``, ``scenario`` (any field of those dataclasses,
including fields added later: the path is checked against the dataclasses, nothing is
listed here), or one of ``simulate``'s keywords ``delay_s`` and ``delay_of``.  TOML's
dotted keys (``board.dac_bits = [...]``) and sub-tables (``[grid.board]``) say the same.
A number given for a tuple field (``firmware.delta = 0.1``) stands for every entry.

The study is the union of its blocks; two runs with the same settings are one run.  A
run's key is a hash of the settings that differ from the defaults (``Config()`` and
``simulate``'s), so it names the configuration whatever block or spec it came from.
"""
from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, fields, is_dataclass, replace
from itertools import product

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.errors import ConfigError, require
from smc68k.hostsim.config import Config

__all__ = ["Study", "load_spec", "parse_spec", "field_default", "run_key", "apply_settings",
           "SIMULATE_KEYWORDS", "DISTRIBUTIONS", "MAX_RUNS", "arith_unit"]

SIMULATE_KEYWORDS = {"delay_s": None, "delay_of": None}     # keyword -> simulate's default
DISTRIBUTIONS = ("uniform", "log_uniform", "choice")
TABLES = ("sweep", "base", "grid", "sample")
MAX_RUNS = 1_000_000          # a study's runs are listed in memory up front
_DEFAULT = Config()


@dataclass(frozen=True)
class Study:
    """A parsed SPEC.

    ``runs``: per run its settings (factor path -> value, base included), in spec order,
    each once; ``keys``: their keys; ``columns``: every factor path (base and swept, in
    spec order, ``scenario.arith`` always); ``scales``: per swept factor ``"log"`` or
    ``"linear"``; ``doc``: the SPEC as parsed (what ``--resume`` compares).
    """
    name: str
    runs: tuple
    keys: tuple
    columns: tuple
    scales: dict
    doc: dict

    def values(self, settings: dict) -> dict:
        """A run's value of every column (a default where the run does not set it)."""
        return {c: settings.get(c, field_default(c)) for c in self.columns}


def _check_path(path: str) -> None:
    if path in SIMULATE_KEYWORDS:
        return
    parts = path.split(".")
    obj, where = _DEFAULT, "Config"
    tops = ", ".join(f"{f.name}.FIELD" for f in fields(Config)) + ", " + ", ".join(SIMULATE_KEYWORDS)
    for i, part in enumerate(parts):
        names = [f.name for f in fields(obj)] if is_dataclass(obj) else []
        if part not in names:
            allowed = (tops if i == 0 else f"a field of {where} ({', '.join(names)})" if names
                       else f"a path ending at {'.'.join(parts[:i])} (not a dataclass)")
            raise ConfigError(path, allowed if i else f"one of {allowed}")
        obj, where = getattr(obj, part), type(getattr(obj, part)).__name__
    require(len(parts) >= 2, path, f"a field of {type(getattr(_DEFAULT, parts[0])).__name__} "
                                   f"({path}.FIELD), not the whole section")


def field_default(path: str):
    """The default of a factor (``Config()``'s field, or ``simulate``'s keyword), as a column
    value."""
    if path in SIMULATE_KEYWORDS:
        return SIMULATE_KEYWORDS[path]
    obj = _DEFAULT
    for part in path.split("."):
        obj = getattr(obj, part)
    return _plain(obj)


def _plain(v):
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _normal(path: str, value):
    """``value`` in the default's shape and type: a number for a tuple field broadcast, an
    int given for a float field a float, an integral float for an int field an int."""
    default = field_default(path)
    if isinstance(default, list) and isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value] * len(default)
    if isinstance(value, list) and isinstance(default, list) and len(value) == len(default):
        return [_normal_scalar(d, v) for d, v in zip(default, value)]
    return _normal_scalar(default, value)


def _normal_scalar(default, v):
    if isinstance(v, bool) or isinstance(default, bool):
        return v
    if isinstance(default, float) and isinstance(v, int):
        return float(v)
    if isinstance(default, int) and isinstance(v, float) and v.is_integer():
        return int(v)
    return v


def run_key(settings: dict) -> str:
    """A stable hash (16 hex digits) of the settings that differ from the defaults."""
    changed = {p: v for p, v in settings.items() if v != field_default(p)}
    text = json.dumps(changed, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _flatten(table: dict, where: str, prefix: str = "") -> dict:
    """``{"board": {"dac_bits": [...]}}`` -> ``{"board.dac_bits": [...]}``: a table is
    descended into where its path names a dataclass of the Config; elsewhere it is a leaf
    (a distribution)."""
    out = {}
    for k, v in table.items():
        path = f"{prefix}{k}"
        if isinstance(v, dict) and _is_section(path):
            out.update(_flatten(v, where, path + "."))
        else:
            _check_path_in(where, path)
            out[path] = v
    return out


def _is_section(path: str) -> bool:
    obj = _DEFAULT
    for part in path.split("."):
        if not (is_dataclass(obj) and part in {f.name for f in fields(obj)}):
            return False
        obj = getattr(obj, part)
    return is_dataclass(obj)


def _check_path_in(where, path):
    try:
        _check_path(path)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc.name}", exc.allowed, exc.got) from None


def _grid_factors(i: int, block: dict) -> dict:
    where = f"grid[{i}]"
    factors = _flatten(block, where)
    require(bool(factors), where, "at least one factor (PATH = [values])")
    for path, values in factors.items():
        require(isinstance(values, list) and len(values) > 0, f"{where}: {path}",
                "a non-empty list of values (a grid lists its values)", values)
    return factors


def _grid_size(i: int, block: dict) -> int:
    return math.prod(len(v) for v in _grid_factors(i, block).values())


def _grid(i: int, block: dict) -> list:
    factors = _grid_factors(i, block)
    names = list(factors)
    return [dict(zip(names, combo)) for combo in product(*factors.values())]


def _integer(where, v):
    require(isinstance(v, int) and not isinstance(v, bool), where, "an integer", v)
    return v


def _draw(where: str, dist, n: int, rng) -> list:
    require(isinstance(dist, dict), where, "a distribution: { uniform = [lo, hi] }, "
                                           "{ log_uniform = [lo, hi] } or { choice = [...] }", dist)
    kinds = [k for k in dist if k in DISTRIBUTIONS]
    extra = set(dist) - set(DISTRIBUTIONS) - {"integer"}
    require(len(kinds) == 1 and not extra, where,
            f"one of {', '.join(DISTRIBUTIONS)} (and optionally integer = true)", sorted(dist))
    kind, arg = kinds[0], dist[kinds[0]]
    as_int = dist.get("integer", False)
    require(isinstance(as_int, bool), f"{where}.integer", "true or false", as_int)
    if kind == "choice":
        require(isinstance(arg, list) and len(arg) > 0, f"{where}.choice",
                "a non-empty list of values", arg)
        return [arg[int(j)] for j in rng.integers(0, len(arg), n)]
    ok = (isinstance(arg, list) and len(arg) == 2
          and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                  for x in arg) and arg[0] < arg[1])
    require(ok, f"{where}.{kind}", "[lo, hi], two finite numbers with lo < hi", arg)
    lo, hi = arg
    if kind == "log_uniform":
        require(lo > 0, f"{where}.log_uniform", "[lo, hi] with lo > 0", arg)
        x = np.exp(rng.uniform(math.log(lo), math.log(hi), n))
    else:
        x = rng.uniform(lo, hi, n)
    return [int(round(v)) for v in x] if as_int else [float(v) for v in x]


def _sample(i: int, block: dict) -> list:
    where = f"sample[{i}]"
    block = dict(block)
    require("n" in block and "seed" in block, where, "n (runs) and seed (an integer) given",
            sorted(block))
    n = _integer(f"{where}.n", block.pop("n"))
    require(1 <= n <= MAX_RUNS, f"{where}.n", f"an integer from 1 to {MAX_RUNS:,}", n)
    seed = _integer(f"{where}.seed", block.pop("seed"))
    require(seed >= 0, f"{where}.seed", "an integer >= 0", seed)
    factors = _flatten(block, where)
    require(bool(factors), where, "at least one factor (PATH = { uniform = [lo, hi] })")
    rng = np.random.default_rng(seed)
    drawn = {path: _draw(f"{where}: {path}", dist, n, rng) for path, dist in factors.items()}
    return [{p: drawn[p][j] for p in drawn} for j in range(n)]


def _is_geometric(values) -> bool:
    """Positive values spread over a decade or more and evenly spaced in log."""
    v = sorted({float(x) for x in values if isinstance(x, (int, float)) and not isinstance(x, bool)})
    if len(v) < 3 or v[0] <= 0 or v[-1] / v[0] < 8:
        return False
    steps = np.diff(np.log(v))
    return bool(steps.max() <= 1.5 * steps.min())


def parse_spec(doc: dict) -> Study:
    """The :class:`Study` of a parsed TOML document (ConfigError naming the key when it is
    not a SPEC)."""
    require(isinstance(doc, dict), "spec", "a TOML document")
    unknown = sorted(set(doc) - set(TABLES))
    require(not unknown, ", ".join(unknown), f"one of the tables {', '.join(TABLES)}")
    meta = doc.get("sweep", {})
    require(isinstance(meta, dict) and set(meta) <= {"name", "description", "series"}, "sweep",
            "a table of name, description and series", meta)
    series = meta.get("series", [])
    require(isinstance(series, list) and all(isinstance(x, str) for x in series),
            "sweep.series", "a list of factor paths", series)
    for path in series:
        _check_path_in("sweep.series", path)
    base = {p: _normal(p, v) for p, v in _flatten(doc.get("base", {}), "base").items()}
    blocks = []
    for kind, make in (("grid", _grid), ("sample", _sample)):
        tables = doc.get(kind, [])
        require(isinstance(tables, list), kind, f"an array of tables ([[{kind}]])", tables)
        if kind == "grid":      # a grid's size is known before it is listed: check it first
            total = sum(_grid_size(i, t) for i, t in enumerate(tables))
            require(total <= MAX_RUNS, "grid", f"at most {MAX_RUNS:,} runs over the grids "
                                               f"(the product of each grid's value counts)",
                    f"{total:,}")
        blocks += [(kind, make(i, t)) for i, t in enumerate(tables)]
    require(bool(blocks), "spec", "at least one [[grid]] or [[sample]] block")
    runs, keys, seen = [], [], set()
    scales, columns = {}, list(base)
    for kind, block_runs in blocks:
        for run in block_runs:
            settings = dict(base)
            settings.update({p: _normal(p, v) for p, v in run.items()})
            key = run_key(settings)
            if key not in seen:
                seen.add(key)
                runs.append(settings)
                keys.append(key)
        for path in block_runs[0]:
            if path not in columns:
                columns.append(path)
    require(len(runs) <= MAX_RUNS, "spec", f"at most {MAX_RUNS:,} runs", len(runs))
    swept = [c for c in columns if len({json.dumps(r.get(c, field_default(c))) for r in runs}) > 1]
    logged = _log_sampled(doc)
    for path in swept:
        geometric = _is_geometric([r.get(path, field_default(path)) for r in runs])
        scales[path] = "log" if geometric or path in logged else "linear"
    if "scenario.arith" not in columns:
        columns.append("scenario.arith")
    return Study(str(meta.get("name", "sweep")), tuple(runs), tuple(keys), tuple(columns),
                 scales, doc)


def _log_sampled(doc) -> set:
    out = set()
    for i, block in enumerate(doc.get("sample", [])):
        for path, dist in _flatten({k: v for k, v in block.items() if k not in ("n", "seed")},
                                   f"sample[{i}]").items():
            if isinstance(dist, dict) and "log_uniform" in dist:
                out.add(path)
    return out


def load_spec(path) -> Study:
    """Read and parse a SPEC file (ConfigError for a missing file or bad TOML)."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as exc:
        raise ConfigError("SPEC", "a readable TOML file", f"{path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("SPEC", "valid TOML", f"{path}: {exc}") from None
    return parse_spec(doc)


def arith_unit(name):
    """The format a column value names: a registered name as it is, or a variant a format
    names (``NumberFormat.variants``, emulator.formats.variant_names) as its unit."""
    if name in formats.variant_names():
        return formats.get(name)
    return name


def _tree(settings: dict) -> dict:
    tree: dict = {}
    for path, v in settings.items():
        *head, last = path.split(".")
        node = tree
        for part in head:
            node = node.setdefault(part, {})
        node[last] = v
    return tree


def _replaced(obj, changes: dict):
    kw = {}
    for name, v in changes.items():
        current = getattr(obj, name)
        if isinstance(v, dict) and is_dataclass(current):
            kw[name] = _replaced(current, v)
        elif isinstance(v, list):
            kw[name] = tuple(tuple(x) if isinstance(x, list) else x for x in v)
        else:
            kw[name] = v
    return replace(obj, **kw)


def apply_settings(base: Config, settings: dict):
    """``(config, simulate keywords)`` of a run: ``base`` with its settings replaced (each
    dataclass rebuilt once, so it validates the new combination)."""
    kw = {k: settings[k] for k in SIMULATE_KEYWORDS if settings.get(k) is not None}
    rest = {p: v for p, v in settings.items() if p not in SIMULATE_KEYWORDS}
    if "scenario.arith" in rest:
        rest["scenario.arith"] = arith_unit(rest["scenario.arith"])
    if "delay_of" in kw:
        kw["delay_of"] = arith_unit(kw["delay_of"])
    return _replaced(base, _tree(rest)), kw
