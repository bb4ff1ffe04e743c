"""``smc68k scale``'s design tools from the command line: --static, the round-off bound,
--contributions, --optimize, and their refusals."""
import json
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.analysis.quantized import Quantized
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import simulate
from smc68k.tools.cli.entry import main

KEYS = ("logged_range", "proved_range", "word_bits", "frac_bits", "rounding", "overflow",
        "saturates", "contribution")


def _scale(tmp_path, capsys, *more):
    out = tmp_path / "s.json"
    rc = main(["scale", "--out", str(out), *more])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    return json.loads(out.read_text()), cap.out


def test_static_proves_the_ranges_and_bounds_the_codes(tmp_path, capsys):
    doc, out = _scale(tmp_path, capsys, "--static", "--envelope", "0.05",
                      "--speed-envelope", "0.3")
    assert doc["proved_share"] >= 0.9 and doc["logged_inside_proved"]
    for v in doc["values"]:
        assert all(k in v for k in KEYS)
        assert (v["proved_range"] is None) == bool(v["unproved_reason"])
        if v["proved_range"] is not None and v["kind"] != "const":
            assert not v["saturates"]          # proved: its code checks nothing
    assert doc["overflows"] == 0
    seen = max(r["max_abs_dac_delta"] for r in doc["runs"])
    assert isinstance(doc["dac_error_bound_codes"], int)
    assert seen <= doc["dac_error_bound_codes"]
    assert "round-off bound of the D/A codes" in out and "proved ranges:" in out


def test_the_travel_bound_names_the_divisor_that_has_no_bound(tmp_path, capsys):
    doc, out = _scale(tmp_path, capsys, "--static")
    assert doc["proved_share"] >= 0.9 and doc["logged_inside_proved"]
    if doc["dac_error_bound_codes"] is None:
        assert "divisor" in doc["dac_error_bound_reason"]


@pytest.mark.parametrize("argv, named", [
    (["--optimize"], "--tolerance"),
    (["--optimize", "--tolerance", "5"], "--tolerance"),
    (["--tolerance", "0.01"], "--tolerance"),
    (["--optimize", "--tolerance", "0.01", "--word-bits", "16"], "--word-bits"),
    (["--travel", "0"], "--travel"),
    (["--workers", "0"], "--workers"),
])
def test_refusals_name_the_option(argv, named, tmp_path, capsys):
    try:
        rc = main(["scale", "--out", str(tmp_path / "x.json"), *argv])
    except SystemExit as exc:          # the parser's own refusal
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err
    assert named in err and "Traceback" not in err
    assert not (tmp_path / "x.json").exists()


def test_optimize_chooses_fewer_cycles_within_the_tolerance(tmp_path, capsys):
    doc, out = _scale(tmp_path, capsys, "--optimize", "--tolerance", "0.01",
                      "--duration", "1.5")
    o = doc["optimize"]
    assert o["chosen"]["cycles"] < o["all_32_bit"]["cycles"]
    assert o["chosen"]["excess_rad"] <= 0.01 and o["chosen"]["overflows"] == 0
    assert (tmp_path / "s-front.png").stat().st_size > 1000
    front = o["front"]
    assert [p["cycles"] for p in front] == sorted(p["cycles"] for p in front)
    capsys.readouterr()
    assert main(["run", "--arith", "fixed", "--scaling", str(tmp_path / "s.json"),
                 "--duration", "1.5", "--json"]) in (0, 1)
    assert json.loads(capsys.readouterr().out)["overflows"] == 0


def test_contributions_rank_every_value(tmp_path, capsys):
    doc, out = _scale(tmp_path, capsys, "--contributions", "--duration", "0.6")
    ranked = doc["contributions"]
    assert len(ranked) > 50
    codes = [c["dac_codes"] for c in ranked]
    assert codes == sorted(codes, reverse=True) and codes[0] > 0
    assert all(c["line"] for c in ranked)
    with_share = [v for v in doc["values"] if v["contribution"] is not None]
    assert with_share and all(v["contribution"]["rank"] >= 1 for v in with_share)
    assert "ranked by the open-loop D/A codes" in out


def test_nothing_quantized_is_float64_and_a_quantized_value_is_on_its_grid():
    cfg = Config()
    c = replace(cfg, scenario=replace(cfg.scenario, duration_s=0.3))
    ref = simulate(replace(c, scenario=replace(c.scenario, arith="float64")), delay_s=0.002)
    same = simulate(replace(c, scenario=replace(c.scenario, arith=Quantized({}))), delay_s=0.002)
    assert np.array_equal(ref.error, same.error)
    unit = Quantized({0: (16, 4, "nearest")})
    table = unit.prepare(ref.program)
    x = unit.encode_slots(table, [0], [0.3])
    assert x[0] * 16 == round(x[0] * 16) and abs(x[0] - 0.3) <= 1 / 32
