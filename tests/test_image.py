"""Your own EPROM image on the board: the support package (emulator/rom/bsp), the C PD
example (firmware/c/pd.c) and ``smc68k run --image`` (hostsim.image_loop)."""
from __future__ import annotations

import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import pages

from smc68k.emulator.iss import toolchain
from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.rom import bsp
from smc68k.emulator.rom import memory_map as M
from smc68k.tools.cli.entry import main

ROOT = Path(__file__).resolve().parents[1]
PD_C = ROOT / "firmware" / "c" / "pd.c"
README = pages.text()          # the README and the documentation's pages
REASON = toolchain.missing(libgcc=True, cc=True)
needs_iss = pytest.mark.skipif(REASON is not None, reason=f"needs the ISS and the cross "
                                                          f"compiler: {REASON}")
RAD_PER_COUNT = 1.0 / BoardConfig().counts_per_rad


# --- the support package's files against the memory map -----------------------------------
def _defines(text):
    """``#define NAME NUMBER`` lines (a comment after the number allowed)."""
    return {m[1]: int(m[2], 0) for m in re.finditer(
        r"^#define\s+(\w+)\s+(0x[0-9A-Fa-f]+|-?\d+)\s*(?:/\*.*)?$", text, re.M)}


def test_board_h_is_the_memory_map():
    d = _defines((bsp.BSP_DIR / "board.h").read_text())
    named = {"EPROM_BASE": M.EPROM, "EPROM_BYTES": M.EPROM_BYTES, "RAM_BASE": M.RAM,
             "RAM_BYTES": M.RAM_BYTES, "STACK_TOP": M.STACK_TOP, "ENC1_ADDR": M.ENC[0],
             "ENC2_ADDR": M.ENC[1], "DAC1_ADDR": M.DAC[0], "DAC2_ADDR": M.DAC[1],
             "TIMER_TCR_ADDR": M.TCR, "TIMER_TSR_ADDR": M.TSR, "TIMER_TPR_ADDR": M.TPR,
             "TIMER_TCNT_ADDR": M.TCNT, "LED_ADDR": M.LED, "ENC_BITS": M.ENC_BITS,
             "DAC_BITS": M.DAC_BITS, "TIMER_LEVEL": M.TIMER_LEVEL,
             "TIMER_VECTOR": M.TIMER_VECTOR, "DAC_MID": 1 << (M.DAC_BITS - 1),
             "DAC_MAX": (1 << M.DAC_BITS) - 1,
             "SAMPLE_PERIOD_CLOCKS": BoardConfig().budget_cycles}
    assert {k: d.get(k) for k in named} == named
    # every named exception vector of the map, and no other
    vectors = {k: v for k, v in d.items() if k.startswith("VEC_")}
    assert vectors == {"VEC_" + re.sub(r"\W", "_", name.upper()): v
                       for v, name in M.EXCEPTIONS.items()}
    # every address the map has is in board.h (a register added to one file only fails)
    assert set(M.MAP.values()) <= set(d.values())


def test_linker_script_is_the_memory_map_and_the_files_are_package_data():
    ld = (bsp.BSP_DIR / "board.ld").read_text()
    regions = {m[1]: (int(m[2], 16), int(m[3], 16)) for m in re.finditer(
        r"(\w+) \(\w+\)\s*: ORIGIN = (0x[0-9a-fA-F]+), LENGTH = (0x[0-9a-fA-F]+)", ld)}
    assert regions == {"eprom": (M.EPROM, M.EPROM_BYTES), "ram": (M.RAM, M.RAM_BYTES)}
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["*"]
    for name in bsp.FILES:
        assert (bsp.BSP_DIR / name).is_file()
        assert any(Path(name).match(p) for p in patterns), name
    assert (bsp.BSP_DIR / "__init__.py").is_file()      # a package: its data is installed


# --- building ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def pd_image(tmp_path_factory):
    """firmware/c/pd.c built by the documented command."""
    if REASON:
        pytest.skip(f"needs the cross compiler: {REASON}")
    out = tmp_path_factory.mktemp("pd")
    assert main(["bsp", "--build", str(PD_C), "--out", str(out)]) == 0
    return out / "pd.elf"


@needs_iss
def test_the_pd_example_builds_into_vectors_startup_and_16_bit_code(pd_image):
    from smc68k.emulator.rom.image_file import load_image
    elf, srec = load_image(pd_image), load_image(pd_image.with_suffix(".s28"))
    assert srec.data == elf.data and srec.source == "srec" and not srec.symbols
    sym, long = elf.symbols, lambda a: int.from_bytes(elf.data[a:a + 4], "big")
    assert long(0) == M.STACK_TOP and long(4) == sym["bsp_reset"] == elf.reset_pc
    assert long(4 * M.TIMER_VECTOR) == sym["bsp_timer_isr"]
    for v in (2, 4, 5, 63, 65, 255):      # each other vector: its stub, MOVE.W #v,D0 first
        stub = long(4 * v)
        assert stub == sym["bsp_stubs"] + 8 * (v - 2)
        assert elf.data[stub:stub + 4] == bytes([0x30, 0x3C]) + v.to_bytes(2, "big")
    # fixed point as the 68000 does it: no float routine of libgcc, no 32-bit multiply call
    dis = toolchain.objdump(pd_image)
    assert not re.search(r"<__\w*(sf|df)\w*>:", dis) and "<__mulsi3>:" not in dis
    assert "muls" in dis and "divu" in dis


@needs_iss
def test_a_source_that_does_not_link_is_exit_1_with_the_linkers_message(tmp_path, capsys):
    src = tmp_path / "empty.c"
    src.write_text("int x;\n")                       # no timer_handler
    assert main(["bsp", "--build", str(src), "--out", str(tmp_path)]) == 1
    assert "timer_handler" in capsys.readouterr().err


# --- the closed loop ------------------------------------------------------------------------
def _run_json(argv, capsys):
    rc = main(["run", *argv, "--json"])
    return rc, json.loads(capsys.readouterr().out)


@needs_iss
@pytest.mark.parametrize("payload", ["2", "0"])
def test_the_pd_image_tracks_the_papers_path_like_the_traced_pd(pd_image, payload, capsys):
    from smc68k.hostsim.simulate import simulate
    rc, out = _run_json(["--image", str(pd_image), "--payload", payload, "--check"], capsys)
    assert rc == 0 and out["verdict"]["ok"], out["verdict"]
    assert out["status"] == "ok" and out["overruns"] == 0 and out["steps"] == 267
    # the same law as firmware/pd.py: max |e| per joint within 10 % of its float64 run
    ref = simulate(firmware="pd", arith="float64", payload_kg=float(payload)).summary()
    assert np.allclose(out["max_error_rad"], ref["max_error_rad"], rtol=0.1), (
        out["max_error_rad"], ref["max_error_rad"])
    assert out["max_error_rad"][0] > (0.03 if payload == "2" else 0.0)   # the load is felt
    # the README's figures, next to this command
    command = "smc68k run --image build/pd/pd.elf" + (" --payload 0" if payload == "0" else "")
    row = next(line for line in README.splitlines() if line.startswith(f"| `{command} --check`"))
    stated = [float(x) for x in row.split("|")[2].split(",")]
    assert stated == [float(f"{e:.4g}") for e in out["max_error_rad"]], row


@needs_iss
def test_probes_by_symbol_read_the_images_variables(pd_image):
    from smc68k.emulator.rom.image_file import load_image
    from smc68k.hostsim.image_loop import parse_probe, simulate_image
    from smc68k.hostsim.simulate import configure
    image = load_image(pd_image)
    specs = ["dac:int16:1", "dac+2:uint16:1", "e:int16:1", "position:int32:1",
             "position+0:float32:1", "powered:uint8:1", f"e+2:int16:{RAD_PER_COUNT}"]
    tr = simulate_image(image, configure(duration_s=1.0),
                        probes=[parse_probe(s, image) for s in specs])
    p = tr.probes
    assert np.array_equal(p["dac"], tr.codes[:, 0]) and np.array_equal(p["dac+2"], tr.codes[:, 1])
    # the software count is the 16-bit port's reading sign-extended (this path stays inside)
    counts = tr.counts[:, 0].astype(np.uint16).astype(np.int16)
    assert np.array_equal(p["position"], counts) and np.all(p["powered"] == 1)
    as_float = p["position"].astype(">i4").view(">f4").astype(float)     # the same 4 bytes
    assert np.array_equal(p["position+0"], as_float, equal_nan=True)
    # the firmware's error (counts, at the tick) against the plant's, within 4 counts
    assert np.abs(p["e"] - tr.error[:, 0] / RAD_PER_COUNT).max() < 4
    assert np.abs(p["e+2"] - tr.error[:, 1]).max() < 4 * RAD_PER_COUNT
    # the S-records run the same (the background loop found by its BRA.S *)
    tr2 = simulate_image(load_image(pd_image.with_suffix(".s28")), configure(duration_s=1.0))
    assert np.array_equal(tr2.codes, tr.codes) and np.array_equal(tr2.cycles, tr.cycles)


@needs_iss
def test_desired_none_leaves_the_error_out_of_the_verdict(pd_image, capsys):
    rc, out = _run_json(["--image", str(pd_image), "--duration", "0.5", "--desired", "none",
                         "--check"], capsys)
    assert rc == 0 and out["desired"] == "none" and out["verdict"]["ok"]
    assert out["verdict"]["checks"]["tracking"]["value"] is None


# --- faults ---------------------------------------------------------------------------------
FAULTS = {   # the sixth sample's handler executes the instruction at fault_here: the
    # vector, words of the message, the PC named (a zero divide stacks the next one's)
    "illegal": ("illegal", 4, "illegal instruction", 0),
    "eprom": ("move.w #1,0x100", 2, "in the EPROM", 0),
    "bus": ("move.w 0x300000,%d0", 2, "no memory there", 0),
    "divide": ("divu.w #0,%d0", 5, "zero divide", 4),
}


def _fault_image(tmp_path, kind):
    src = tmp_path / f"{kind}.c"
    asm = f".globl fault_here\\nfault_here: {FAULTS[kind][0]}"
    src.write_text('#include "board.h"\nvoid timer_handler(void)\n{\n'
                   '    DAC1 = DAC_MID; DAC2 = DAC_MID;\n'
                   f'    if (TIMER_TCNT == 5)\n        __asm__ volatile ("{asm}");\n}}\n')
    return bsp.build_image([src], tmp_path)


@needs_iss
@pytest.mark.parametrize("kind", list(FAULTS))
def test_a_fault_stops_the_run_naming_vector_and_pc_and_keeps_the_trace(kind, tmp_path,
                                                                         capsys):
    from smc68k.hostsim.trace import Trace
    built = _fault_image(tmp_path, kind)
    out = tmp_path / "run"
    assert main(["run", "--image", str(built.elf), "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    vector, words, after = FAULTS[kind][1:]
    pc = built.symbols["fault_here"] + after
    assert len(err) == 1 and f"vector {vector} (" in err[0] and f"at pc {pc:#x}" in err[0], err
    assert words in err[0]
    trace = Trace.load(out / "trace.npz")
    assert trace.steps == 5 and trace.status.startswith("fault: vector")   # samples 0-4 kept
    assert np.all(trace.codes == 1 << (M.DAC_BITS - 1))


@needs_iss
def test_a_timer_period_the_board_does_not_run_is_refused_at_start_up(tmp_path, capsys):
    src = tmp_path / "slow.c"
    src.write_text("void timer_handler(void) {}\n")
    built = bsp.build_image([src], tmp_path, cflags=["-DSAMPLE_PERIOD_CLOCKS=80000"])
    assert main(["run", "--image", str(built.elf)]) == 1
    err = capsys.readouterr().err
    assert "start-up" in err and "80000" in err and len(err.strip().splitlines()) == 1


# --- bad input ------------------------------------------------------------------------------
@needs_iss
@pytest.mark.parametrize("extra, option", [
    (["--image", "/nonexistent.elf"], "--image"),
    (["--image", "README.md"], "--image"),
    (["--image", "{elf}", "--probe", "nosuch:int16:1"], "--probe"),
    (["--image", "{elf}", "--probe", "e:int12:1"], "--probe"),
    (["--image", "{elf}", "--probe", "e:int16"], "--probe"),
    (["--image", "{elf}", "--probe", "e:int16:x"], "--probe"),
    (["--image", "{elf}", "--probe", "e+1:int16:1"], "--probe"),
    (["--image", "{elf}", "--probe", "e+4:int16:1"], "--probe"),
    (["--image", "{srec}", "--probe", "e:int16:1"], "--probe"),
    (["--image", "{elf}", "--desired", "maybe"], "--desired"),
    (["--image", "{elf}", "--dac-timing", "step-end"], "--dac-timing"),
    (["--image", "{elf}", "--probe", "e:int16:1", "--probe", "e:uint16:2"], "--probe"),
    (["--probe", "e:int16:1"], "--probe"),
])
def test_bad_input_is_one_line_naming_the_option_exit_2(pd_image, extra, option, capsys,
                                                        monkeypatch):
    monkeypatch.chdir(ROOT)
    argv = ["run", *[a.format(elf=pd_image, srec=pd_image.with_suffix(".s28")) for a in extra]]
    try:
        rc = main(argv)
    except SystemExit as exc:                          # argparse's own exit
        rc = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and option in err[0], (argv, err)
    assert "Traceback" not in err[0]


def test_bsp_without_build_shows_the_package(capsys):
    assert main(["bsp", "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["files"] == {name: str(bsp.BSP_DIR / name) for name in bsp.FILES}
    assert main(["bsp", "--out", "x"]) == 2 and "--build" in capsys.readouterr().err
