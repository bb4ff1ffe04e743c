"""``smc68k bench --sweep`` runs end to end on tiny numbers and prints every figure it
promises (its values are benchmarks, not tested)."""
import pytest

from smc68k.emulator import formats
from smc68k.tools.cli.entry import main

pytest.importorskip("dask.distributed")


def test_the_sweep_benchmark_prints_its_figures(capsys):
    assert main(["bench", "--sweep", "--sweep-runs", "4", "--sweep-format-runs", "1"]) == 0
    out = capsys.readouterr().out
    for name in formats.names():
        assert any(line.split()[:1] == [name] for line in out.splitlines()), name
    assert "2 workers / 1 worker (runs per second)" in out and "target >= 1.8" in out
    assert "overhead per task, 1 worker against the bare loop" in out and "target <= 5 %" in out


@pytest.mark.parametrize("option", ["--sweep-runs", "--sweep-format-runs"])
def test_refuses_no_runs(option, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bench", "--sweep", option, "0"])
    assert exc.value.code == 2 and option in capsys.readouterr().err
