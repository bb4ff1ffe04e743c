"""The results tables of docs/results.md, rerun row by row by the commands they name.

Each row of the paper's law per format, of the PD baseline and of the world options is
one ``smc68k run --json``; a figure on the page must be what the run gives, at the digits
the page shows (runs are deterministic, so a difference is stale text).  When one fails,
rerun the row's command and copy its figures in.
"""
import json
import re
import shlex

import pytest

import pages
from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.entry import main


def _rows(title: str) -> list:
    return pages.table_rows(pages.section(title))


same, _pairs = pages.same, pages.pairs


def _run(argv, capsys) -> dict:
    capsys.readouterr()
    main(argv + ["--json"])
    return json.loads(capsys.readouterr().out)


def _check_common(row, s, errors_at=0):
    e, rms, volts, chat = row[errors_at:errors_at + 4]
    assert _pairs(e, s["max_error_rad"]), ("max |e|", e, s["max_error_rad"])
    assert _pairs(rms, s["rms_error_rad"]), ("RMS", rms, s["rms_error_rad"])
    assert _pairs(volts, s["max_abs_volts"]), ("volts", volts, s["max_abs_volts"])
    assert _pairs(chat, s["chattering_codes"]), ("chattering", chat, s["chattering_codes"])


def _check_cycles(cycles, overruns, s):
    if cycles == "0":
        assert s["cycles"]["max"] == 0
    else:
        mean, peak = re.match(r"([\d,]+) \(([\d,]+)\)", cycles).groups()
        assert same(mean, s["cycles"]["mean"]) and same(peak, s["cycles"]["max"]), cycles
    of = re.match(r"([\d,]+) of ([\d,]+)", overruns)
    if of:
        assert (s["overruns"], s["steps"]) == tuple(int(x.replace(",", "")) for x in of.groups())
    else:
        assert s["overruns"] == int(overruns.replace(",", ""))


def _format_args(arith: str, payload: str) -> list:
    arith = arith.rstrip("\\*")
    if arith == "ieee32" and toolchain.missing(machine=False):
        pytest.skip(f"ieee32 runs libgcc's code: {toolchain.missing(machine=False)}")
    return ["--arith", arith] + (["--no-load"] if payload == "0 kg" else [])


LAW = _rows("## Results")
PD = _rows("### The PD baseline beside the paper's law")
WORLD = _rows("### The drives' electrics and a controller whose model is not the plant")


def test_the_tables_are_found():
    assert len(LAW) == 8 and len(PD) == 8 and len(WORLD) >= 10


@pytest.mark.parametrize("row", LAW, ids=lambda r: f"{r[0]} {r[1]}")
def test_the_law_per_format(row, capsys):
    s = _run(["run"] + _format_args(row[0], row[1]), capsys)
    _check_common(row, s, 2)
    _check_cycles(row[6], row[7], s)


@pytest.mark.parametrize("row", PD, ids=lambda r: f"{r[0]} {r[1]}")
def test_the_pd_baseline_per_format(row, capsys):
    s = _run(["run", "--firmware", "pd"] + _format_args(row[0], row[1]), capsys)
    _check_common(row, s, 2)
    _check_cycles(row[6], row[7], s)


@pytest.mark.parametrize("row", WORLD, ids=lambda r: r[0])
def test_the_world_options(row, capsys):
    options = [] if row[0] == "(none)" else shlex.split(row[0].strip("`"))
    s = _run(["run"] + options, capsys)
    _check_common(row, s, 1)
