"""The proved worst cases on the EPROM page, rebuilt by the commands the page names.

Each row: ``smc68k rom --arith A --out DIR``, then ``smc68k wcet DIR/firmware.elf --entry
step --format json``; the bound must be the page's, and at least the observed maximum
beside it.
"""
import json
import re

import pytest

import pages
from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.entry import main

LINES = pages.text().splitlines()
START = LINES.index("## A worst case proved from the image")
END = next(i for i in range(START + 1, len(LINES) + 1) if i == len(LINES) or LINES[i].startswith("#"))
ROWS = [[c.strip() for c in line.strip("|").split("|")] for line in LINES[START:END]
        if re.match(r"\| (ffp|fixed|ieee32) \|", line)]


def test_the_rows_are_found():
    assert [r[0] for r in ROWS] == ["ffp", "fixed", "ieee32"]


@pytest.mark.skipif(bool(toolchain.missing(machine=False)),
                    reason=f"needs the m68k toolchain: {toolchain.missing(machine=False)}")
@pytest.mark.parametrize("row", ROWS, ids=lambda r: r[0])
def test_the_bound_is_what_wcet_says(row, tmp_path, capsys):
    arith, bound, observed = row[0], int(row[1].replace(",", "")), int(row[2].replace(",", ""))
    assert main(["rom", "--arith", arith, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert main(["wcet", str(tmp_path / "firmware.elf"), "--entry", "step",
                 "--format", "json"]) == 0
    got = json.loads(capsys.readouterr().out)["wcet_clocks"]
    assert got == bound and got >= observed
