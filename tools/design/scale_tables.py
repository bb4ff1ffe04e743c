"""What ``smc68k scale`` prints, and the picture of its word-length front.

:func:`print_report` reads the JSON document of :func:`hostsim.scaling.report` (with the
static analysis, the round-off bound, the search and the contributions where the
command added them); :func:`plot_front` draws a search's points and front.
"""
from __future__ import annotations

__all__ = ["print_report", "plot_front", "CONTRIBUTIONS_SHOWN"]

#: Rows of the ranked contributions table printed (the JSON holds them all).
CONTRIBUTIONS_SHOWN = 15


def _range(r) -> str:
    return "-" if r is None else f"[{r[0]:.4g}, {r[1]:.4g}]"


def _values(doc, out) -> None:
    static = "proved_share" in doc
    head = (f"{'value':30s} {'kind':6s} {'logged range':>21s} "
            + (f"{'proved range':>21s} {'bits':>5s} " if static else "")
            + f"{'Q':>6s} {'sat':>3s} {'ovf':>4s} {'max err':>9s} {'bound':>9s}  why")
    print(head, file=out)
    for v in doc["values"]:
        if v["kind"] == "const" and v["word_bits"] == 16:
            continue
        q = f"{v['word_bits']}.{v['frac_bits']}"
        row = f"{v['name'][:30]:30s} {v['kind']:6s} {_range(v['logged_range']):>21s} "
        if static:
            bits = "-" if v.get("margin_bits") is None else f"{v['margin_bits']:.1f}"
            row += f"{_range(v.get('proved_range')):>21s} {bits:>5s} "
        b = v.get("error_bound")
        row += (f"{q:>6s} {'yes' if v['saturates'] else 'no':>3s} {v['overflows']:4d} "
                f"{v['max_error']:9.3g} {'-' if b is None else format(b, '9.3g'):>9s}  "
                f"{v['why'] or v.get('unproved_reason') or ''}")
        print(row, file=out)
    words = [v["word_bits"] for v in doc["values"]]
    print(f"word lengths: {words.count(16)} values of 16 bits, {words.count(32)} of 32 "
          f"(constants of 16 bits not listed)", file=out)


def _static(doc, out) -> None:
    values = [v for v in doc["values"] if v["kind"] != "const"]
    proved = [v for v in values if v.get("proved_range") is not None]
    print(f"proved ranges: {len(proved)} of {len(values)} values "
          f"({doc['proved_share']:.0%} of all real values); every logged range inside its "
          f"proved one: {'yes' if doc['logged_inside_proved'] else 'NO'}", file=out)
    for note in doc["input_bounds"]:
        print(f"  assuming {note}", file=out)
    for v in values:
        if v.get("proved_range") is None:
            print(f"  unproved {v['name']} ({v['line']}): {v['unproved_reason']}", file=out)


def _bound(doc, out) -> None:
    codes = doc.get("dac_error_bound_codes")
    observed = max((r["max_abs_dac_delta"] for r in doc["runs"]), default=0)
    if codes is None:
        print(f"round-off bound of the D/A codes: none ({doc['dac_error_bound_reason']}); "
              f"observed open loop {observed} codes", file=out)
    else:
        print(f"round-off bound of the D/A codes against float64 on the same port readings: "
              f"{codes} codes (observed open loop: {observed})", file=out)


def _contributions(doc, out) -> None:
    ranked = doc["contributions"]
    delay_ms = doc["contributions_delay_s"] * 1e3
    print(f"each value quantized alone, the rest float64 (delay {delay_ms:.2f} ms): "
          f"{len(ranked)} values, ranked by the open-loop D/A codes", file=out)
    print(f"{'#':>3s} {'value':30s} {'line':28s} {'Q':>6s} {'D/A':>5s} {'d max|e|':>10s} "
          f"{'d RMS e':>10s} {'d chatter':>9s}", file=out)
    for i, c in enumerate(ranked[:CONTRIBUTIONS_SHOWN], 1):
        name = "(a result)" if c["name"].startswith("value@") else c["name"]
        print(f"{i:3d} {name[:30]:30s} {c['line'][:28]:28s} "
              f"{c['word_bits']}.{c['frac_bits']:<3d} {c['dac_codes']:5d} "
              f"{c['max_error_rad']:+10.2e} {c['rms_error_rad']:+10.2e} "
              f"{c['chattering_codes']:+9.2f}", file=out)
    if len(ranked) > CONTRIBUTIONS_SHOWN:
        print(f"    ... {len(ranked) - CONTRIBUTIONS_SHOWN} more in the JSON", file=out)


def _optimize(doc, out) -> None:
    o = doc["optimize"]
    c, s = o["chosen"], o["all_32_bit"]
    print(f"word lengths under a tolerance of {o['tolerance_rad']:g} rad: {len(o['points'])} "
          f"scalings run; chosen: {c['words32']} values of 32 bits, static worst case "
          f"{c['cycles']:,} cycles (every value 32 bits: {s['cycles']:,}), max |e| "
          f"{c['excess_rad']:+.2e} rad from float64's with the same delay", file=out)
    print("front (cycles, max |e| - float64's):", file=out)
    for p in o["front"]:
        print(f"  {p['cycles']:8,d}  {p['excess_rad']:+.2e}  ({p['words32']} of 32 bits)",
              file=out)
    print(f"front's picture: {o['plot']}", file=out)


def print_report(doc, out) -> None:
    """The document of ``smc68k scale`` as text on ``out``."""
    _values(doc, out)
    for r in doc["runs"]:
        print(f"payload {r['payload_kg']:g} kg: overflows {r['overflows']}, max |dD/A| "
              f"{r['max_abs_dac_delta']} codes, tracking RMS {r['tracking_rms_rad']} rad "
              f"(float64 {r['float64_tracking_rms_rad']})", file=out)
    if "proved_share" in doc:
        _static(doc, out)
    if "dac_error_bound_codes" in doc:
        _bound(doc, out)
    if "optimize" in doc:
        _optimize(doc, out)
    if "contributions" in doc:
        _contributions(doc, out)


def plot_front(search, path) -> None:
    """A PNG of ``search``'s points (kept and rejected), its front and its choice."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2))
    pts = search.points
    for kept, colour, label in ((False, "0.7", "tried"), (True, "C0", "kept by the search")):
        xs = [p.cycles for p in pts if p.kept == kept]
        ys = [p.excess_rad * 1e3 for p in pts if p.kept == kept]
        ax.scatter(xs, ys, s=10, color=colour, label=label)
    front = search.front
    ax.step([p.cycles for p in front], [p.excess_rad * 1e3 for p in front], where="post",
            color="C1", label="front")
    ax.scatter([search.chosen.cycles], [search.chosen.excess_rad * 1e3], s=60, marker="*",
               color="C3", label="chosen", zorder=3)
    ax.axhline(search.tolerance * 1e3, color="C3", linestyle="--", linewidth=0.8,
               label="tolerance")
    ax.set_xlabel("static worst case of the step (cycles)")
    ax.set_ylabel("max |e| − float64's, same delay (mrad)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
