"""The controller's model apart from the plant (firmware.config.ModelMismatch, Config.model)."""
from dataclasses import replace

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.firmware.config import FirmwareConfig, ModelMismatch
from smc68k.firmware.pd import PDConfig
from smc68k.hostsim.arm_params import ArmParams
from smc68k.hostsim.config import Config
from smc68k.hostsim.simulate import simulate
from smc68k.tools.cli.entry import main


def test_the_firmwares_model_is_the_plants_nominal():
    fw, arm = FirmwareConfig(), ArmParams()
    assert (fw.h2, fw.h3, fw.l1, fw.g) == (arm.h2, arm.h3, arm.L1, arm.g)


def test_scales_multiply_the_firmwares_constants():
    fw = ModelMismatch(h2_scale=1.1, g_scale=0.5).applied_to(FirmwareConfig())
    assert fw.h2 == (3.5 * 1.1, 3.04 * 1.1) and fw.g == 9.81 * 0.5
    assert (fw.h3, fw.l1) == (FirmwareConfig().h3, FirmwareConfig().l1)
    assert ModelMismatch().applied_to(FirmwareConfig()) == FirmwareConfig()


def test_a_model_equal_to_the_plant_is_todays_run():
    base = simulate(Config(), duration_s=1.0)
    same = simulate(Config(model=ModelMismatch(1.0, 1.0, 1.0, 1.0)), duration_s=1.0)
    for name in ("q", "codes", "cycles", "counts"):
        np.testing.assert_array_equal(getattr(same, name), getattr(base, name))
    assert same.program.code.tobytes() == base.program.code.tobytes()


def test_a_wrong_back_emf_constant_loses_joint_two():
    """A controller that overestimates h2: the controller's h2 10 % above the plant's."""
    nominal = simulate(Config(), arith="float64").summary()
    wrong = simulate(Config(model=ModelMismatch(h2_scale=1.1)), arith="float64").summary()
    assert wrong["max_error_rad"][1] > 5 * nominal["max_error_rad"][1]
    assert wrong["world"]["model_scales"]["h2"] == 1.1


def test_a_sweep_reaches_the_scales_by_field_name():
    cfg = replace(Config(), model=replace(Config().model, h3_scale=0.8))
    assert cfg.controller().h3 == tuple(0.8 * x for x in FirmwareConfig().h3)


def test_a_scale_the_firmware_has_no_constant_for_is_refused():
    with pytest.raises(ConfigError) as err:
        Config(firmware=PDConfig(), model=ModelMismatch(l1_scale=1.1))
    assert err.value.name == "model.l1_scale"
    Config(firmware=PDConfig(), model=ModelMismatch(h2_scale=1.1))      # PD has h2


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), 11.0])
def test_scale_range(value):
    with pytest.raises(ConfigError, match="0.1 to 10"):
        ModelMismatch(h3_scale=value)


def test_cli_names_the_scale_option(capsys):
    try:
        rc = main(["run", "--arith", "float64", "--duration", "0.05", "--model-g-scale", "0"])
    except SystemExit as exc:
        rc = exc.code
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "--model-g-scale" in lines[0]
