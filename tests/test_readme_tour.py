"""The README's tour, run end to end: every command in it runs and exits as the README says,
and writes nowhere git would see.

The commands are read from README.md itself (the block under "A ten-line tour") and from
the documentation's tour (docs/tour.md, "A short tour"), so the tour cannot go stale;
each runs in-process (tools.cli.entry.main) in a scratch folder, with the user's data
directory there too (``smc68k calibrate`` writes into it).  Each command's
output folder or file (its ``--out``, given or the command's default) must be one the
repository's .gitignore ignores, or a temporary one: the tour leaves ``git status`` clean.
"""
import re
import shlex
import tempfile
from pathlib import Path

import pytest

from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.commands import COMMANDS
from smc68k.tools.cli.entry import main
from smc68k.tools.cli.options import OneLineParser

README = Path(__file__).resolve().parents[1] / "README.md"
TOUR = README.parent / "docs" / "tour.md"
GITIGNORE = README.parent / ".gitignore"
# commands the README says fail on purpose, and their exit status
EXPECTED = {"run --arith ieee32 --check": 1, "budget --arith ieee32 --format markdown": 1}
NEEDS_ISS = ("calibrate", "verify-ffp", "verify-step")


def tour():
    """The commands of the README's ten-line tour, then of the documentation's tour."""
    out = []
    for page, heading in ((README, "A ten-line tour"), (TOUR, "A short tour")):
        block = re.search(rf"## {heading}\n+```\n(.*?)```", page.read_text(), re.S).group(1)
        for line in block.splitlines():
            cmd = line.split("#", 1)[0].strip()
            if cmd.startswith("smc68k "):
                out.append(shlex.split(cmd)[1:])
    return out


def test_the_tour_is_read_from_the_readme():
    commands = [" ".join(c) for c in tour()]
    assert len(commands) >= 15 and "run" in commands and "budget --trace out/trace.npz" in commands


@pytest.mark.parametrize("argv", tour(), ids=lambda a: " ".join(a))
def test_every_tour_command_runs(argv, tmp_path_factory, monkeypatch, capsys):
    if argv[0] in NEEDS_ISS or argv[0] == "rom" or "--engine" in argv:
        reason = toolchain.missing()
        if reason:
            pytest.skip(f"needs the instruction-level 68000: {reason}")
    if "ieee32" in argv:
        reason = toolchain.missing(machine=False)
        if reason:
            pytest.skip(f"ieee32 runs libgcc's code: {reason}")
    folder = tmp_path_factory.getbasetemp() / "tour"        # one folder: run --out feeds budget --trace
    folder.mkdir(exist_ok=True)
    monkeypatch.chdir(folder)
    monkeypatch.setenv("XDG_DATA_HOME", str(folder / "data"))
    if argv[0] == "bench":
        argv = argv + ["--duration", "4", "--repeats", "1"]     # the figures, not their precision
    rc = main(argv)
    cap = capsys.readouterr()
    assert rc == EXPECTED.get(" ".join(argv), 0), cap.err
    assert "Traceback" not in cap.err
    assert cap.out.strip(), "printed nothing"


def ignored_at_the_top() -> set:
    """The names .gitignore ignores at the repository's top (its entries ``/out/``,
    ``/scaling.json``): the only places a command run there may write."""
    return {line.strip().strip("/") for line in GITIGNORE.read_text().splitlines()
            if line.startswith("/")}


def outputs(argv) -> list:
    """What a command writes: its ``--out`` as given, or the command's default (none for
    a command without one, or whose default is the user's data folder)."""
    parser = OneLineParser(prog=f"smc68k {argv[0]}")
    COMMANDS[argv[0]].add_args(parser)
    out = getattr(parser.parse_args(argv[1:]), "out", None)
    return [] if out is None else [Path(out)]


@pytest.mark.parametrize("argv", tour(), ids=lambda a: " ".join(a))
def test_every_tour_output_is_ignored_by_git_or_temporary(argv):
    ignored = ignored_at_the_top()
    for path in outputs(argv):
        if path.is_absolute():
            assert path.resolve().is_relative_to(Path(tempfile.gettempdir()).resolve()), path
        else:
            assert path.parts and path.parts[0] in ignored, (
                f"smc68k {' '.join(argv)} writes {path}, which .gitignore does not ignore")


def test_the_check_sees_a_tracked_folder():
    """The tour's old ``figures --out docs/`` (tracked pictures) and ``rom --out rom/``
    are what the check must catch; the defaults of the commands that have one are ignored."""
    ignored = ignored_at_the_top()
    assert outputs(["figures", "--out", "docs/"])[0].parts[0] not in ignored
    assert outputs(["rom", "--out", "rom/"])[0].parts[0] not in ignored
    for command in ("figures", "scale", "quantization", "reproduces"):
        assert outputs([command])[0].parts[0] in ignored, command
