"""Bad input at the command line: every numeric option of every command, at its extremes.

Each case either exits 2 with exactly one stderr line that names the option, or runs
(exit 0 or 1) without a traceback.  Runs are kept short by the commands' fast options;
what would run long (a huge duration, a huge sample count) must be refused up front.
"""
import re
import subprocess
import sys

import pytest

from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.entry import main

EXTREMES = ("0", "-1", "nan", "inf", "-inf", "1e-300", "1e300", "-8e6")
HUGE_INT = "999999999999"

# (command, fast options that keep a run short)
_SCENARIO_FAST = ["--duration", "0.05"]
FAST = {
    "run": ["--arith", "float64"] + _SCENARIO_FAST,
    "figures": ["--arith", "float64"] + _SCENARIO_FAST,
    "budget": ["--arith", "float64"] + _SCENARIO_FAST,
    "listing": ["--arith", "float64"] + _SCENARIO_FAST,
    "compare": _SCENARIO_FAST,
    "bench": ["--no-cli", "--repeats", "1", "--arith", "float64", "--duration", "0.05"],
    "verify-ffp": ["--samples", "1", "--routines", "neg"],
}
# numeric options: how a value is spelled for each
_SINGLE = lambda v: v  # noqa: E731
CONFIG_OPTIONS = {
    "--duration": _SINGLE, "--substeps": _SINGLE, "--period": _SINGLE, "--clock-hz": _SINGLE,
    "--counts-per-turn": _SINGLE, "--sigma-s": _SINGLE, "--sigma-d": _SINGLE, "--delta": _SINGLE,
    "--beta": _SINGLE, "--segment-times": _SINGLE,
    "--disturbance": lambda v: f"{v},0,0,0,0,0",
}
PAYLOAD_OPTIONS = {"--payload": _SINGLE, "--payload-change": lambda v: f"{v}:1",
                   "--payload-change ": lambda v: f"1:{v}"}      # the time, then the mass
VERDICT_OPTIONS = {"--max-error": _SINGLE, "--max-saturation": _SINGLE, "--max-overruns": _SINGLE}
OPTIONS = {
    "run": {**CONFIG_OPTIONS, **PAYLOAD_OPTIONS, **VERDICT_OPTIONS},
    "figures": CONFIG_OPTIONS,
    "budget": {**CONFIG_OPTIONS, **PAYLOAD_OPTIONS},
    "listing": {**CONFIG_OPTIONS, **PAYLOAD_OPTIONS},
    "compare": {**CONFIG_OPTIONS, **PAYLOAD_OPTIONS},
    "bench": {"--duration": _SINGLE, "--repeats": _SINGLE},
    "verify-ffp": {"--samples": _SINGLE, "--seed": _SINGLE},
}
ISS_MISSING = toolchain.missing(libgcc=False)


def _cases():
    for command, options in OPTIONS.items():
        for option, spell in options.items():
            for value in EXTREMES + (HUGE_INT,):
                marks = ()
                if command == "verify-ffp" and ISS_MISSING:
                    marks = pytest.mark.skip(reason=ISS_MISSING)
                yield pytest.param(command, option.strip(), spell(value),
                                   id=f"{command} {option.strip()} {spell(value)}", marks=marks)


def _without(fast, option):
    """The fast options, less the one under test."""
    out, skip = [], False
    for word in fast:
        if skip:
            skip = False
        elif word == option:
            skip = True
        else:
            out.append(word)
    return out


def _outcome(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                        # figures write to ./figures
    try:
        rc = main(argv)
    except SystemExit as exc:                          # argparse's own exit
        rc = exc.code
    return rc, capsys.readouterr()


@pytest.mark.parametrize("command, option, value", list(_cases()))
def test_extreme_value_is_refused_in_one_line_or_runs(command, option, value, capsys, tmp_path,
                                                      monkeypatch):
    argv = [command] + _without(FAST[command], option) + [option, value]
    rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    assert "Traceback" not in cap.err
    if rc == 2:
        lines = cap.err.strip().splitlines()
        assert len(lines) == 1, cap.err
        assert option in lines[0], lines[0]
    else:
        assert rc in (0, 1), (rc, cap.err)


@pytest.mark.parametrize("argv, words", [
    (["run", "--clock-hz", "1"], ["--clock-hz", "100000 to 1e+13"]),
    (["run", "--clock-hz", "30"], ["--clock-hz"]),
    (["run", "--clock-hz", "-8e6"], ["--clock-hz", "-8000000"]),
    (["run", "--period", "1e-9"], ["--period", "1e-05 to 1"]),
    (["run", "--duration", "1e9"], ["--duration", "66,666,666,667 samples", "8 GiB"]),
    (["run", "--payload", "1e6"], ["--payload", "49.7 kg"]),
    (["run", "--counts-per-turn", "1"], ["--counts-per-turn", "from 4"]),
    (["run", "--delta", "-1,2,3"], ["--delta", "delta[0]"]),
    (["run", "--max-error", "-0.1"], ["--max-error"]),
    (["figures", "--payload", "5"], ["--payload", "not used by this command"]),
    (["figures", "--no-load"], ["--no-load", "not used by this command"]),
    (["figures", "--payload-change", "1:1"], ["--payload-change", "not used"]),
    (["compare", "--arith", "ieee32"], ["--arith", "not used by this command"]),
    (["verify-ffp", "--routines", "foo"], ["--routines", "add,sub,mul", "'foo'"]),
    (["verify-ffp", "--samples", "0"], ["--samples", "1 to 1,000,000"]),
])
def test_the_issues_cases_name_the_option_and_the_range(argv, words, capsys, tmp_path,
                                                        monkeypatch):
    rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and cap.out == ""
    assert all(w in lines[0] for w in words), lines[0]


@pytest.mark.parametrize("command", ["run", "figures"])
def test_an_unwritable_output_folder_is_refused_before_the_work(command, capsys, tmp_path,
                                                                monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    argv = [command, "--arith", "float64", "--duration", "0.05", "--out", str(blocker / "sub")]
    rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and lines[0].startswith(f"smc68k {command}: error: --out")
    assert cap.out == ""


def test_version_comes_from_the_package_metadata(capsys):
    from importlib.metadata import version
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"smc68k {version('smc68k')}"


def test_bare_command_prints_the_help_and_exits_2(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: smc68k") and "verify-ffp" in err and "budget" in err


def test_each_command_offers_only_what_it_uses(capsys):
    def options(command):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        return capsys.readouterr().out
    figures, compare, run = options("figures"), options("compare"), options("run")
    assert "--payload" not in figures and "--no-load" not in figures and "--arith" in figures
    assert "--arith" not in compare and "--payload" in compare
    assert all(w in run for w in ("--payload", "--arith", "--check", "--max-error"))


def test_the_console_script_path_prints_no_traceback():
    """The real entry (``python3 -m smc68k``) on inputs that once ended in a traceback: an
    impossible clock, a run too long to hold, an output path that cannot be written."""
    for argv in (["run", "--clock-hz", "1"], ["run", "--duration", "1e9"],
                 ["run", "--out", "/proc/nope"]):
        p = subprocess.run([sys.executable, "-m", "smc68k", *argv], capture_output=True,
                           text=True, timeout=300)
        assert p.returncode == 2, (argv, p.stderr)
        assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.skipif(ISS_MISSING is not None, reason=str(ISS_MISSING))
@pytest.mark.parametrize("option, value", [("--samples", HUGE_INT), ("--seed", "-1")])
def test_verify_step_extremes(option, value, capsys, tmp_path, monkeypatch):
    argv = ["verify-step", "--samples", "1"] + [option, value]
    try:
        rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    except Exception:       # noqa: BLE001 - a traceback is the failure this test looks for
        raise AssertionError("traceback") from None
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and option in lines[0]


@pytest.mark.parametrize("command", ["figures", "rom"])
@pytest.mark.parametrize("out, in_the_way", [("afile", ""), ("afile/sub", " (in the way of 'afile/sub')")])
def test_an_output_folder_that_is_an_existing_file_is_named_as_such(command, out, in_the_way,
                                                                    capsys, tmp_path, monkeypatch):
    """Not errno's "File exists" or "Not a directory": the option, the file, that it is a file."""
    if command == "rom" and toolchain.missing():
        pytest.skip(toolchain.missing())
    (tmp_path / "afile").write_text("x")
    rc, cap = _outcome([command, "--out", out], capsys, tmp_path, monkeypatch)
    assert rc == 2 and cap.out == "" and "Traceback" not in cap.err
    assert cap.err == (f"smc68k {command}: error: --out: must be a folder to write into, not the "
                       f"existing file 'afile'{in_the_way}\n")
    assert (tmp_path / "afile").read_text() == "x"


@pytest.mark.parametrize("argv", [["run", "--payload", "-1"], ["run", "--payload", "nan"],
                                  ["run", "--payload-change", "1:-1"],
                                  ["budget", "--payload", "-0.5"]])
def test_a_payload_below_zero_is_told_the_whole_range(argv, capsys, tmp_path, monkeypatch):
    """The lower limit's message names the upper one too (it was "a finite number >= 0")."""
    rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and cap.out == "", cap.err
    assert argv[1] in lines[0] and "from 0 to 49.7 kg" in lines[0], lines[0]


@pytest.mark.parametrize("argv, allowed", [
    (["run", "--dac-bits", "40"], "from 8 to 16"),
    (["run", "--dac-bits", "12.5"], "from 8 to 16"),
    (["run", "--wait-states", "99"], "from 0 to 15"),
    (["budget", "--wait-states", "-1"], "from 0 to 15"),
    (["run", "--substeps", "0"], "from 1 to 10,000"),
    (["run", "--encoder-bits", "33"], "from 8 to 32"),
    (["run", "--logging", "65"], "from 0 to 64"),
    (["run", "--counts-per-turn", "3"], "from 4 to 35,791,394"),
    (["run", "--max-overruns", "-1"], "from 0 to"),
    (["bench", "--repeats", "0"], "from 1 to"),
    (["sweep", "spec.toml", "--workers", "0"], "from 1 to 256"),
    (["sweep", "spec.toml", "--batch", "0"], "from 1 to 10,000"),
    (["calibrate", "--seed", "-1"], "from 0 to 4,294,967,295"),
])
def test_an_integer_option_out_of_range_names_its_range(argv, allowed, capsys, tmp_path,
                                                        monkeypatch):
    """argparse's own "invalid int value" named no range."""
    option = next(w for w in argv if w.startswith("--"))
    rc, cap = _outcome(argv, capsys, tmp_path, monkeypatch)
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and cap.out == "" and "Traceback" not in cap.err
    assert option in lines[0] and f"must be an integer {allowed}" in lines[0], lines[0]


def test_a_step_longer_than_the_period_is_told_in_cycles(capsys, tmp_path, monkeypatch):
    """An FFP step of some 60,000 cycles cannot fit the 800 of a 0.1-ms period: the
    warning says so in cycles, not only through the verdict's count of overruns."""
    rc, cap = _outcome(["run", "--period", "0.0001", "--arith", "ffp", "--duration", "0.01"],
                       capsys, tmp_path, monkeypatch)
    assert rc in (0, 1) and "Traceback" not in cap.err
    warning = [w for w in cap.err.splitlines() if "cycles of the" in w]
    assert len(warning) == 1, cap.err
    assert warning[0].startswith("smc68k run: warning: a step takes ")
    assert "more than the 800 cycles of the 0.1-ms period at 8 MHz" in warning[0]
    steps = re.search(r"and ([\d,]+) at most", warning[0])
    assert steps and int(steps.group(1).replace(",", "")) > 800, warning[0]


def test_a_step_that_fits_its_period_gets_no_cycle_warning(capsys, tmp_path, monkeypatch):
    rc, cap = _outcome(["run", "--arith", "ffp", "--duration", "0.05"], capsys, tmp_path,
                       monkeypatch)
    assert rc == 0 and "cycles of the" not in cap.err, cap.err
