"""smc68k reproduces: Theorem 4.3's bound, the chatter-free definition, the quick preset end to
end on a local Dask cluster of 2 worker processes."""
import math

import numpy as np
import pytest

from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.arm_params import ArmParams, rigid_body_parameters
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.ultimate_bound import s_bound, s_max
from smc68k.tools.cli.entry import main
from smc68k.tools.studies.reproduces_report import CHATTER_FREE_V, chatter_free, shrink


def _lambda_max_stretched(arm):
    """λ_max of D at θ2 = 0 from the closed form of Eq. 45's D (with α, β, η of the arm):
    D11 = α + β + 2η cos θ2, D12 = β + η cos θ2, D22 = β; a symmetric 2x2's eigenvalue."""
    a, b, e = rigid_body_parameters(arm)
    d11, d12, d22 = a + b + 2 * e, b + e, b
    return 0.5 * (d11 + d22) + math.hypot(0.5 * (d11 - d22), d12)


@pytest.mark.parametrize("kg", [0.0, 2.0])
@pytest.mark.parametrize("delta, sigma_d", [(0.05, 5.0), (1.0, 5.0), (0.2, 12.0)])
def test_bound_is_theorem_4_3_with_the_stretched_arms_inertia(kg, delta, sigma_d):
    arm, fw = ArmParams().with_payload(kg), FirmwareConfig(delta=(delta,) * 3, sigma_d=sigma_d)
    eps = sum(abs(p) * delta for p in rigid_body_parameters(arm))
    gamma = sigma_d / _lambda_max_stretched(arm)
    assert math.isclose(s_bound(arm, fw), math.sqrt(eps / (2 * gamma)), rel_tol=1e-9)


def test_bound_grows_as_the_root_of_delta():
    arm = ArmParams()
    small, large = (s_bound(arm, FirmwareConfig(delta=(d,) * 3)) for d in (0.05, 0.2))
    assert math.isclose(large / small, 2.0, rel_tol=1e-12)


def _row(trace):
    s = trace.summary()
    return {"status": trace.status, "overruns": trace.overruns,
            **{f"{m}_j{j + 1}": s[m][j] for m in ("max_error_rad", "chattering_volts")
               for j in (0, 1)}}


def test_the_pd_baseline_is_chatter_free_and_the_papers_point_is_not():
    pd, smc = simulate(firmware="pd"), simulate()
    assert chatter_free(_row(pd))
    assert not chatter_free(_row(smc))
    assert max(_row(smc)["chattering_volts_j1"], _row(smc)["chattering_volts_j2"]) > 5 * CHATTER_FREE_V
    assert math.isnan(s_max(pd))                         # the PD law has no s probes
    after = smc.t >= 0.5
    assert s_max(smc) == pytest.approx(np.max(np.linalg.norm(smc.s[after], axis=1)))


def test_quick_shrinks_every_grid_factor_to_its_ends_and_every_sample_block():
    doc = {"grid": [{"firmware": {"delta": [0.05, 0.1, 2.0]}, "board": {"period_s": [0.01]},
                     "scenario": {"arith": ["float64", "ffp", "fixed"],
                                  "payload_kg": [2.0, 1.0, 0.0]}}],
           "sample": [{"n": 100, "seed": 1}]}
    out = shrink(doc)
    assert out["grid"][0]["firmware"]["delta"] == [0.05, 2.0]
    assert out["grid"][0]["board"]["period_s"] == [0.01]
    assert out["grid"][0]["scenario"]["payload_kg"] == [2.0, 0.0]
    # every format stays: the study compares them, and FFP is the paper's
    assert out["grid"][0]["scenario"]["arith"] == ["float64", "ffp", "fixed"]
    assert out["sample"][0]["n"] == 4


def test_report_refuses_a_folder_that_is_not_a_sweep(tmp_path, capsys):
    assert main(["reproduces-report", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "DIR" in err and "Traceback" not in err


pytest.importorskip("distributed", reason="needs the sweep extra (dask.distributed)")
pytest.importorskip("pyarrow", reason="needs the sweep extra (pyarrow)")


def test_quick_preset_end_to_end(tmp_path, scheduler, capsys):
    from smc68k.tools.studies.reproduces_report import chatter_map
    from smc68k.tools.studies.sweep_report import read_rows
    out = tmp_path / "r"
    assert main(["reproduces", "--quick", "--out", str(out), "--scheduler", scheduler]) == 0
    for name in ("chatter_free_electrics_off.png", "chatter_free_electrics_on.png",
                 "s_bound.png", "robustness.png"):
        assert (out / name).stat().st_size > 0, name
    rows = read_rows(out)
    assert {r["status"] for r in rows} == {"ok"}
    for electrics in (False, True):
        maps = chatter_map(rows, electrics)
        assert sorted(maps) == sorted({(a, kg) for a in ("float64", "ffp", "fixed")
                                       for kg in (0.0, 2.0)})
        for deltas, periods, volts, free, lost in maps.values():
            assert deltas == [0.05, 2.0] and periods == [0.005, 0.03]
            assert np.shape(volts) == np.shape(free) == np.shape(lost) == (2, 2)
    sampled = [r for r in rows if r["model.h2_scale"] not in (None, 1.0)]
    assert len(sampled) == 8 and all(0.8 <= r["model.h2_scale"] <= 1.2 for r in sampled)
    assert all(r["s_max"] > 0 and r["s_bound"] > 0 for r in rows)
    printed = capsys.readouterr().out
    assert "chatter-free" in printed and "max ‖s‖" in printed and "robustness" in printed
    assert "payload: max |e| moves with the load" in printed
