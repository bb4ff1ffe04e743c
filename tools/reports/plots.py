"""Figures in the paper's layout (Figs. 4-9), drawn from traces, with their data beside them.

Each figure is first its data (:func:`figure_data`: the arrays drawn, the labels, the title
naming the number format, code profile and payload), then a PNG drawn from that data alone
(:func:`draw`). The data of every PNG in a folder is written to ``figures.json`` there, keyed
by the PNG's name, so a test can regenerate it from a fresh run and compare numbers, not
pixels. Angles and errors are in rad (the summary's unit) with a degree axis beside them;
the D/A output is a zero-order hold: a staircase that steps at each write instant
``t_k + cycles / f_clk``, with the converter's full-scale limits.
"""
from __future__ import annotations

import io
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["KINDS", "PAPER", "DATA_FILE", "DEFAULT_PROFILE", "figure_data", "draw", "svg", "svg_of",
           "paper_figure_data", "write_data", "load_data", "desired", "errors", "control",
           "sliding", "run_figures", "paper_figures"]

JOINTS = ("joint 1", "joint 2")
DATA_FILE = "figures.json"
# Traces written before the trace's meta named a code profile all came from gcc's.
DEFAULT_PROFILE = "gcc"

# kind: (title, y label, panel labels, secondary axis in degrees)
KINDS = {
    "desired": ("Desired trajectories", "θd (rad)", JOINTS, True),
    "errors": ("Tracking errors q − q_d", "error (rad)", JOINTS, True),
    "control": ("Control inputs: D/A output", "v (V)", JOINTS, False),
    "sliding": ("Sliding variables", "s (rad/s)", ("s1", "s2"), False),
}
# The paper's figures: PNG name -> (kind, run, figure number).
PAPER = {
    "fig4_desired.png": ("desired", "loaded", "Fig. 4"),
    "fig5_errors_load.png": ("errors", "loaded", "Fig. 5"),
    "fig6_control_load.png": ("control", "loaded", "Fig. 6"),
    "fig7_sliding_load.png": ("sliding", "loaded", "Fig. 7"),
    "fig8_errors_noload.png": ("errors", "unloaded", "Fig. 8"),
    "fig9_control_noload.png": ("control", "unloaded", "Fig. 9"),
}
_RUN = {"desired.png": "desired", "errors.png": "errors", "control.png": "control",
        "sliding.png": "sliding"}


def _dac_full_scale(trace) -> float | None:
    """The D/A full scale (V) of the run: the trace's meta, else from its codes and volts
    (None if every code is the 0 V code: nothing to tell the scale by)."""
    if "dac_volts" in trace.meta:
        return float(trace.meta["dac_volts"])
    # volts = (code - mid) * full / mid exactly (emulator.peripherals.dac12_volts)
    mid = (int(trace.meta["dac_max"]) + 1) // 2
    off = trace.codes != mid
    if not off.any():
        return None
    return float(np.median(trace.volts[off] * mid / (trace.codes[off] - mid)))


def _shown(trace) -> dict:
    meta = trace.meta
    return {"arith": meta.get("arith"), "profile": meta.get("profile", DEFAULT_PROFILE),
            "payload_kg": meta.get("payload_kg")}


def _dac_staircase(trace):
    """(x, y per joint) of the D/A output as held: each code from its write instant on.

    Before the first write the converters hold the power-up mid code (0 V)."""
    writes = trace.t + trace.cycles / float(trace.meta["clock_hz"])
    volts = trace.volts
    if len(writes) and writes[0] > trace.t[0]:
        writes = np.concatenate([trace.t[:1], writes])
        volts = np.concatenate([np.zeros((1, 2)), volts])
    return writes, volts


def figure_data(trace, kind: str, fig: str = "") -> dict:
    """The data of one figure of ``trace``: what :func:`draw` draws, as plain lists.

    Parameters
    ----------
    trace : hostsim.trace.Trace
        The run (its ``meta`` names format, profile, payload, clock and D/A scale).
    kind : str
        One of :data:`KINDS`: ``desired``, ``errors``, ``control``, ``sliding``.
    fig : str
        The paper's figure number for the title (e.g. ``"Fig. 5"``), or empty.

    Returns
    -------
    dict
        ``title``, ``xlabel``, ``ylabel``, ``panels`` (labels), ``x`` (s), ``y`` (one list per
        panel), ``drawstyle`` (``"steps-post"`` for the D/A's hold), ``limits`` (horizontal
        lines: ±full scale for the D/A), ``degrees`` (a second axis in deg), ``shown``
        (format, profile, payload).
    """
    if kind not in KINDS:
        raise ValueError(f"kind: must be one of {', '.join(KINDS)} (got {kind!r})")
    title, ylabel, panels, degrees = KINDS[kind]
    shown = _shown(trace)
    x, drawstyle, limits = trace.t, "default", []
    if kind == "desired":
        y = trace.qd
    elif kind == "errors":
        y = trace.error
    elif kind == "sliding":
        y = trace.s
    else:
        x, y = _dac_staircase(trace)
        drawstyle = "steps-post"
        full = _dac_full_scale(trace)
        limits = [] if full is None else [-full, full]
    head = f"{title} ({fig})" if fig else title
    return {
        "title": (f"{head}\n{shown['arith']}, {shown['profile']} code profile, "
                  f"payload {shown['payload_kg']:g} kg"),
        "xlabel": "time (s)" + (": D/A writes at t_k + cycles/f_clk" if kind == "control" else ""),
        "ylabel": ylabel, "panels": list(panels),
        "x": np.asarray(x, float).tolist(),
        "y": [np.asarray(y[:, j], float).tolist() for j in range(2)],
        "drawstyle": drawstyle, "limits": limits, "degrees": degrees, "shown": shown,
    }


def _render(data):
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.4), sharex=True)
    for j, ax in enumerate(axes):
        ax.plot(data["x"], data["y"][j], lw=1.0, drawstyle=data["drawstyle"])
        for level in data["limits"]:
            ax.axhline(level, color="tab:red", ls="--", lw=0.8)
        if data["limits"]:
            top = max(abs(v) for v in data["limits"])
            ax.text(0.99, 0.97, f"±{top:g} V full scale", transform=ax.transAxes,
                    ha="right", va="top", fontsize=8, color="tab:red")
        ax.set_ylabel(f"{data['panels'][j]}\n{data['ylabel']}")
        if data["degrees"]:
            ax.secondary_yaxis("right", functions=(np.degrees, np.radians)).set_ylabel("deg")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(data["xlabel"])
    axes[0].set_title(data["title"], fontsize=10)
    fig.tight_layout()
    return fig


def draw(data: dict, path):
    """Draw :func:`figure_data`'s ``data`` into the PNG ``path``; returns ``path``."""
    fig = _render(data)
    try:
        fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path


def svg(data: dict) -> str:
    """:func:`figure_data`'s ``data`` drawn as SVG text (for a page that must carry its
    figures inline)."""
    return svg_of(_render(data))


def svg_of(fig) -> str:
    """The matplotlib figure ``fig`` as SVG text (the figure is closed)."""
    out = io.StringIO()
    try:
        fig.savefig(out, format="svg")
    finally:
        plt.close(fig)
    text = out.getvalue()
    return text[text.index("<svg"):]            # the XML prolog does not belong in HTML


def write_data(figures: dict, out_dir) -> str:
    """Write ``{png name: figure data}`` to ``out_dir/figures.json``; returns its path."""
    path = os.path.join(out_dir, DATA_FILE)
    with open(path, "w") as f:
        json.dump(figures, f, indent=1, sort_keys=True)
        f.write("\n")
    return path


def load_data(path) -> dict:
    """``{png name: figure data}`` from a ``figures.json``."""
    with open(path) as f:
        return json.load(f)


def _draw_all(figures: dict, out_dir) -> list:
    paths = [draw(data, os.path.join(out_dir, name)) for name, data in figures.items()]
    return paths + [write_data(figures, out_dir)]


def desired(trace, path):
    """Fig. 4: desired trajectories (rad)."""
    return draw(figure_data(trace, "desired", "Fig. 4"), path)


def errors(trace, path, fig="Fig. 5"):
    """Figs. 5/8: tracking errors q − q_d (rad, and deg on the right)."""
    return draw(figure_data(trace, "errors", fig), path)


def control(trace, path, fig="Fig. 6"):
    """Figs. 6/9: the D/A output voltages as held, with the full-scale limits."""
    return draw(figure_data(trace, "control", fig), path)


def sliding(trace, path, fig="Fig. 7"):
    """Fig. 7: sliding variables s1, s2 (rad/s)."""
    return draw(figure_data(trace, "sliding", fig), path)


def run_figures(trace, out_dir):
    """The four figures of one run and their ``figures.json``; returns the paths."""
    return _draw_all({name: figure_data(trace, kind) for name, kind in _RUN.items()}, out_dir)


def paper_figure_data(loaded, unloaded) -> dict:
    """``{png name: figure data}`` of Figs. 4-9 from a run with the load and one without."""
    runs = {"loaded": loaded, "unloaded": unloaded}
    return {name: figure_data(runs[run], kind, fig) for name, (kind, run, fig) in PAPER.items()}


def paper_figures(loaded, unloaded, out_dir):
    """Figs. 4-9 from a run with the load and one without, and their ``figures.json``."""
    return _draw_all(paper_figure_data(loaded, unloaded), out_dir)
