"""Bad files and odd callers get one line and exit 2; a closed pipe ends the output quietly.

A saved trace that is truncated, damaged (a CRC error), empty, a lone ``.npy`` renamed
``.npz``, or random bytes: ``budget --trace`` and ``listing --trace`` name the option and
the file in one line, exit 2, no traceback (and numpy's advice about pickles is not
passed on).  A ``--firmware`` that is a callable but no firmware (``os:getcwd``,
``operator:add``) likewise.  ``smc68k listing ... | head -1``: no traceback, the status
of a closed pipe.
"""
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace, TraceFileError
from smc68k.tools.cli.entry import PIPE_CLOSED, main


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    path = tmp_path_factory.mktemp("trace") / "trace.npz"
    simulate(Config(scenario=Scenario(duration_s=0.1))).save(path)
    return path


def _damaged(saved, tmp_path, kind):
    data = saved.read_bytes()
    path = tmp_path / ("t.npz")
    if kind == "truncated":
        path.write_bytes(data[:len(data) // 2])
    elif kind == "crc":
        b = bytearray(data)
        i = data.index(b"ticks.npy") + 200             # inside the first member's data
        b[i] ^= 0xFF
        path.write_bytes(bytes(b))
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "npy":
        np.save(tmp_path / "a.npy", np.arange(4))
        path.write_bytes((tmp_path / "a.npy").read_bytes())
    else:
        path.write_bytes(np.random.default_rng(1).bytes(4096))
    return path


KINDS = ["truncated", "crc", "empty", "npy", "random"]


@pytest.mark.parametrize("kind", KINDS)
def test_a_bad_trace_file_is_a_trace_file_error(saved, tmp_path, kind):
    with pytest.raises(TraceFileError, match="t.npz"):
        Trace.load(_damaged(saved, tmp_path, kind))


@pytest.mark.parametrize("command", ["budget", "listing"])
@pytest.mark.parametrize("kind", KINDS)
def test_a_bad_trace_file_is_one_line_and_exit_2(saved, tmp_path, capsys, command, kind):
    path = _damaged(saved, tmp_path, kind)
    assert main([command, "--trace", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--trace" in err and str(path) in err, err
    assert "allow_pickle" not in err and "Traceback" not in err


def test_a_good_trace_still_loads(saved):
    assert len(Trace.load(saved).t) > 0


@pytest.mark.parametrize("spec", ["os:getcwd", "operator:add", "math:sqrt"])
def test_a_callable_that_is_no_firmware_is_one_line_and_exit_2(capsys, spec):
    assert main(["run", "--firmware", spec, "--duration", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--firmware" in err and spec in err, err


def test_a_closed_pipe_ends_the_output_quietly():
    cmd = [sys.executable, "-m", "smc68k", "listing", "--asm", "--format", "json",
           "--duration", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.close()                   # the reader goes away before the output is written
    err = p.stderr.read().decode()
    assert p.wait(timeout=600) == PIPE_CLOSED, err
    assert "Traceback" not in err and "BrokenPipe" not in err, err


@pytest.mark.parametrize("address", ["nonsense", "tcp://127.0.0.1", "tcp://host:99999", ""])
def test_a_malformed_scheduler_address_is_refused_at_once(address):
    from smc68k.emulator.errors import ConfigError
    from smc68k.tools.studies.sweep_cluster import scheduler_address
    with pytest.raises(ConfigError, match="--scheduler"):
        scheduler_address(address)
    assert scheduler_address("127.0.0.1:8786") == "tcp://127.0.0.1:8786"


def test_a_scheduler_that_does_not_answer_is_one_line_and_exit_2(tmp_path, capsys):
    pytest.importorskip("distributed")
    spec = tmp_path / "s.toml"
    spec.write_text('[[grid]]\nboard.dac_bits = [10, 12]\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--scheduler",
                 "tcp://127.0.0.1:1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--scheduler" in err and "127.0.0.1:1" in err, err


def test_a_huge_grid_is_refused_before_it_is_listed():
    import time
    from smc68k.emulator.errors import ConfigError
    from smc68k.tools.studies.sweep_spec import parse_spec
    grid = {f"board.dac_bits": list(range(8, 17))}
    grid.update({"board.counts_per_turn": list(range(500, 500 + 100)),
                 "scenario.payload_kg": [0.01 * k for k in range(200)],
                 "board.period_s": [0.005 + 0.0001 * k for k in range(1600)]})   # 288 M runs
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match="grid"):
        parse_spec({"grid": [grid]})
    assert time.perf_counter() - t0 < 5


def _commands():
    from smc68k.tools.cli import commands
    return sorted(commands.COMMANDS)


@pytest.mark.parametrize("command", _commands())
def test_the_help_text_shows_no_rst_literals(capsys, command):
    try:
        code = main([command, "--help"])
    except SystemExit as exc:           # argparse's way out of --help
        code = exc.code
    assert code in (0, None)
    out = capsys.readouterr().out
    assert "``" not in out and f"smc68k {command}" in out
