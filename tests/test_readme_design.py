"""The fixed-point design table (docs/explanation/fixed-point-design.md), re-measured by the commands it names.

Runs are deterministic, so a figure that differs from its command's output is stale
text: each row's value is rebuilt from the JSON its command writes and compared with the
row on the page.  When one fails, rerun the command and copy its figure in.
"""
import json
import re
import shlex
from pathlib import Path

import pytest

import pages

from smc68k.tools.cli.entry import main

SECTION = "## Fixed-point design: proved ranges, a round-off bound, each value's share, word lengths"


def rows() -> dict:
    """``{figure: (value, command argv)}`` of the section's table."""
    lines = pages.text().splitlines()
    start = lines.index(SECTION)
    out = {}
    for line in lines[start + 1:]:
        if line.startswith("#"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("|") and len(cells) == 3 and cells[2].startswith("`smc68k"):
            out[cells[0]] = (cells[1], shlex.split(cells[2].strip("`"))[1:])
    return out


ROWS = rows()
_DOCS = {}


def _doc(argv, tmp_path_factory):
    key = tuple(argv)
    if key not in _DOCS:
        out = tmp_path_factory.mktemp("design") / "s.json"
        assert main(argv + ["--out", str(out)]) == 0, argv
        _DOCS[key] = json.loads(out.read_text())
    return _DOCS[key]


def _seen(doc):
    return max(r["max_abs_dac_delta"] for r in doc["runs"])


def _proved(doc):
    values = [v for v in doc["values"] if v["kind"] != "const"]
    n = sum(v["proved_range"] is not None for v in values)
    inside = " (every logged range inside)" if doc["logged_inside_proved"] else ""
    return f"{n} of {len(values)}{inside}"


def _bound(doc):
    b = doc["dac_error_bound_codes"]
    if b is None:
        return "none: the divisor of Eq. 36 within its round-off of 0" if "divisor" in \
            doc["dac_error_bound_reason"] else doc["dac_error_bound_reason"]
    return f"{b:,} codes ({_seen(doc)} seen)"


def _words(doc):
    o, w = doc["optimize"], doc["scaling"]["words"]
    return (f"{o['chosen']['words32']} of {len(w)} values in 32 bits, "
            f"{o['chosen']['cycles']:,} cycles (all 32 bits: {o['all_32_bit']['cycles']:,})")


def _rank(i):
    def shown(doc):
        c = doc["contributions"][i]
        return f"{c['line']}`, Q{c['word_bits']}.{c['frac_bits']}: {c['dac_codes']} codes"
    return shown


FIGURES = {
    "values with a proved range, joints' travel": _proved,
    "D/A round-off bound, joints' travel": _bound,
    "D/A round-off bound, envelope 0.05 rad, 0.3 rad/s": _bound,
    "D/A round-off bound, logged proposal": _bound,
    "word lengths under 0.01 rad": _words,
    "value that matters most": _rank(0),
    "second": _rank(1),
    "third": _rank(2),
}


def test_every_row_is_checked():
    assert set(ROWS) == set(FIGURES)


@pytest.mark.parametrize("figure", sorted(FIGURES))
def test_the_figure_is_what_its_command_writes(figure, tmp_path_factory):
    shown, argv = ROWS[figure]
    got = FIGURES[figure](_doc(argv, tmp_path_factory))
    if figure in ("value that matters most", "second", "third"):
        assert shown.endswith(got.split("`, ", 1)[1]) and got.split("`")[0] in shown, (shown, got)
    else:
        assert got == shown, (shown, got)
