"""``smc68k report``: the run's page says what its summary says, and renders in a browser.

The browser is Debian's headless Chromium (installed by .ci/run); off CI the browser test
skips with that reason where it is absent.
"""
import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from smc68k.tools.cli.entry import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    assert main(["run", "--duration", "1.5", "--out", str(d)]) == 0
    assert main(["report", str(d)]) == 0
    return d


def test_the_page_says_what_the_summary_says(run_dir, capsys):
    capsys.readouterr()
    main(["run", "--duration", "1.5", "--json"])
    summary = json.loads(capsys.readouterr().out)
    text = (run_dir / "report.html").read_text()
    shown = re.search(r"id='verdict'[^>]*>verdict: ([^;<]+)", text).group(1)
    assert shown == ("ok" if summary["verdict"]["ok"] else
                     "FAILED " + ", ".join(summary["verdict"]["failed"]))
    for x in summary["max_error_rad"]:
        assert f"<td>{x:.4g}</td>" in text
    assert text.count("<svg") == 5          # errors, D/A, sliding, cycles, blocks
    assert "<script" not in text and "http://" not in text.split("<svg")[0]
    assert "src=" not in text               # nothing loaded from elsewhere


def test_a_fixed_run_shows_its_scaling(tmp_path, capsys):
    assert main(["run", "--arith", "fixed", "--duration", "0.5", "--out", str(tmp_path)]) == 0
    assert main(["report", str(tmp_path)]) == 0
    text = (tmp_path / "report.html").read_text()
    table = text[text.index("id='scaling'"):].split("</table>")[0]
    from smc68k.hostsim.trace import Trace
    values = [v for v in Trace.load(tmp_path / "trace.npz").meta["value_formats"]
              if v["kind"] != "const"]
    assert table.count("<tr>") == len(values) + 1 and len(values) > 50
    assert "<td>theta1</td><td>16</td>" in table or "<td>theta1</td><td>32</td>" in table


def test_a_float_run_has_no_scaling_table(run_dir):
    assert "id='scaling'" not in (run_dir / "report.html").read_text()


def test_a_folder_without_a_trace_is_refused(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "RUN_DIR" in err and "Traceback" not in err


@pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's headless chromium "
                                             "(apt-get install chromium)")
def test_the_page_renders_in_chromium(run_dir, tmp_path):
    shot = tmp_path / "shot.png"
    done = subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
         "--v=0", "--window-size=1200,2400", f"--screenshot={shot}",
         (run_dir / "report.html").as_uri()], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    console = [line for line in done.stderr.splitlines() if "CONSOLE" in line or "net::ERR" in line]
    assert not console, console
    from matplotlib.image import imread
    pixels = imread(shot)[..., :3]
    assert pixels.shape[0] >= 2000
    # drawn: many colours (text, the curves, the grid), not a blank page
    colours = np.unique((pixels.reshape(-1, 3) * 255).astype(np.uint8), axis=0)
    assert len(colours) > 50 and pixels.std() > 0.05
