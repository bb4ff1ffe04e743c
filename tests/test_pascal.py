"""The paper's law in Pascal, compiled by Free Pascal for the 68000 (firmware/pascal, emulator/pascal).

The compiler is built from Debian's packages (``smc68k pascal --setup``; CI installs them);
without them these tests skip with the packages to install.
"""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss import toolchain
from smc68k.emulator.pascal import fpc
from smc68k.firmware.pascal import build, params
from smc68k.emulator.wcet import instructions as I
from smc68k.firmware.config import FirmwareConfig

_WHY = fpc.missing() or toolchain.missing(machine=True, libgcc=False, cc=True)
needs_fpc = pytest.mark.skipif(_WHY is not None, reason=_WHY or "")


@pytest.fixture(scope="module")
def compiler():
    return fpc.setup()


@pytest.fixture(scope="module")
def ffp_image(compiler, tmp_path_factory):
    return build.build(tmp_path_factory.mktemp("pascal-ffp"), "ffp", compiler=compiler)


@needs_fpc
def test_the_compiler_builds_and_compiles_a_unit(compiler, tmp_path):
    """ppc68k compiles the FFP REAL's unit to 68000 code that calls the Pascal entries."""
    proc = subprocess.run(compiler.command("-O2", "-a", f"-FU{tmp_path}",
                                           str(build.SOURCE_DIR / "ffp" / "reals.pas")),
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout
    assert (tmp_path / "reals.o").is_file()
    asm = (tmp_path / "reals.s").read_text()
    assert "jbsr\tpas_ffp_add" in asm and "link.w\t%a6" in asm
    assert fpc.setup() == compiler                      # idempotent: found, not rebuilt


def test_callee_pops_return_is_a_return():
    """FPC's return on the 68000 (no RTD): MOVEA.L (A7),A1; LEA 12(A7),A7; JMP (A1)."""
    words = [0x2257, 0x4FEF, 0x000C, 0x4ED1, 0x4ED1]

    def read16(a):
        if not 0x100 <= a < 0x100 + 2 * len(words):
            raise ValueError(f"{a:#x} is outside the image")
        return words[(a - 0x100) // 2]

    assert I.decode(read16, 0x106).kind == I.RETURN
    assert I.decode(read16, 0x108).kind == I.INDIRECT_JUMP    # a JMP (A1) with no pop before
    words[0] = 0x2057                                        # MOVEA.L (A7),A0: another register
    assert I.decode(read16, 0x106).kind == I.INDIRECT_JUMP


def test_params_hold_the_traced_words():
    """Every REAL of unit params is its format's word of the traced law's constant."""
    from smc68k.emulator import formats
    from smc68k.emulator.peripherals import BoardConfig
    unit = formats.get("ffp")
    text = params.params_unit(FirmwareConfig(), BoardConfig(), unit)
    word = int(np.asarray(unit.encode(1.0 / BoardConfig().counts_per_rad)).item())
    assert f"rad_per_count_w: longword = ${word & 0xFFFFFFFF:08X};" in text
    assert "DAC_MAX = 4095;" in text


@pytest.mark.parametrize("field, value", [("switching", "sign"), ("factored", True),
                                          ("speed_estimate", "filtered")])
def test_unsupported_firmware_is_refused(field, value):
    kw = {field: value}
    with pytest.raises(ConfigError, match=field):
        params.check_supported(FirmwareConfig(**kw))


@needs_fpc
@pytest.mark.parametrize("payload", [2.0, 0.0])
def test_ffp_image_in_the_loop_equals_the_traced_law(ffp_image, payload):
    """The FFP Pascal image passes its verdict and writes the traced law's D/A codes."""
    from smc68k.hostsim.simulate import configure
    from smc68k.tools.board import pascal_check
    r = pascal_check.check_run(ffp_image.image.elf, "ffp", configure(payload_kg=payload))
    assert r["verdict"]["ok"], r["verdict"]
    a = r["agreement"]
    assert a["samples"] == 267 and a["share"] >= 0.99, a["differences"]
    # the same runtime on the same operands: FPC's code around the calls is what differs
    for name, v in r["blocks"].items():
        assert v["fpc"].min() > 0, name


@needs_fpc
def test_wcet_bounds_the_measured_image(ffp_image):
    """smc68k wcet's bound of each block procedure covers its measured clocks."""
    from smc68k.hostsim.simulate import configure
    from smc68k.tools.board import pascal_check
    bounds = pascal_check.static_bounds(ffp_image.image.elf)
    r = pascal_check.check_run(ffp_image.image.elf, "ffp", configure(duration_s=1.0))
    for name, bound in bounds["blocks"].items():
        assert r["blocks"][name]["fpc"].max() <= bound, name
    assert r["handler"].max() <= bounds["total"]


@needs_fpc
def test_cli_builds_and_refuses(tmp_path, compiler):
    run = lambda *a: subprocess.run([sys.executable, "-m", "smc68k", "pascal", *a],
                                    capture_output=True, text=True)
    p = run("--build", "--real", "single", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "smc-single.elf").is_file() and (tmp_path / "units" / "sensors.s").is_file()
    for bad, word in ((["--build"], "--out"), ([], "--setup"), (["--compare", "--agree", "2"],
                                                               "--agree")):
        p = run(*bad)
        assert p.returncode == 2 and word in p.stderr and "Traceback" not in p.stderr


@needs_fpc
def test_single_image_equals_lb1sf68s_law_on_what_it_read(compiler, tmp_path):
    """FPC's own soft single gives the traced ieee32 law's codes, given the tick the
    overrunning step read (a step takes several periods, so it is not the interrupt's)."""
    from smc68k.hostsim.simulate import configure
    from smc68k.tools.board import pascal_check
    built = build.build(tmp_path, "single", compiler=compiler)
    r = pascal_check.check_run(built.image.elf, "single", configure(duration_s=1.0))
    a = r["agreement"]
    assert a["samples"] >= 2 and a["share"] == 1.0, a["differences"]
    assert r["handler"].min() > 1_000_000            # docs/explanation/pascal.md: "more
    assert not r["verdict"]["ok"]                    # than a million clocks"


def test_a_missing_package_is_named(monkeypatch):
    """Without Debian's Free Pascal packages, setup stops with the ones to install."""
    monkeypatch.setattr(fpc.shutil, "which", lambda name: None)
    monkeypatch.setenv("SMC68K_FPC_DIR", "/nonexistent/smc68k-fpc")
    why = fpc.missing()
    assert "fp-compiler-3.2.2" in why and fpc.INSTALL in why
    with pytest.raises(fpc.FpcMissing, match="apt-get install"):
        fpc.setup()
