"""The figures (tools.reports.plots): what they show, and docs/figures.json against a fresh run."""
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from smc68k.emulator.peripherals import BoardConfig
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate
from smc68k.tools.reports import plots

DOCS = Path(__file__).resolve().parents[1] / "docs"


def paper_runs(cfg=Config()):
    """The two runs of ``smc68k figures`` on its defaults: with the 2-kg load and without."""
    return tuple(simulate(replace(cfg, scenario=replace(cfg.scenario, payload_kg=kg)))
                 for kg in (2.0, 0.0))


@pytest.fixture(scope="module")
def short_run():
    return simulate(Config(board=BoardConfig(dac_volts=5.0),
                           scenario=Scenario(duration_s=0.3, payload_kg=0.0)))


def assert_same_figure(name, got, want):
    assert set(got) == set(want), name
    for key in got:
        if key in ("x", "y"):
            np.testing.assert_allclose(np.asarray(got[key]), np.asarray(want[key]),
                                       rtol=1e-9, atol=1e-12, err_msg=f"{name}: {key}")
        else:
            assert got[key] == want[key], (name, key)


def test_docs_figure_data_is_what_a_fresh_run_draws():
    """Fails when docs/ is stale: regenerate with ``smc68k figures --out docs/``."""
    path = DOCS / plots.DATA_FILE
    assert path.exists(), f"{path} missing: run `smc68k figures --out docs/`"
    committed = plots.load_data(path)
    fresh = json.loads(json.dumps(plots.paper_figure_data(*paper_runs())))
    assert sorted(committed) == sorted(plots.PAPER)
    for name in plots.PAPER:
        assert_same_figure(name, fresh[name], committed[name])


def test_control_is_the_held_dac_output_with_full_scale_lines(short_run):
    data = plots.figure_data(short_run, "control", "Fig. 9")
    assert data["drawstyle"] == "steps-post"
    assert data["limits"] == [-5.0, 5.0]                 # the run's D/A full scale, not 10 V
    writes = short_run.t + short_run.cycles / short_run.meta["clock_hz"]
    np.testing.assert_array_equal(data["x"][1:], writes)  # steps at the write instants
    assert data["x"][0] == 0.0 and data["y"][0][0] == data["y"][1][0] == 0.0   # power-up 0 V
    np.testing.assert_array_equal(np.array(data["y"]).T[1:], short_run.volts)
    fig = plots._render(data)
    try:
        for ax in fig.axes[:2]:
            lines = ax.get_lines()
            assert lines[0].get_drawstyle() == "steps-post"
            assert sorted(float(ln.get_ydata()[0]) for ln in lines[1:]) == [-5.0, 5.0]
    finally:
        plots.plt.close(fig)


def test_full_scale_from_meta_when_the_trace_names_it(short_run):
    meta = dict(short_run.meta, dac_volts=7.5)
    other = replace(short_run, meta=meta)
    assert plots.figure_data(other, "control")["limits"] == [-7.5, 7.5]
    old = {k: v for k, v in short_run.meta.items() if k != "dac_volts"}   # a trace of before
    silent = replace(short_run, codes=short_run.codes[:1] * 0 + BoardConfig().dac_mid, meta=old,
                     volts=short_run.volts[:1] * 0, t=short_run.t[:1], cycles=short_run.cycles[:1])
    assert plots.figure_data(silent, "control")["limits"] == []   # nothing to tell it by


@pytest.mark.parametrize("kind", sorted(plots.KINDS))
def test_titles_name_format_profile_and_payload(short_run, kind):
    data = plots.figure_data(short_run, kind)
    assert "ffp" in data["title"] and "gcc code profile" in data["title"]
    assert "payload 0 kg" in data["title"]
    assert data["shown"] == {"arith": "ffp", "profile": "gcc", "payload_kg": 0.0}
    other = replace(short_run, meta=dict(short_run.meta, profile="pascal", payload_kg=2.0))
    assert "pascal code profile, payload 2 kg" in plots.figure_data(other, kind)["title"]


def test_errors_and_angles_are_in_rad_like_the_summary(short_run):
    err = plots.figure_data(short_run, "errors")
    assert err["ylabel"] == "error (rad)" and err["degrees"]
    np.testing.assert_array_equal(np.array(err["y"]).T, short_run.error)
    assert max(np.max(np.abs(y)) for y in err["y"]) == max(short_run.summary(0.0)["max_error_rad"])
    np.testing.assert_array_equal(np.array(plots.figure_data(short_run, "desired")["y"]).T,
                                  short_run.qd)


def test_figures_json_is_written_beside_the_pngs(short_run, tmp_path):
    paths = plots.paper_figures(short_run, short_run, str(tmp_path))
    assert sorted(Path(p).name for p in paths) == sorted([*plots.PAPER, plots.DATA_FILE])
    data = plots.load_data(tmp_path / plots.DATA_FILE)
    want = json.loads(json.dumps(plots.paper_figure_data(short_run, short_run)))
    assert data == want
    with pytest.raises(ValueError, match="kind"):
        plots.figure_data(short_run, "bode")
