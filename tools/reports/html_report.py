"""``smc68k report RUN_DIR``: one run as one self-contained HTML page.

The page reads the run's saved trace (``smc68k run --out DIR`` writes ``DIR/trace.npz``)
and shows what the run's summary and budget say, in one place: the verdict and its
checks, the configuration, the tracking errors, D/A voltages and sliding variables
against time, each sample's cycles against the period with the static worst case, the
budget per firmware block, the exceptions (overflows per value) and, for a format with a
word per value (fixed point), its scaling table.  Everything is
inline (figures as SVG, one style sheet, no script, no network), so the file opens the
same anywhere, offline, and can be archived with the run.
"""
from __future__ import annotations

import html
import os

from smc68k.hostsim.trace import Trace, TraceFileError
from smc68k.hostsim.verdict import verdict
from smc68k.tools.reports import plots
from smc68k.tools.reports.budget import budget_report

__all__ = ["page", "write", "add_args", "run", "PAGE"]

#: The page's file name in the run's folder.
PAGE = "report.html"

_STYLE = """
body { font-family: sans-serif; margin: 2em auto; max-width: 60em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
.ok { color: #1a7f37; } .failed { color: #c62828; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
th { background: #f3f3f3; } td:first-child, th:first-child { text-align: left; }
figure { margin: 1em 0; } svg { max-width: 100%; height: auto; }
"""


def _e(x) -> str:
    return html.escape(str(x))


def _shown(x) -> str:
    return f"{x:.4g}" if isinstance(x, float) else str(x)


def _table(head, rows) -> str:
    out = ["<table><tr>" + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in r) + "</tr>")
    return "\n".join(out + ["</table>"])


def _cycles_figure(trace, budget) -> str:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(trace.t, trace.cycles, lw=0.9, drawstyle="steps-post", label="each sample's cycles")
    ax.axhline(budget["budget_cycles"], color="tab:red", ls="--", lw=0.9,
               label=f"period: {budget['budget_cycles']:,} cycles")
    ax.axhline(budget["wcet_cycles"], color="tab:orange", ls=":", lw=1.2,
               label=f"static worst case: {budget['wcet_cycles']:,}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("68000 cycles")
    ax.set_ylim(0, 1.1 * max(budget["budget_cycles"], budget["wcet_cycles"],
                             int(trace.cycles.max()) if trace.steps else 0, 1))
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return plots.svg_of(fig)


def _blocks_figure(budget) -> str:
    import matplotlib.pyplot as plt

    blocks = budget["blocks"]
    fig, ax = plt.subplots(figsize=(7, 0.4 * len(blocks) + 1.2))
    names = [b["name"] for b in blocks][::-1]
    ax.barh(names, [b["wcet_cycles"] for b in blocks][::-1], color="tab:orange",
            label="worst case")
    ax.barh(names, [b["mean_cycles"] for b in blocks][::-1], color="tab:blue", height=0.45,
            label="mean")
    ax.set_xlabel("cycles per sample")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    return plots.svg_of(fig)


def page(trace: Trace, title: str = "") -> str:
    """The HTML page of ``trace`` (a saved run)."""
    summary = trace.summary()
    judged = verdict(summary)
    budget = budget_report(trace=trace).data
    ok = judged["ok"]
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
             f"<title>{_e(title or 'smc68k run')}</title><style>{_STYLE}</style></head><body>",
             f"<h1>{_e(title or 'smc68k run')}</h1>",
             f"<p id='verdict' class='{'ok' if ok else 'failed'}'>verdict: "
             f"{'ok' if ok else 'FAILED ' + ', '.join(judged['failed'])}; status "
             f"{_e(summary['status'])}</p>"]
    parts.append(_table(["check", "ok", "value", "limit"],
                        [[name, "yes" if c["ok"] else "NO", _shown(c.get("value")),
                          _shown(c.get("limit"))] for name, c in judged["checks"].items()]))
    parts.append("<h2>Configuration</h2>")
    config = {k: summary[k] for k in ("arith", "firmware", "payload_kg", "speed_estimate")}
    config.update({f"board.{k}": v for k, v in (summary.get("board") or {}).items()})
    config["code profile"] = budget["code_profile"]
    if budget.get("arith_description"):
        config["number format"] = budget["arith_description"]
    parts.append(_table(["setting", "value"], [[k, v] for k, v in config.items()]))
    parts.append("<h2>Tracking</h2>")
    parts.append(_table(["", "joint 1", "joint 2"], [
        [name, *(f"{x:.4g}" for x in summary[key])] for name, key in (
            ("max |e| after the transient (rad)", "max_error_rad"),
            ("RMS e after the transient (rad)", "rms_error_rad"),
            ("max |e| over the run (rad)", "max_error_rad_whole_run"),
            ("max |D/A| (V)", "max_abs_volts"),
            ("D/A saturations (samples)", "dac_saturations"),
            ("chattering (codes per sample)", "chattering_codes"))]))
    for kind in ("errors", "control", "sliding"):
        parts.append(f"<figure id='fig-{kind}'>{plots.svg(plots.figure_data(trace, kind))}"
                     f"</figure>")
    parts.append("<h2>Timing</h2>")
    obs = budget["observed"]
    parts.append(_table(["", "cycles", "of the period"], [
        ["period (clock × period)", f"{budget['budget_cycles']:,}", "100 %"],
        ["static worst case", f"{budget['wcet_cycles']:,}",
         f"{100 * budget['utilization']:.1f} %"],
        ["observed mean", f"{obs['mean']:,.0f}",
         f"{100 * obs['mean'] / budget['budget_cycles']:.1f} %"],
        ["observed max", f"{obs['max']:,}",
         f"{100 * obs['max'] / budget['budget_cycles']:.1f} %"],
        ["overruns (samples)", f"{summary['overruns']:,}", ""]]))
    parts.append(f"<figure id='fig-cycles'>{_cycles_figure(trace, budget)}</figure>")
    parts.append(f"<figure id='fig-blocks'>{_blocks_figure(budget)}</figure>")
    parts.append(_table(["block", "ops", "runtime calls", "worst case", "mean"],
                        [[b["name"], b["ops"], b["calls"], f"{b['wcet_cycles']:,}",
                          f"{b['mean_cycles']:,.0f}"] for b in budget["blocks"]]))
    parts.append("<h2>Exceptions</h2>")
    exc = summary["exceptions"]
    parts.append(_table(["exception", "events"], [[k, v] for k, v in exc.items()]))
    by_value = summary.get("overflows_by_value") or {}
    if by_value:
        parts.append(_table(["value", "overflows"],
                            sorted(by_value.items(), key=lambda kv: -kv[1])))
    else:
        parts.append("<p id='no-overflows'>no value overflowed</p>")
    formats_of = trace.meta.get("value_formats")
    if formats_of:
        parts.append("<h2 id='scaling'>Scaling</h2>")
        shown = [v for v in formats_of if v.get("kind") != "const"]
        parts.append(_table(["value", "word bits", "fraction bits", "rounding", "overflow",
                             "overflows"],
                            [[v["name"], v["word_bits"], v["frac_bits"], v["rounding"],
                              v["overflow"], by_value.get(v["name"], 0)] for v in shown]))
    parts.append("</body></html>")
    return "\n".join(parts)


def write(run_dir, out=None) -> str:
    """Write the page of ``run_dir/trace.npz`` to ``out`` (default ``run_dir/report.html``);
    returns its path."""
    trace = Trace.load(os.path.join(run_dir, "trace.npz"))
    path = out or os.path.join(run_dir, PAGE)
    text = page(trace, f"smc68k run: {trace.meta.get('firmware')}, {trace.meta.get('arith')}, "
                       f"payload {trace.meta.get('payload_kg'):g} kg")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def add_args(p) -> None:
    """The options of ``smc68k report``."""
    p.add_argument("run_dir", metavar="RUN_DIR",
                   help="a run's folder (smc68k run --out RUN_DIR wrote RUN_DIR/trace.npz)")
    p.add_argument("--out", "-o", default=None, metavar="FILE",
                   help=f"the page to write (default RUN_DIR/{PAGE})")


def run(args) -> int:
    """``smc68k report``: write the page; 0 on success."""
    from smc68k.emulator.errors import ConfigError
    from smc68k.tools.cli.paths import readable_file, writable_file

    trace_path = os.path.join(args.run_dir, "trace.npz")
    readable_file(trace_path, "RUN_DIR")
    writable_file(args.out or os.path.join(args.run_dir, PAGE), "--out")
    try:
        path = write(args.run_dir, args.out)
    except TraceFileError as exc:
        raise ConfigError("RUN_DIR", "a folder smc68k run --out wrote (its trace.npz)",
                          str(exc)) from None
    print(f"wrote {path}")
    return 0

