"""The drives' electrics (hostsim.drive): Table II in SI, the reduction to Eqs. 43-44, the lag,
the amplifier's limits, the step size, and the default run untouched."""
import math
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.hostsim import drive, stepsize
from smc68k.hostsim.arm_params import ArmParams
from smc68k.hostsim.config import Config
from smc68k.hostsim.drive import DriveParams, derived, plant_vector, table_agreement
from smc68k.hostsim.plant import derivatives, derivatives_electric, rk4_advance
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.trace import Trace
from smc68k.tools.cli.entry import main

ARM = ArmParams()
GEAR = Config().board.gear
ON = DriveParams(electrics=True)
# Independent spellings of the units: 1 lbf·in = 0.112984829 N m (16 oz to the pound),
# 1 r/min = 2π/60 rad/s.
OZ_IN = 0.112984829 / 16
RPM = 2 * math.pi / 60


def test_table_ii_in_si():
    assert drive.KT == pytest.approx(43 * OZ_IN, rel=1e-8)
    assert drive.KB == pytest.approx(32 / (1000 * RPM), rel=1e-12)
    assert drive.JM == pytest.approx(0.03 * OZ_IN, rel=1e-8)
    # the table's own consistency: Kt = Kb in SI, the no-load speed at rated voltage
    assert drive.KT == pytest.approx(drive.KB, rel=0.01)
    assert drive.KB * 3750 * RPM == pytest.approx(drive.RATED_VOLTS, rel=1e-12)
    assert drive.R_TABLE_II * drive.JM / (drive.KT * drive.KB) == pytest.approx(15e-3)


def test_table_iii_against_table_ii():
    """h1/h2 is the mechanical time constant, h1/h3 the reflected armature inertia Jm N^2,
    h2/h3 the back-EMF damping Kt Kb N^2 / R (hostsim.drive's docstring derives them)."""
    kt, kb, jm = 43 * OZ_IN, 32 / (1000 * RPM), 0.03 * OZ_IN
    r = 15e-3 * kt * kb / jm
    got = table_agreement(ARM, GEAR)
    for j in range(2):
        h1, h2, h3 = ARM.h1[j], ARM.h2[j], ARM.h3[j]
        assert got["mechanical_time_constant"][j] == pytest.approx((h1 / h2) / 15e-3)
        assert got["reflected_inertia"][j] == pytest.approx((h1 / h3) / (jm * GEAR**2))
        assert got["damping"][j] == pytest.approx((h2 / h3) / (kt * kb * GEAR**2 / r))
    # what the tables say: the time constants agree to within 30 %, the damping does not
    # (Table III's drives damp 2.5 and 3.7 times what Table II's motor would)
    assert all(0.7 < x < 1.0 for x in got["mechanical_time_constant"])
    assert all(x > 2.0 for x in got["damping"])


@pytest.mark.parametrize("arm", [ARM, replace(ARM, h1=(0.1, 0.01), h2=(1.0, 7.0), h3=(0.05, 0.01))])
def test_derived_constants_give_back_the_plants_h(arm):
    d = derived(arm, ON, GEAR)
    np.testing.assert_allclose(d["kt_joint"] * d["gain"] / d["R"], 1 / np.array(arm.h3), rtol=1e-12)
    np.testing.assert_allclose(d["kt_joint"] * d["ke_joint"] / d["R"],
                               np.array(arm.h2) / np.array(arm.h3), rtol=1e-12)
    np.testing.assert_allclose(d["L"] / d["R"], ON.tau_e_s, rtol=1e-12)


def test_quasi_steady_current_gives_eqs_43_44():
    """With the current at its L -> 0 value the electrics' q'' is the plant's of Eqs. 43-44."""
    p4, p6 = ARM.as_array(), plant_vector(ARM, replace(ON, current_limit_a=1000.0), GEAR)
    d = derived(ARM, ON, GEAR)
    dist = np.zeros((2, 3))
    rng = np.random.default_rng(5)
    for _ in range(20):
        x4 = rng.uniform(-2, 2, 4)
        v = rng.uniform(-10, 10, 2)
        i = (d["gain"] * v - d["ke_joint"] * x4[2:]) / d["R"]
        dx4, dx6 = np.empty(4), np.empty(6)
        derivatives(p4, dist, 0.0, x4, v, dx4)
        derivatives_electric(p6, dist, 0.0, np.concatenate([x4, i]), v, dx6)
        np.testing.assert_allclose(dx6[:4], dx4, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(dx6[4:], 0.0, atol=1e-9)


def _locked(params: DriveParams):
    """The plant vector of a drive whose rotor barely moves (h1 huge) and the initial state."""
    arm = replace(ARM, h1=(1e9, 1e9))
    return plant_vector(arm, params, GEAR), derived(arm, params, GEAR), np.array(
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0])


def _run(p, x, v, dt, steps):
    out = np.empty((steps + 1, x.shape[0]))
    out[0] = x
    for k in range(steps):
        rk4_advance(p, np.zeros((2, 3)), x, v, k * dt, (k + 1) * dt, 1)
        out[k + 1] = x
    return out


def test_step_response_has_table_ii_time_constant():
    p, d, x = _locked(ON)
    v = np.array([1.0, 1.0])
    dt = 1e-6
    i = _run(p, x, v, dt, 20000)[:, 4:]
    final = d["gain"] * v / d["R"]
    for j in range(2):
        k = np.searchsorted(i[:, j], (1 - math.exp(-1)) * final[j])   # first step past 63.2 %
        frac = ((1 - math.exp(-1)) * final[j] - i[k - 1, j]) / (i[k, j] - i[k - 1, j])
        tau = (k - 1 + frac) * dt
        assert tau == pytest.approx(drive.TAU_E, rel=0.01)
        assert i[-1, j] == pytest.approx(final[j], rel=1e-2)     # 6.5 tau later: e^-6.5 off


def test_current_limit_holds_at_every_substep():
    limit = 4.0
    p = plant_vector(ARM, replace(ON, current_limit_a=limit), GEAR)     # the free arm
    x = np.array([-0.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    h = Config().board.period_s / 8
    seen = []
    for k in range(400):                      # ±10 V square wave, 50 ms half-period
        v = np.full(2, 10.0 if (k // 27) % 2 == 0 else -10.0)
        seen.append(_run(p, x, v, h, 1)[1, 4:])
    seen = np.abs(np.array(seen))
    assert seen.max() <= limit
    assert seen.max(axis=0).min() == limit    # it binds on both joints (else no test)


def test_voltage_limit_holds():
    """At standstill the current settles at amp_volts / R, not at gain v / R."""
    params = replace(ON, amp_volts=20.0, current_limit_a=1000.0)
    p, d, x = _locked(params)
    v = np.array([10.0, -10.0])
    assert np.all(d["gain"] * 10.0 > 20.0)                       # the limit binds
    i = _run(p, x, v, 1e-4, 1000)[-1, 4:]                         # 32 time constants
    np.testing.assert_allclose(i, np.array([20.0, -20.0]) / d["R"], rtol=1e-9)


def test_closed_loop_current_stays_within_its_limit():
    tr = simulate(Config(drive=replace(ON, current_limit_a=5.0)), arith="float64")
    assert tr.current.shape == (tr.steps, 2)
    assert np.abs(tr.current).max() <= 5.0
    assert np.abs(tr.current[:, 0]).max() == 5.0


def test_electrics_off_is_todays_plant():
    np.testing.assert_array_equal(plant_vector(ARM, DriveParams(amp_volts=10.0), GEAR),
                                  ARM.as_array())
    base = simulate(Config(), arith="float64", duration_s=1.0)
    off = simulate(Config(drive=DriveParams(current_limit_a=2.0, amp_volts=10.0,
                                            tau_e_s=0.05)), arith="float64", duration_s=1.0)
    for name in ("q", "qdot", "codes", "cycles"):
        np.testing.assert_array_equal(getattr(off, name), getattr(base, name))
    assert off.current is None and off.meta["world"]["electrics"] is False


def test_a_tiny_lag_approaches_the_run_without_electrics():
    """The PD law (no chattering) in float64: the trace's distance to the run without the
    electrics shrinks with the time constant (to the encoder's few counts at L/R / 100)."""
    off = simulate(Config(), firmware="pd", arith="float64")
    gap = []
    for tau in (drive.TAU_E, drive.TAU_E / 100):
        on = simulate(Config(drive=replace(ON, tau_e_s=tau)), firmware="pd", arith="float64")
        gap.append(np.abs(on.q - off.q).max())
    assert gap[1] < 0.2 * gap[0]
    assert gap[1] < 5 / Config().board.counts_per_rad


def test_plant_alone_converges_to_eqs_43_44_as_the_lag_goes():
    """Open loop, the same piecewise-constant voltages: q(1 s) of the electrics against Eqs.
    43-44, first order in L/R."""
    rng = np.random.default_rng(1)
    volts = rng.uniform(-3, 3, (67, 2))
    h = 15e-3 / 64

    def final(p, x):
        for k, v in enumerate(volts):
            rk4_advance(p, np.zeros((2, 3)), x, v, k * 15e-3, (k + 1) * 15e-3, 64)
        return x[:2].copy()

    ref = final(ARM.as_array(), np.array([-0.5, 0.0, 0.0, 0.0]))
    gaps = []
    for tau in (1e-3, 1e-4):
        p = plant_vector(ARM, replace(ON, tau_e_s=tau, current_limit_a=1000.0), GEAR)
        assert tau / h > 0.42          # within RK4's stability for these step sizes
        gaps.append(np.abs(final(p, np.array([-0.5, 0.0, 0.0, 0.0, 0.0, 0.0])) - ref).max())
    assert gaps[1] < 0.2 * gaps[0]


def test_stepsize_follows_the_electrical_pole():
    period = Config().board.period_s
    fast = replace(ON, tau_e_s=1e-4)
    lam = stepsize.fastest_pole(ARM, [0.0, 2.0], fast, GEAR)
    assert 0.5 / 1e-4 < lam < 1.2 / 1e-4           # the armature's R/L, more or less
    n = stepsize.stable_substeps(ARM, period, [0.0, 2.0], fast, GEAR)
    assert n > 8 and lam * period / n <= stepsize.RK4_REAL_LIMIT / stepsize.SAFETY
    assert simulate(Config(drive=fast), arith="float64", duration_s=0.3).meta["substeps"] == n
    # Table II's 3.1 ms: today's eight substeps suffice
    assert stepsize.stable_substeps(ARM, period, [0.0, 2.0], ON, GEAR) <= 8


def test_rk4_is_stable_on_the_left_half_disc_the_step_size_keeps():
    radius = stepsize.RK4_REAL_LIMIT / stepsize.SAFETY
    z = radius * np.exp(1j * np.linspace(np.pi / 2, 3 * np.pi / 2, 721))
    assert np.all(np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24) <= 1.0)


def test_world_in_the_meta_and_the_file(tmp_path):
    tr = simulate(Config(drive=replace(ON, current_limit_a=7.0)), arith="float64",
                  duration_s=0.3)
    assert tr.summary()["world"] == {"electrics": True, "tau_e_s": drive.TAU_E,
                                     "amp_volts": 120.0, "current_limit_a": 7.0,
                                     "model_scales": {"h2": 1.0, "h3": 1.0, "l1": 1.0, "g": 1.0}}
    tr.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert back.meta["world"] == tr.meta["world"]
    np.testing.assert_array_equal(back.current, tr.current)


@pytest.mark.parametrize("kw, name", [({"tau_e_s": 0.0}, "tau_e_s"),
                                      ({"amp_volts": float("nan")}, "amp_volts"),
                                      ({"current_limit_a": -1.0}, "current_limit_a"),
                                      ({"electrics": "yes"}, "electrics")])
def test_bad_drive_parameters_are_named(kw, name):
    with pytest.raises(ConfigError) as err:
        DriveParams(**kw)
    assert err.value.name == name


def test_electrics_need_a_back_emf_constant():
    with pytest.raises(ConfigError, match="arm.h2"):
        Config(arm=replace(ARM, h2=(0.0, 3.0)), drive=ON)


@pytest.mark.parametrize("argv, words", [
    (["run", "--electrics", "--current-limit", "0"], ["--current-limit", "0.01 to 1000 A"]),
    (["run", "--electrics", "--amp-volts", "1e9"], ["--amp-volts", "1 to 1000 V"]),
    (["run", "--electrics", "--tau-e", "-1"], ["--tau-e", "1e-05 to 0.1 s"]),
    (["run", "--current-limit", "5"], ["--current-limit", "with --electrics"]),
])
def test_cli_refuses_bad_world_options_in_one_line(argv, words, capsys):
    try:
        rc = main(argv + ["--arith", "float64", "--duration", "0.05"])
    except SystemExit as exc:
        rc = exc.code
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "Traceback" not in cap.err
    assert all(w in lines[0] for w in words), lines[0]
