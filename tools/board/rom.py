"""``smc68k rom --out DIR``: the complete firmware as it would be burnt into the EPROM.

Writes ``DIR/firmware.s28`` (Motorola S0/S2/S8 records), ``DIR/firmware.elf`` (the
linker's output, every symbol), ``DIR/firmware.bin`` (the EPROM's bytes from address 0)
and the generated ``rom.s`` and ``step.s``; the memory map is emulator/rom/memory_map.py's.
The firmware, board, number format (``--arith``) and code profile (``--code``) options
are those of ``smc68k run``.

``--compare``: also run the options' experiment (``--duration``, default the paper's 4 s)
on both engines, the emulator's and the image on the ISS (hostsim.iss_loop) under both
D/A timings: the ISS under the emulator's D/A law (``step-end``) against the emulator's
run without the interrupt, the ISS at the store clocks against the emulator's run with the
interrupt on (``--interrupt on``: the loop times the EPROM's handler, emulator.handler);
print what differs (D/A codes, cycles, trace) and each engine's wall time per simulated
second, measured in this one run (the emulator's after a warm-up run, so without its
compilation).  Exit 0 on success (with ``--compare``: when both ISS runs equal their
emulator runs), 1 when they do not, 2 on a bad option or a missing cross toolchain.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.costs import profiles
from smc68k.emulator.rom import build_rom, write_rom
from smc68k.emulator.rom import memory_map as M
from smc68k.firmware.config import ModelMismatch
from smc68k.hostsim.iss_loop import simulate_iss
from smc68k.hostsim.simulate import program_for, ranged_program, simulate
from smc68k.tools.cli.options import add_config_args, config_from_args
from smc68k.tools.cli.paths import writable_dir
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "rom_for", "compare"]


def add_args(p) -> None:
    """The options of ``smc68k rom``: those of ``smc68k run``'s configuration, the folder,
    ``--compare`` and the report format."""
    add_config_args(p)
    p.add_argument("--out", required=True, metavar="DIR", help="the folder to write the files to")
    p.add_argument("--compare", action="store_true",
                   help="run the experiment on both engines and compare them (see above)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict:
    """The cross toolchain to link the image (with libgcc for a format whose runtime is
    GCC's); the ISS too with ``--compare``."""
    return {"machine": args.compare,
            "libgcc": "libgcc" in formats.get(args.arith).runtime_needs}


def rom_for(cfg):
    """``(RomImage, unit, config)``: the EPROM image of ``cfg`` (its firmware, format, code
    profile and board), with the configuration as the run sees it."""
    cfg = replace(cfg, firmware=cfg.controller(), model=ModelMismatch())   # as simulate
    unit = formats.get(cfg.scenario.arith)
    prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
    prog = profiles.attach(prog, cfg.scenario.code_profile)
    return build_rom(prog, unit, cfg.scenario.code_profile, cfg.board), unit, cfg


def run(args) -> int:
    """``smc68k rom``: write the image's files and print the memory map (and the engines'
    comparison with ``--compare``)."""
    writable_dir(args.out, "--out")
    cfg = config_from_args(args)
    rom, unit, cfg = rom_for(cfg)
    paths = write_rom(rom, args.out)
    sym = rom.image.symbols
    rows = [["EPROM", f"{M.EPROM:#08x}", len(rom.image.data), f"of {M.EPROM_BYTES} bytes"],
            ["  code and constants", f"{M.EPROM:#08x}", sym["__image_writable"] - M.EPROM, ""],
            ["  .data load image", f"{sym['__image_writable']:#08x}",
             sym["__data_end"] - sym["__data_start"], f"copied to {sym['__data_start']:#08x}"],
            ["RAM .data + .bss", f"{M.RAM:#08x}", sym["__bss_end"] - M.RAM,
             f"stack from {M.STACK_TOP:#08x} down"]]
    data = {"files": [str(x) for x in paths], "arith": unit.name,
            "profile": cfg.scenario.code_profile.key, "bytes": len(rom.image.data),
            "reset_pc": sym["rom_reset"], "timer_isr": sym["rom_timer_isr"],
            "step": sym["step"], "period_clocks": rom.period_clocks}
    title = (f"smc68k rom: {unit.name}, code profile {cfg.scenario.code_profile.label}, "
             f"{len(rom.image.data)} bytes of EPROM")
    notes = ["wrote " + ", ".join(str(x) for x in paths),
             f"reset PC {sym['rom_reset']:#x}, timer handler {sym['rom_timer_isr']:#x} "
             f"(vector {M.TIMER_VECTOR}, level {M.TIMER_LEVEL}), step {sym['step']:#x}, "
             f"timer period {rom.period_clocks} clocks"]
    tables = [Table("memory", ["region", "address", "bytes", ""], rows)]
    status = 0
    if args.compare:
        table, data["compare"] = compare(cfg)
        tables.append(table)
        status = 0 if all(data["compare"][m]["identical"] for m in ("step-end", "store")) else 1
    print(Report(title, data, tables, notes).render(args.format))
    return status


def _differences(e, i) -> dict:
    n = min(len(e.t), len(i.t))
    bad = np.nonzero((e.codes[:n] != i.codes[:n]).any(axis=1))[0]
    same = (len(e.t) == len(i.t) and all(np.array_equal(getattr(e, f), getattr(i, f)) for f in
                                         ("ticks", "counts", "codes", "cycles", "q", "qdot"))
            and all(np.array_equal(v, i.probes[k]) for k, v in e.probes.items()))
    rel = np.abs(i.cycles[:n] / e.cycles[:n] - 1.0) if n else np.zeros(0)
    return {"samples": [len(e.t), len(i.t)], "identical": bool(same),
            "code_mismatches": int((e.codes[:n] != i.codes[:n]).sum()),
            "first_code_mismatch": int(bad[0]) if len(bad) else None,
            "cycle_mismatches": int((e.cycles[:n] != i.cycles[:n]).sum()),
            "cycles_rel_max": float(rel.max()) if n else 0.0,
            "max_abs_dq_rad": float(np.abs(e.q[:n] - i.q[:n]).max()) if n else 0.0,
            "overruns": [int(e.overruns), int(i.overruns)], "wall_s": i.meta["iss"]["wall_s"]}


def compare(cfg):
    """``(Table, data)``: the emulator's run of ``cfg`` against the ISS engine's, under the
    emulator's D/A law (the emulator without the interrupt) and at the store clocks (the
    emulator with it); wall times measured here."""
    cfg_of = {mode: replace(cfg, board=replace(cfg.board, interrupt=mode == "store"))
              for mode in ("step-end", "store")}
    simulate(cfg_of["store"])                       # warm-up: the loop's compilation
    t0 = time.perf_counter()
    e = {mode: simulate(c) for mode, c in cfg_of.items()}
    emulator_s = (time.perf_counter() - t0) / 2
    sim_s = cfg.n_samples() * cfg.board.period_s
    out = {"simulated_s": sim_s, "emulator_wall_s": emulator_s}
    for mode in ("step-end", "store"):
        i = simulate_iss(cfg_of[mode], dac_timing=mode)
        out[mode] = _differences(e[mode], i)
        m = i.meta["iss"]
        lat = m["dac_stores"] - m["body"][:, None]
        out[mode]["store_minus_body_clocks"] = [[int(lat[1:, j].min()), int(lat[1:, j].max())]
                                                for j in range(2)] if len(lat) > 1 else []
    iss_s = out["store"]["wall_s"]
    out["wall_per_simulated_s"] = {"emulator": emulator_s / sim_s, "iss": iss_s / sim_s,
                                   "ratio": iss_s / emulator_s}
    rows = []
    for mode in ("step-end", "store"):
        d = out[mode]
        lat = d["store_minus_body_clocks"]
        rows.append([f"ISS, D/A {'at the step end (the emulator law)' if mode == 'step-end' else 'at its store'}",
                     "interrupt off" if mode == "step-end" else "--interrupt on",
                     "yes" if d["identical"] else "no", d["code_mismatches"],
                     d["cycle_mismatches"], f"{d['max_abs_dq_rad']:.3g}",
                     " / ".join(f"{a}..{b}" for a, b in lat), f"{d['wall_s'] / sim_s:.3f}"])
    rows.append(["emulator (default engine)", "-", "-", "-", "-", "-", "-",
                 f"{emulator_s / sim_s:.5f}"])
    title = (f"the image on the ISS vs the emulator, {sim_s:g} s simulated "
             f"({len(e['store'].t)} samples): ISS {out['wall_per_simulated_s']['ratio']:.0f}x the "
             f"emulator's wall time")
    return Table(title, ["engine", "against the emulator's run", "trace identical",
                         "code mismatches", "cycle mismatches",
                         "max |dq| (rad)", "D/A1 / D/A2 after tick - body (clocks)",
                         "wall s per simulated s"], rows), out
