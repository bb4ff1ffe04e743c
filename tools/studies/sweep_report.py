"""``smc68k sweep-report DIR``: tracking error and chattering against each swept factor, per format.

For each swept factor F, one PNG (``sweep_<F>.png``) with four panels: max |e| after the
transient and chattering in volts per sample, joint 1 and joint 2, against F; one line
per format (and per ``[sweep] series`` factor), the other factors held at the paper's
value (``Config()``'s: 15 ms, 12-bit D/A, 2000 counts per turn, FFP, 2-kg load) where the
table has runs there.  The paper's point is a black star; a factor spread evenly in log
(or sampled log-uniform) gets a log axis.  ``overview.png``: every factor side by side,
the larger of the two joints' errors above, joint 1's chattering below.  The same figures
are printed as tables.

``smc68k quantization`` runs the packaged study ``tools/studies/quantization.toml`` (one factor
at a time around the paper's point) and then this report.
"""
from __future__ import annotations

import json
import math
import os
import tomllib
from importlib import resources

from smc68k.emulator.errors import ConfigError
from smc68k.tools.studies import sweep_table as tables
from smc68k.tools.studies.sweep_spec import field_default, parse_spec

__all__ = ["main", "show", "run_preset", "quantization", "factor_rows", "report", "read_rows", "QUICK_DURATION_S",
           "PRESET", "judged", "table_lines"]

QUICK_DURATION_S = 1.0
PRESET = "quantization.toml"
_ARITH = "scenario.arith"
_MARKERS = "osD^vP*Xh"


def _decoded(table) -> list:
    """The rows as dicts, JSON columns decoded; a list with one value in every entry
    (a broadcast tuple) shown as that value."""
    rows = table.to_pylist()
    json_cols = [f.name for f in table.schema if f.metadata and f.metadata.get(b"json")]
    for r in rows:
        for c in json_cols:
            v = json.loads(r[c]) if r[c] is not None else None
            if isinstance(v, list) and v and all(x == v[0] for x in v):
                v = v[0]
            r[c] = v
    return rows


def read_rows(in_dir) -> list:
    """The rows of the sweep in ``in_dir`` as dicts (JSON columns decoded, a broadcast
    tuple as its one value)."""
    return _decoded(tables.read_table(in_dir))


def _reference(rows, factor):
    """The value other plots hold ``factor`` at: the paper's (the default) if the table has
    it, else the most frequent one."""
    default = field_default(factor)
    if isinstance(default, list) and default and all(x == default[0] for x in default):
        default = default[0]
    values = [r[factor] for r in rows]
    if default in values:
        return default
    return max(set(map(json.dumps, values)), key=lambda v: [json.dumps(x) for x in values].count(v))


def factor_rows(rows, factor, swept, series) -> dict:
    """``{series label: rows sorted by factor}``: the rows where every other swept factor
    (but the format and the ``series`` factors) is at its reference value."""
    held = {g: _reference(rows, g) for g in swept if g not in (factor, _ARITH, *series)}
    out: dict = {}
    for r in rows:
        if any(r[g] != v and json.dumps(r[g]) != v for g, v in held.items()):
            continue
        out.setdefault(_label(r, series, factor), []).append(r)
    for label in out:
        out[label].sort(key=lambda r: _x(r[factor]))
    return out


def _x(v):
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)


def _is_paper(r, swept) -> bool:
    return all(r[g] == _reference_default(g) for g in swept)


def _reference_default(g):
    d = field_default(g)
    return d[0] if isinstance(d, list) and d and all(x == d[0] for x in d) else d


_PANELS = (("max_error_rad_j1", "max |e| joint 1 (rad)"), ("max_error_rad_j2", "max |e| joint 2 (rad)"),
           ("chattering_volts_j1", "chattering joint 1 (V/sample)"),
           ("chattering_volts_j2", "chattering joint 2 (V/sample)"))


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def _positions(values):
    """x positions: numbers as they are, anything else by its order of appearance."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return None
    return {v: i for i, v in enumerate(dict.fromkeys(map(str, values)))}


def _draw(ax, groups, factor, metric, scale, paper, styles):
    xs_all = [r[factor] for g in groups.values() for r in g]
    cats = _positions(xs_all)
    for label, rs in groups.items():
        pts = [(r[factor], r[metric]) for r in rs if _finite(r[metric]) and r[metric] > 0]
        if not pts:
            continue
        x = [cats[str(a)] if cats else a for a, _ in pts]
        color, line, marker = styles[label]
        ax.plot(x, [b for _, b in pts], linestyle=line, marker=marker, color=color, label=label,
                markersize=4)
    for r in paper:
        if _finite(r[metric]) and r[metric] > 0:
            ax.plot(cats[str(r[factor])] if cats else r[factor], r[metric], "*", color="black",
                    markersize=12, zorder=5, label="paper (15 ms, 12-bit, 2000, ffp)")
    if cats:
        ax.set_xticks(list(cats.values()), list(cats), rotation=30)
    elif scale == "log":
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)


def _label(r, series, factor) -> str:
    return " ".join([str(r[_ARITH])] + [f"{s.split('.')[-1]}={r[s]}" for s in series
                                         if s != factor])


def _styles(rows, series) -> dict:
    """One (colour, line, marker) per series label, the same in every plot: a colour and a
    marker per format (in the registry's order), a line per value of the ``series``
    factors (solid for the paper's)."""
    import matplotlib

    from smc68k.emulator import formats
    cmap = matplotlib.colormaps["tab10"]
    order = {n: i for i, n in enumerate(formats.names())}
    fmts = sorted({str(r[_ARITH]) for r in rows}, key=lambda n: (order.get(n, len(order)), n))
    paper = _label({_ARITH: "", **{s: _reference_default(s) for s in series}}, series, None)
    labels = {_label(r, series, f) for r in rows for f in (None, *series)}
    others = sorted({lb.partition(" ")[2] for lb in labels} - {"", paper.strip()})
    lines = ("--", ":", "-.")
    line = lambda rest: "-" if rest not in others else lines[others.index(rest) % 3]  # noqa: E731
    return {lb: (cmap(fmts.index(lb.partition(" ")[0]) % 10), line(lb.partition(" ")[2]),
                 _MARKERS[fmts.index(lb.partition(" ")[0]) % len(_MARKERS)]) for lb in labels}


def judged(row) -> str:
    """What a row says of its run: the verdict of a run that ran (ok, or the checks it
    failed: hostsim.verdict), else why it did not (its status)."""
    if row["status"] != "ok":
        return row["status"]
    return "ok" if row.get("verdict", "ok") == "ok" else f"FAILED {row['verdict']}"


def _by_value(factor):
    """Rows in the order of their ``factor``'s value (numbers before text)."""
    def key(row):
        v = row[factor]
        return (0, v, "") if isinstance(v, (int, float)) and v == v else (1, 0, str(v))
    return key


def table_lines(factor, groups) -> list:
    out = [f"{factor}:", f"  {'series':28s} {'value':>12s} {'max|e| j1':>10s} {'j2':>8s} "
                         f"{'chat V j1':>10s} {'j2':>8s} {'overruns':>8s}  verdict"]
    for label, rs in groups.items():
        for r in sorted(rs, key=_by_value(factor)):
            v = r[factor]
            shown = f"{v:.6g}" if isinstance(v, float) else str(v)
            out.append(f"  {label[:28]:28s} {shown:>12s} {r['max_error_rad_j1']:10.4g} "
                       f"{r['max_error_rad_j2']:8.4g} {r['chattering_volts_j1']:10.4g} "
                       f"{r['chattering_volts_j2']:8.4g} {r['overruns']:8d}  {judged(r)}")
    return out


def report(in_dir, out_dir=None) -> tuple[list, list]:
    """Draw the plots of the sweep in ``in_dir`` into ``out_dir`` (default ``in_dir``);
    returns (the PNG paths, the lines of the tables)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from smc68k.tools.cli.paths import writable_dir
    meta = tables.read_meta(in_dir)
    rows = _decoded(tables.read_table(in_dir))
    out_dir = writable_dir(out_dir or in_dir, "--out")
    series = meta["spec"].get("sweep", {}).get("series", [])
    swept = [c for c in meta["columns"] if c in meta["scales"]]
    factors = [c for c in swept if c != _ARITH and c not in series] + \
              [c for c in series if c in swept]
    if not factors:
        factors = [c for c in swept] or [_ARITH]
    paper = [r for r in rows if _is_paper(r, swept)]
    styles = _styles(rows, series)
    paths, lines = [], []
    fig_all, axes_all = plt.subplots(2, len(factors), figsize=(3.6 * len(factors), 6.4),
                                     squeeze=False)
    for i, factor in enumerate(factors):
        groups = factor_rows(rows, factor, swept, series)
        scale = meta["scales"].get(factor, "linear")
        fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
        for ax, (metric, title) in zip(axes.flat, _PANELS):
            _draw(ax, groups, factor, metric, scale, paper, styles)
            ax.set_title(title, fontsize=10)
            ax.set_xlabel(factor)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        uniq = dict(zip(labels, handles))
        fig.legend(uniq.values(), uniq.keys(), loc="lower center", ncol=min(5, len(uniq)),
                   fontsize=8)
        fig.suptitle(f"{meta['name']}: against {factor}")
        fig.tight_layout(rect=(0, 0.07, 1, 0.96))
        path = os.path.join(out_dir, f"sweep_{factor.replace('.', '_')}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
        lines += table_lines(factor, groups)
        for k, metric in enumerate(("max_error", "chattering_volts_j1")):
            ax = axes_all[k, i]
            if metric == "max_error":
                worse = {lb: [dict(r, max_error=max(r["max_error_rad_j1"], r["max_error_rad_j2"]))
                              for r in rs] for lb, rs in groups.items()}
                marks = [dict(r, max_error=max(r["max_error_rad_j1"], r["max_error_rad_j2"]))
                         for r in paper]
                _draw(ax, worse, factor, "max_error", scale, marks, styles)
                ax.set_ylabel("max |e| of the two joints (rad)" if i == 0 else "")
            else:
                _draw(ax, groups, factor, metric, scale, paper, styles)
                ax.set_ylabel("chattering joint 1 (V/sample)" if i == 0 else "")
            ax.set_xlabel(factor)
    handles, labels = axes_all[0, 0].get_legend_handles_labels()
    for ax in axes_all.flat:
        h, lb = ax.get_legend_handles_labels()
        handles, labels = handles + h, labels + lb
    uniq = dict(zip(labels, handles))
    fig_all.legend(uniq.values(), uniq.keys(), loc="lower center", ncol=min(6, len(uniq)),
                   fontsize=8)
    fig_all.suptitle(f"{meta['name']}: one factor at a time around the paper's point")
    fig_all.tight_layout(rect=(0, 0.08, 1, 0.95))
    path = os.path.join(out_dir, "overview.png")
    fig_all.savefig(path, dpi=110)
    plt.close(fig_all)
    return [path] + paths, lines


def show(out_dir, plots_dir=None, draw=None, made_by: str = "smc68k sweep") -> int:
    """Draw and print ``draw(out_dir, plots_dir) -> (paths, lines)`` (default :func:`report`)
    of a finished sweep's folder; a folder that is not one is a ConfigError naming ``made_by``."""
    if not os.path.isdir(out_dir):
        raise ConfigError("DIR", f"a folder written by {made_by}", out_dir)
    paths, lines = (draw or report)(out_dir, plots_dir)
    print("\n".join(lines))
    print("wrote " + ", ".join(paths))
    return 0


def main(args) -> int:
    """``smc68k sweep-report``."""
    return show(args.dir, args.out)


def _preset(quick: bool, preset: str = PRESET, shrink=None):
    """The packaged study ``tools/studies/<preset>``; ``quick``: 1-s runs, and ``shrink(doc)`` (if
    given) makes the TOML document smaller."""
    doc = tomllib.loads(resources.files("smc68k.tools.studies").joinpath(preset).read_text())
    if quick:
        doc.setdefault("base", {}).setdefault("scenario", {})["duration_s"] = QUICK_DURATION_S
        doc["sweep"]["name"] = doc["sweep"]["name"] + " (quick)"
        if shrink is not None:
            doc = shrink(doc)
    return parse_spec(doc)


def run_preset(args, preset: str = PRESET, shrink=None, draw=None,
               made_by: str = "smc68k sweep") -> int:
    """A packaged study (``tools/<preset>``, :func:`_preset`) swept into ``args.out`` with the
    sweep options of ``args``, then its report (:func:`show` with ``draw``)."""
    from smc68k.tools.studies.sweep import report_line, run_sweep
    study = _preset(args.quick, preset, shrink)
    result = run_sweep(study, args.out, scheduler=args.scheduler, workers=args.workers,
                       resume=args.resume, batch=args.batch)
    print(report_line(study.name, args.out, result))
    return show(args.out, None, draw, made_by)


def quantization(args) -> int:
    """``smc68k quantization``: the packaged study, then its report, into ``--out``."""
    return run_preset(args)
