"""Figures the README and the documentation state, re-measured by the commands that make them.

Runs are deterministic, so a figure that differs from its command's output is stale
text.  The cheap ones are rerun here and read out of the pages themselves (tests/pages.py): every row of
``smc68k budget --sensitivity``'s table (the rows' own markdown), the FFP rows of the
"faster loop" table (``smc68k run --factored --trajectory-table --period P --json``)
and the EPROM image's sizes (``smc68k rom``).  When one fails, rerun the command the
README names and copy its figures in.
"""
import json
import re
from pathlib import Path

import pytest

import pages

from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.entry import main
from smc68k.tools.reports.sensitivity import available_ariths, measure, report, variants

TEXT = pages.text()
LINES = TEXT.splitlines()


def _section(title: str) -> list:
    """The lines of the README's section ``title`` (a heading's text), to its next heading."""
    start = LINES.index(title)
    end = next((i for i in range(start + 1, len(LINES)) if LINES[i].startswith("#")), len(LINES))
    return LINES[start + 1:end]


def _table_rows(lines, first_cell: str) -> list:
    """The cells of each markdown table row among ``lines`` whose first cell is ``first_cell``."""
    rows = [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]] for line in lines
            if line.startswith("|")]
    return [r for r in rows if r[0] == first_cell]


def _run_json(argv, capsys) -> dict:
    capsys.readouterr()
    rc = main(argv)
    out = capsys.readouterr().out
    assert rc == 0, argv
    return json.loads(out)


def _shown(shown: str, value) -> bool:
    """Whether ``value`` printed with as many decimals as ``shown`` (``43,004``, ``0.0520``)
    is ``shown``."""
    plain = shown.replace(",", "")
    decimals = len(plain.split(".")[1]) if "." in plain else 0
    return f"{value:.{decimals}f}" == plain


def test_the_budget_table_is_what_the_command_prints():
    """``smc68k budget --sensitivity --format markdown``'s table, row for row (its 100 runs
    take a few seconds once the kernels are compiled)."""
    here, left_out = available_ariths()
    rows = [line for line in report(measure(rows=variants(ariths=here))).render(
        "markdown").splitlines() if line.startswith("| ") and not line.startswith("| runtime")]
    in_readme = [line for line in _section("## Does the paper's step fit 15 ms at 8 MHz?")
                 if line.startswith("| ") and not line.startswith("| runtime")]
    stale = [r for r in rows if r not in in_readme]
    assert not stale, "README's budget table, now:\n" + "\n".join(stale)
    if not left_out:            # and no row the command no longer prints
        assert len(rows) == len(in_readme) == len(variants())


FASTER = _table_rows(_section("### A faster loop where the step fits"), "ffp")


@pytest.mark.parametrize("row", FASTER, ids=[r[1] for r in FASTER])
def test_the_faster_loops_ffp_rows_are_what_the_command_prints(row, capsys):
    """Each FFP row of the "faster loop" table: its errors, chattering, largest step and
    overruns, from ``smc68k run --factored --trajectory-table --period P --arith ffp --json``."""
    arith, period, max_e, rms_e, chatter, cycles_max, overruns = row
    period_s = float(period.removesuffix(" ms")) / 1e3
    s = _run_json(["run", "--factored", "--trajectory-table", "--period", f"{period_s:g}",
                   "--arith", arith, "--json"], capsys)
    now = {"max |e|": s["max_error_rad"], "RMS e": s["rms_error_rad"],
           "chattering": s["chattering_codes"], "cycles max": [s["cycles"]["max"]],
           "overruns": [s["overruns"]]}
    for (what, values), shown in zip(now.items(), (max_e, rms_e, chatter, cycles_max, overruns)):
        cells = [c.strip() for c in shown.split(", ")]
        assert len(cells) == len(values) and all(map(_shown, cells, values)), (
            f"{arith} {period}: {what} {shown} in the README, {values} now")


def test_the_faster_loop_table_has_its_ffp_rows():
    """The parser above found the table (an empty parametrization would pass unseen)."""
    assert [r[1] for r in FASTER] == ["15 ms", "10 ms", "8.5 ms"]


@pytest.mark.skipif(toolchain.missing() is not None, reason=str(toolchain.missing()))
def test_the_eproms_sizes_are_what_the_command_prints(tmp_path, capsys):
    said = re.search(r"paper's FFP firmware in the gcc profile is ([\d,]+) bytes of EPROM and "
                     r"([\d,]+) bytes of RAM", " ".join(TEXT.split()))
    assert said, "the README's sentence on the image's size"
    capsys.readouterr()
    assert main(["rom", "--out", str(tmp_path), "--format", "markdown"]) == 0
    table = capsys.readouterr().out.splitlines()
    eprom, = _table_rows(table, "EPROM")
    ram, = _table_rows(table, "RAM .data + .bss")
    assert (said.group(1), said.group(2)) == (eprom[2], ram[2])
