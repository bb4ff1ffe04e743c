"""The EPROM image (emulator.rom, smc68k rom) and its closed loop on the ISS (--engine iss)."""
from __future__ import annotations

import dataclasses
import json
from dataclasses import replace
from functools import lru_cache

import numpy as np
import pytest

from smc68k.emulator.iss import toolchain
from smc68k.emulator.rom import memory_map as M
from smc68k.emulator.rom.srec import SRecordError, checksum, parse_srec, record, to_srec

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=f"needs the ISS: {REASON}")
REASON_LINK = toolchain.missing(machine=False, libgcc=False)
needs_toolchain = pytest.mark.skipif(REASON_LINK is not None,
                                     reason=f"needs the cross toolchain: {REASON_LINK}")


# --- S-records -------------------------------------------------------------------------
def test_checksum_of_a_published_header_record():
    # the S0 record of the format's usual example ("hello", five blanks, two NULs): 3C
    line = "S00F000068656C6C6F202020202000003C"
    assert checksum(bytes.fromhex(line[2:-2])) == 0x3C
    assert record("0", 0, b"hello     \x00\x00") == line


def test_srecords_round_trip_and_refuse_a_bad_checksum():
    data = bytes(np.random.default_rng(1).integers(0, 256, 1000, dtype=np.uint8))
    text = to_srec(data, base=0x400, start=0x1234)
    chunks, start, header = parse_srec(text)
    assert start == 0x1234 and header == b"smc68k"
    out = bytearray(len(data))
    for a, d in chunks.items():
        out[a - 0x400:a - 0x400 + len(d)] = d
    assert bytes(out) == data
    lines = text.splitlines()
    assert lines[0].startswith("S0") and lines[-1].startswith("S8")
    assert all(ln.startswith("S2") for ln in lines[1:-1])
    bad = lines[1][:-2] + f"{(int(lines[1][-2:], 16) ^ 1):02X}"
    with pytest.raises(SRecordError, match="line 2: checksum"):
        parse_srec("\n".join([lines[0], bad] + lines[2:]))


# --- the image -------------------------------------------------------------------------
@lru_cache(maxsize=4)
def _rom(arith="ffp", code="gcc"):
    from smc68k.emulator import formats
    from smc68k.emulator.costs import profiles
    from smc68k.emulator.rom import build_rom
    from smc68k.hostsim.config import Config
    from smc68k.hostsim.simulate import program_for
    cfg = Config()
    profile = profiles.get(code)
    unit = formats.get(arith)
    prog = profiles.attach(program_for(cfg.firmware, cfg.board, unit.capabilities), profile)
    return build_rom(prog, arith, profile, cfg.board)


@needs_toolchain
def test_vectors_startup_and_srecords_of_the_image():
    rom = _rom()
    img, sym = rom.image, rom.image.symbols
    long = lambda a: int.from_bytes(img.data[a:a + 4], "big")  # noqa: E731
    assert long(0) == M.STACK_TOP and long(4) == sym["rom_reset"]
    assert long(4 * M.TIMER_VECTOR) == sym["rom_timer_isr"]
    for v in range(2, 256):
        if v != M.TIMER_VECTOR:
            assert long(4 * v) == sym[f"rom_fault_{v}"]
    assert img.end <= M.EPROM + M.EPROM_BYTES
    assert M.RAM <= sym["__data_start"] < sym["__bss_end"] < M.STACK_TOP
    # the slot variables live in RAM; their initial words are in EPROM at the load address
    assert M.RAM <= rom.step.slots < M.STACK_TOP
    load = sym["__image_writable"] + rom.step.slots - sym["__data_start"]
    from smc68k.emulator.codegen import slot_words
    rw, _ = slot_words("ffp", rom.step.program)
    assert int.from_bytes(img.data[load:load + 4], "big") == int(rw[0])
    chunks, start, _ = parse_srec(rom.srec())
    assert start == sym["rom_reset"]
    out = bytearray(len(img.data))
    for a, d in chunks.items():
        out[a:a + len(d)] = d
    assert bytes(out) == img.data
    assert rom.elf[:4] == b"\x7fELF" and b"rom_timer_isr" in rom.elf


@needs_toolchain
def test_image_refuses_a_board_it_has_no_ports_for():
    from smc68k.emulator.costs import profiles
    from smc68k.emulator.errors import ConfigError
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.emulator.rom import build_rom
    rom = _rom()
    with pytest.raises(ConfigError, match="encoder_bits"):
        build_rom(rom.step.program, "ffp", profiles.get("gcc"), BoardConfig(encoder_bits=12))


@needs_iss
def test_startup_initialises_ram_and_an_unexpected_exception_stops_the_board():
    from smc68k.emulator.iss.target import CPUFault
    from smc68k.emulator.rom.board import RomBoard
    rom = _rom()
    board = RomBoard(rom)
    words = rom.step.split_words(np.frombuffer(
        board.mem.r_block(rom.step.slots, rom.step.slots_end - rom.step.slots), ">u4"))
    from smc68k.emulator.codegen import slot_words
    rw, iv = slot_words("ffp", rom.step.program)
    assert np.array_equal(words[0], rw) and np.array_equal(words[1], iv)   # .data copied
    assert board.mem.r32(rom.image.symbols["rom_powered"]) == 0            # .bss cleared
    # the step starting with DIVU #0,D0: the timer interrupt ends in the fault stub
    data = bytearray(rom.image.data)
    data[rom.step.code_start:rom.step.code_start + 4] = bytes.fromhex("80fc0000")
    bad = dataclasses.replace(rom, image=dataclasses.replace(rom.image, data=bytes(data)))
    board = RomBoard(bad)
    with pytest.raises(CPUFault, match="vector 5"):
        board.interrupt(0)


# --- the closed loop ---------------------------------------------------------------------
def _config(**scenario):
    from smc68k.hostsim.config import Config
    c = Config()
    return replace(c, scenario=replace(c.scenario, **scenario))


def _same(e, i):
    assert len(e.t) == len(i.t)
    for f in ("t", "ticks", "counts", "codes", "cycles", "q", "qdot", "volts"):
        assert np.array_equal(getattr(e, f), getattr(i, f)), f
    for name, values in e.probes.items():
        assert np.array_equal(values, i.probes[name]), name
    assert np.array_equal(e.op_cycles.sum, i.op_cycles.sum)
    assert np.array_equal(e.final_state, i.final_state)


@needs_iss
@pytest.mark.parametrize("payload_kg", [2.0, 0.0])
def test_iss_engine_is_the_emulators_run_under_the_emulators_dac_law(payload_kg):
    """The paper's 4-s run, FFP: the same codes, cycles, trace, bit for bit."""
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _config(payload_kg=payload_kg)
    i = simulate_iss(cfg, dac_timing="step-end")
    _same(simulate(cfg), i)
    assert i.meta["iss"]["rom_intact"]


@needs_iss
@pytest.mark.parametrize("payload_kg", [2.0, 0.0])
def test_iss_engine_is_the_emulators_run_in_ieee32(payload_kg):
    """The paper's 4-s run in ieee32 (lb1sf68 in the EPROM): the emulator's clocks are the
    routines' own code's, so codes, cycles and trace are the ISS's, bit for bit, at the
    step end and (with the interrupt) at the store clocks."""
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _config(payload_kg=payload_kg, arith="ieee32")
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="step-end"))
    cfg = _with_interrupt(cfg)
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="store"))


@needs_iss
@pytest.mark.parametrize("word_bits", [None, 16])
def test_iss_engine_is_the_emulators_run_in_fixed_point(word_bits):
    """The paper's 4-s run in native fixed point (word variables beside longs): every
    probe read from the EPROM's RAM equals the emulator's, at the step end and at the
    store clocks."""
    from smc68k.emulator.formats.fixed.unit import FixedFormat
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _config(arith=FixedFormat(word_bits))
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="step-end"))
    cfg = _with_interrupt(cfg)
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="store"))


@needs_iss
def test_iss_engine_pascal_profile():
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _config(code="pascal", duration_s=0.5)
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="step-end"))


@needs_iss
def test_dac_stores_land_after_the_step_by_the_handlers_constant_clocks():
    """At the store clocks: the interrupt is taken at a BRA.S boundary (0..9 clocks after
    the tick), the step starts a fixed handler prologue later (the first sample also runs
    the latches), each D/A store a fixed epilogue after the step's end."""
    from smc68k.emulator.iss import timing
    from smc68k.hostsim.iss_loop import simulate_iss
    i = simulate_iss(_config(duration_s=0.5), dac_timing="store")
    m = i.meta["iss"]
    assert ((0 <= m["taken"]) & (m["taken"] < 10)).all()
    pro = m["step_start"][1:] - m["taken"][1:]
    assert (pro == pro[0]).all() and pro[0] > timing.INTERRUPT.clocks
    assert m["step_start"][0] - m["taken"][0] > pro[0]
    after = m["dac_stores"] - (m["step_start"] + m["body"])[:, None]
    assert (after == after[0]).all() and 0 < after[0, 0] < after[0, 1]


def _with_interrupt(cfg):
    return replace(cfg, board=replace(cfg.board, interrupt=True))


@needs_iss
@pytest.mark.parametrize("payload_kg", [2.0, 0.0])
def test_emulator_with_the_interrupt_is_the_iss_run_at_the_store_clocks(payload_kg):
    """The paper's 4-s run, FFP: the emulator's loop timing the EPROM's handler (--interrupt
    on) and the EPROM on the ISS with each D/A register changing at its store: the same
    codes, cycles, trace, bit for bit."""
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _with_interrupt(_config(payload_kg=payload_kg))
    i = simulate_iss(cfg, dac_timing="store")
    _same(simulate(cfg), i)
    # not the step-end law's run: the handler's clocks move the writes
    assert not np.array_equal(i.counts, simulate_iss(cfg, dac_timing="step-end").counts)


@needs_iss
def test_emulator_with_the_interrupt_is_the_iss_run_pascal_profile():
    from smc68k.hostsim.iss_loop import simulate_iss
    from smc68k.hostsim.simulate import simulate
    cfg = _with_interrupt(_config(code="pascal", duration_s=0.5))
    _same(simulate(cfg), simulate_iss(cfg, dac_timing="store"))


@needs_iss
def test_emulators_handler_clocks_are_the_iss_clocks_per_sample():
    """emulator.overheads.handler_cycles against the ISS's clocks: prologue (later samples
    and the first), each store after the step, RTE after D/A2, the idle loop's phase."""
    from smc68k.emulator import overheads
    from smc68k.hostsim.iss_loop import simulate_iss
    cfg = _with_interrupt(_config(duration_s=0.3))
    i = simulate_iss(cfg, dac_timing="store")
    m = i.meta["iss"]
    rom = _rom()
    h = overheads.handler_cycles(cfg.board, rom.step.program)
    pro = m["step_start"] - m["taken"]
    assert pro[0] == h["pre_first"] and (pro[1:] == h["pre"]).all()
    stores = m["dac_stores"] - (m["step_start"] + m["body"])[:, None]
    assert (stores[:, 0] == h["dac1"]).all() and (stores[:, 1] == h["dac1"] + h["dac2"]).all()
    assert (m["end"] - m["dac_stores"][:, 1] == h["exit"]).all()
    assert (i.cycles == m["end"] - m["taken"]).all()
    first = -(-(0 - h["idle_start"]) // h["idle"]) * h["idle"] + h["idle_start"]
    assert m["taken"][0] == first


@needs_toolchain
def test_stored_handler_prices_are_the_timing_models():
    """bus_counts.json's handler pieces (smc68k bus-counts) are what the timing
    model gives their texts today, and the texts are the EPROM's (emulator.handler)."""
    from smc68k.emulator import handler
    from smc68k.emulator.costs import bus_counts
    from smc68k.tools.calibration.bus_counts import measure_handler
    assert bus_counts.load()["overheads"]["handler"] == measure_handler()
    src = _rom().sources["rom.s"]
    for line in (handler.IDLE, handler.STARTUP_TAIL, handler.CALL, *handler.LATCH_TEST):
        assert f"\t{line}" in src


@needs_iss
def test_cli_rom_and_run_engine_iss(tmp_path, capsys):
    from smc68k.tools.cli import entry as cli
    assert cli.main(["rom", "--out", str(tmp_path), "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {p.split("/")[-1] for p in out["files"]} >= {"firmware.s28", "firmware.elf"}
    assert (tmp_path / "firmware.s28").read_text().startswith("S0")
    assert cli.main(["run", "--engine", "iss", "--duration", "0.2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["engine"]["engine"] == "iss"
    assert cli.main(["run", "--engine", "iss", "--delay-s", "0"]) == 2
    assert "--engine iss" in capsys.readouterr().err
    assert cli.main(["rom", "--out", str(tmp_path), "--encoder-bits", "12"]) == 2
    err = capsys.readouterr().err
    assert "encoder" in err and len(err.strip().splitlines()) == 1
