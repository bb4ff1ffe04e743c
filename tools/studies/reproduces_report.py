"""``smc68k reproduces``: the paper's claims against the emulator, from the preset sweep.

The packaged study ``tools/studies/reproduces.toml`` (δ x period x drive electrics x format, with
and without the load; then the payload and the controller's h2, h3 drawn per run), then
three kinds of figure from its Parquet table:

- ``chatter_free_electrics_off.png`` / ``..._on.png``: the map over δ x period of the
  chattering (the larger joint's, volts per sample), one panel per format and payload;
  a cell is *chatter-free* when both joints' chattering is at most :data:`CHATTER_FREE_V`
  and the run tracks (max |e| after the transient within the verdict's 0.2 rad, no
  overrun);
- ``s_bound.png``: the measured max ‖s‖ after the transient against Theorem 4.3's bound
  (``hostsim.ultimate_bound``), over δ at the paper's 15 ms;
- ``robustness.png``: joint 2's max |e| against the controller's h2 scale, payload as
  colour, at the paper's δ and at δ = 1.

The same figures are printed as tables.
"""
from __future__ import annotations

import math
import os

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim.verdict import Thresholds
from smc68k.tools.studies import sweep_table as tables
from smc68k.tools.studies.sweep_report import read_rows, run_preset, show

__all__ = ["CHATTER_FREE_V", "PRESET", "QUICK_SAMPLES", "chatter_free", "chatter_map", "shrink",
           "report", "main", "reproduces"]

#: V per sample, each joint: the most a chatter-free run swings its D/A output.  About three
#: times the PD baseline's (``smc68k run --firmware pd --json``: 0.031 and 0.024 V per
#: sample, 6 and 5 codes at 12 bits), a fifth of what δ = 0.05 does at 15 ms (1.1 V).
CHATTER_FREE_V = 0.1
PRESET = "reproduces.toml"
#: runs per ``[[sample]]`` block with ``--quick``
QUICK_SAMPLES = 4
_DELTA, _PERIOD, _ELEC = "firmware.delta", "board.period_s", "drive.electrics"
_ARITH, _KG, _H2 = "scenario.arith", "scenario.payload_kg", "model.h2_scale"


def shrink(doc: dict) -> dict:
    """The ``--quick`` study: every grid factor but the number format cut to its first and
    last value (the formats are what the study compares, FFP the paper's among them), every
    sample block to :data:`QUICK_SAMPLES` runs."""
    for block in doc.get("grid", []):
        for group, section in block.items():
            for name, values in section.items():
                if f"{group}.{name}" != _ARITH and len(values) > 1:
                    section[name] = values[:1] + values[-1:]
    for block in doc.get("sample", []):
        block["n"] = min(block["n"], QUICK_SAMPLES)
    return doc


def _tracks(r) -> bool:
    lost = Thresholds().max_error_rad
    return (r["status"] == "ok" and r["overruns"] == 0
            and max(r["max_error_rad_j1"], r["max_error_rad_j2"]) <= lost)


def chatter_free(r) -> bool:
    """Whether a row's run is chatter-free: each joint's chattering at most
    :data:`CHATTER_FREE_V` per sample, and the run tracks (see the module's docstring)."""
    return _tracks(r) and max(r["chattering_volts_j1"], r["chattering_volts_j2"]) <= CHATTER_FREE_V


def _grid_rows(rows) -> list:
    """The rows of the grid block: the controller's model the plant's."""
    return [r for r in rows if r.get(_H2) in (None, 1.0)]


def chatter_map(rows, electrics: bool) -> dict:
    """``{(format, payload kg): (deltas, periods, volts, free, lost)}`` of the grid rows with
    the given electrics, formats in the registry's order: ``volts[i][j]`` the larger joint's
    chattering at ``deltas[i]``, ``periods[j]`` (NaN where the table has no run),
    ``free[i][j]`` :func:`chatter_free`, ``lost[i][j]`` the run did not track."""
    from smc68k.emulator import formats
    order = {n: i for i, n in enumerate(formats.names())}
    out = {}
    picked = [r for r in _grid_rows(rows) if bool(r[_ELEC]) == electrics]
    pairs = sorted({(r[_ARITH], r[_KG]) for r in picked},
                   key=lambda k: (order.get(k[0], len(order)), k[0], -k[1]))
    for arith, kg in pairs:
        cell = {(r[_DELTA], r[_PERIOD]): r for r in picked if (r[_ARITH], r[_KG]) == (arith, kg)}
        deltas = sorted({d for d, _ in cell})
        periods = sorted({p for _, p in cell})
        volts = [[max(cell[d, p]["chattering_volts_j1"], cell[d, p]["chattering_volts_j2"])
                  if (d, p) in cell else math.nan for p in periods] for d in deltas]
        free = [[(d, p) in cell and chatter_free(cell[d, p]) for p in periods] for d in deltas]
        lost = [[(d, p) in cell and not _tracks(cell[d, p]) for p in periods] for d in deltas]
        out[arith, kg] = (deltas, periods, volts, free, lost)
    return out


def _map_figure(maps, electrics: bool, path: str):
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle
    keys = list(maps)
    formats_ = list(dict.fromkeys(k[0] for k in keys))
    loads = sorted({k[1] for k in keys}, reverse=True)
    fig, axes = plt.subplots(len(formats_), len(loads), squeeze=False, layout="constrained",
                             figsize=(3.4 * len(loads) + 1.2, 2.6 * len(formats_) + 0.6))
    norm = LogNorm(vmin=0.01, vmax=3.0)
    image = None
    for (arith, kg), (deltas, periods, volts, free, lost) in maps.items():
        ax = axes[formats_.index(arith), loads.index(kg)]
        image = ax.imshow(volts, origin="lower", cmap="magma_r", norm=norm, aspect="auto")
        for i in range(len(deltas)):
            for j in range(len(periods)):
                v = volts[i][j]
                shown = "" if math.isnan(v) else f"{v:.2g}" + ("\nlost" if lost[i][j] else "")
                ax.text(j, i, shown, ha="center", va="center",
                        fontsize=7, color="white" if v > 0.3 else "black")
                if free[i][j]:
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=2.2,
                                           edgecolor="tab:green"))
        ax.set_xticks(range(len(periods)), [f"{p * 1e3:g}" for p in periods])
        ax.set_yticks(range(len(deltas)), [f"{d:g}" for d in deltas])
        ax.set_xlabel("period (ms)")
        ax.set_ylabel("δ")
        ax.set_title(f"{arith}, {kg:g} kg", fontsize=10)
    if image is not None:
        fig.colorbar(image, ax=axes, shrink=0.8, label="chattering, larger joint (V/sample)")
    fig.suptitle(f"drive electrics {'on' if electrics else 'off'}: green = chatter-free "
                 f"(≤ {CHATTER_FREE_V:g} V/sample, tracking, no overrun); lost: not tracking "
                 f"or overrunning", fontsize=10)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _bound_figure(rows, path: str) -> list:
    """Max ‖s‖ and the bound over δ at 15 ms (or the table's period nearest it)."""
    import matplotlib.pyplot as plt
    grid = _grid_rows(rows)
    if not grid:
        return []
    period = min({r[_PERIOD] for r in grid}, key=lambda p: abs(p - 0.015))
    pick = sorted((r for r in grid if r[_PERIOD] == period), key=lambda r: r[_DELTA])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    lines = []
    colors = dict(zip(dict.fromkeys(r[_ARITH] for r in pick), ("tab:blue", "tab:orange",
                                                                 "tab:green", "tab:red")))
    for (arith, kg, el) in sorted({(r[_ARITH], r[_KG], bool(r[_ELEC])) for r in pick}):
        rs = [r for r in pick if (r[_ARITH], r[_KG], bool(r[_ELEC])) == (arith, kg, el)]
        lines += [f"  {arith:8s} {kg:4g} kg electrics {'on ' if el else 'off'} δ {r[_DELTA]:5g}: "
                  f"max ‖s‖ {r['s_max']:.3g}, bound {r['s_bound']:.3g}" for r in rs]
        if kg != max(r[_KG] for r in pick):          # the plot: the heavier load only
            continue
        ax.plot([r[_DELTA] for r in rs], [r["s_max"] for r in rs], marker="o", markersize=3,
                color=colors.get(arith), linestyle=":" if el else "-",
                label=f"{arith}, electrics {'on' if el else 'off'}")
    heavy = [r for r in pick if r[_KG] == max(r[_KG] for r in pick)]
    bound = {r[_DELTA]: r["s_bound"] for r in heavy}
    ax.plot(list(bound), list(bound.values()), color="black", linestyle="--", lw=2,
            label="Theorem 4.3 bound")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("δ")
    ax.set_ylabel("max ‖s‖ after the transient (rad/s)")
    ax.set_title(f"measured ‖s‖ against Theorem 4.3's bound, {period * 1e3:g} ms, "
                 f"{heavy[0][_KG]:g} kg", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [f"{_PERIOD} = {period:g} s:"] + lines


def _robustness_figure(rows, path: str) -> list:
    import matplotlib.pyplot as plt
    sampled = [r for r in rows if r.get(_H2) not in (None, 1.0)]
    if not sampled:
        return []
    deltas = sorted({r[_DELTA] for r in sampled})
    fig, axes = plt.subplots(1, len(deltas), figsize=(4.6 * len(deltas), 4.0), squeeze=False,
                             sharey=True)
    lines = []
    lost = Thresholds().max_error_rad
    for ax, d in zip(axes[0], deltas):
        rs = sorted((r for r in sampled if r[_DELTA] == d), key=lambda r: r[_H2])
        dots = ax.scatter([r[_H2] for r in rs], [r["max_error_rad_j2"] for r in rs],
                          c=[r[_KG] for r in rs], cmap="viridis", vmin=0, vmax=2, s=14)
        ax.axhline(lost, color="tab:red", lw=1, linestyle="--")
        ax.set_yscale("log")
        ax.set_xlabel("controller's h2 / plant's")
        ax.set_title(f"δ = {d:g}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ok = [r for r in rs if _tracks(r)]
        h2_ok = [r[_H2] for r in ok]
        lost_h2 = [r[_H2] for r in rs if not _tracks(r)]
        lines.append(f"  δ {d:g}: {len(ok)} of {len(rs)} runs track (max |e| <= {lost:g} rad, no "
                     f"overrun), their h2 scales {min(h2_ok, default=math.nan):.3f}-"
                     f"{max(h2_ok, default=math.nan):.3f}; lost: {sum(h < 1 for h in lost_h2)} "
                     f"below 1 (the highest {max([h for h in lost_h2 if h < 1], default=math.nan):.3f}),"
                     f" {sum(h > 1 for h in lost_h2)} above (the lowest "
                     f"{min([h for h in lost_h2 if h > 1], default=math.nan):.3f})")
        lines += [f"    h2 {r[_H2]:.3f} h3 {r['model.h3_scale']:.3f} {r[_KG]:.2f} kg: max |e| "
                  f"{r['max_error_rad_j1']:.3g}, {r['max_error_rad_j2']:.3g} rad, chattering "
                  f"{r['chattering_volts_j1']:.3g} V" for r in rs]
    axes[0, 0].set_ylabel("max |e| joint 2 (rad)")
    fig.colorbar(dots, ax=axes, label="payload (kg)")
    fig.suptitle("robustness: the controller's h2, h3 drawn 0.8-1.2 x the plant's, payload "
                 "0-2 kg (red: the verdict's 0.2 rad)", fontsize=10)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return ["robustness (model.h2_scale, model.h3_scale, payload drawn):"] + lines


def _payload_lines(rows) -> list:
    """How much max |e| moves with the load: per grid point where every payload's run
    tracks, the larger joint's spread of max |e| over the payloads."""
    points: dict = {}
    for r in _grid_rows(rows):
        points.setdefault((r[_DELTA], r[_PERIOD], bool(r[_ELEC]), r[_ARITH]), []).append(r)
    spread = sorted(max(max(r[f"max_error_rad_j{j}"] for r in rs) - min(r[f"max_error_rad_j{j}"]
                                                                       for r in rs) for j in (1, 2))
                    for rs in points.values() if len(rs) > 1 and all(map(_tracks, rs)))
    if not spread:
        return []
    return [f"payload: max |e| moves with the load by {spread[len(spread) // 2]:.3g} rad at the "
            f"median of the {len(spread)} grid points where every load's run tracks, "
            f"{spread[-1]:.3g} at most"]


def _map_lines(maps, electrics: bool) -> list:
    out = [f"chattering, larger joint (V/sample), electrics {'on' if electrics else 'off'}; "
           f"* chatter-free (<= {CHATTER_FREE_V:g} V, tracking, no overrun), - lost:"]
    for (arith, kg), (deltas, periods, volts, free, lost) in maps.items():
        out.append(f"  {arith} {kg:g} kg   δ \\ period (ms) "
                   + " ".join(f"{p * 1e3:>7g}" for p in periods))
        for i, d in enumerate(deltas):
            out.append(f"  {'':>22s}{d:>7g} " + " ".join(
                f"{volts[i][j]:6.3g}{'*' if free[i][j] else '-' if lost[i][j] else ' '}" for j in range(len(periods))))
    return out


def report(in_dir, out_dir=None) -> tuple[list, list]:
    """Draw the figures of the ``reproduces`` sweep in ``in_dir`` into ``out_dir`` (default
    ``in_dir``); returns (the PNG paths, the lines of the tables)."""
    import matplotlib
    matplotlib.use("Agg")

    from smc68k.tools.cli.paths import writable_dir
    tables.read_meta(in_dir)
    rows = read_rows(in_dir)
    missing = sorted({_DELTA, _PERIOD, _ELEC, _ARITH, _KG} - set(rows[0] if rows else ()))
    if missing:
        raise ConfigError("DIR", f"a sweep of {_DELTA}, {_PERIOD}, {_ELEC}, {_ARITH} and {_KG} "
                          f"(smc68k reproduces); this one lacks {', '.join(missing)}", in_dir)
    out_dir = writable_dir(out_dir or in_dir, "--out")
    paths, lines = [], []
    for electrics in (False, True):
        maps = chatter_map(rows, electrics)
        if maps:
            path = os.path.join(out_dir, f"chatter_free_electrics_{'on' if electrics else 'off'}.png")
            _map_figure(maps, electrics, path)
            paths.append(path)
            lines += _map_lines(maps, electrics)
    lines += _payload_lines(rows)
    for name, figure in (("s_bound.png", _bound_figure), ("robustness.png", _robustness_figure)):
        path = os.path.join(out_dir, name)
        more = figure(rows, path)
        if more:
            paths.append(path)
            lines += more
    return paths, lines


def main(args) -> int:
    """``smc68k reproduces-report DIR``: the figures of a finished sweep."""
    return show(args.dir, args.out, report, _MADE_BY)


def reproduces(args) -> int:
    """``smc68k reproduces``: the packaged study, then its report, into ``--out``."""
    return run_preset(args, PRESET, shrink, report, _MADE_BY)


_MADE_BY = "smc68k reproduces"

