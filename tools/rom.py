"""``smc68k rom --out DIR``: the complete firmware as it would be burnt into the EPROM.

Writes ``DIR/firmware.s28`` (Motorola S0/S2/S8 records), ``DIR/firmware.elf`` (the
linker's output, every symbol), ``DIR/firmware.bin`` (the EPROM's bytes from address 0)
and the generated ``rom.s`` and ``step.s``; the memory map is emulator/rom/memory_map.py's.
The firmware, board, number format (``--arith``) and code profile (``--code``) options
are those of ``smc68k run``.  Exit 0 on success, 2 on a bad option or a missing cross
toolchain.
"""
from __future__ import annotations

import argparse
import sys

__all__ = ["main"]


def main(argv=None) -> int:
    from emulator.errors import ConfigError
    from tools.options import add_config_args, config_from_args, for_the_command_line
    from tools.report import FORMATS, Report, Table

    p = argparse.ArgumentParser(prog="smc68k rom", description=__doc__.splitlines()[0])
    add_config_args(p, arith_default="ffp", duration=False)
    p.add_argument("--out", required=True, metavar="DIR", help="the folder to write the files to")
    p.add_argument("--format", choices=FORMATS, default="text")
    args = p.parse_args(argv)
    from emulator.iss import toolchain
    reason = toolchain.missing(machine=False, libgcc=args.arith == "ieee32")
    if reason:
        sys.stderr.write(f"smc68k rom: cannot link the firmware: {reason}\n")
        return 2
    try:
        from emulator import formats
        from emulator.costs import profiles
        from emulator.rom import build_rom, write_rom
        from emulator.rom import memory_map as M
        from dataclasses import replace
        from firmware.config import ModelMismatch
        from hostsim.simulate import program_for, ranged_program
        from tools.paths import writable_dir
        writable_dir(args.out, "--out")
        cfg = config_from_args(args)
        cfg = replace(cfg, firmware=cfg.controller(), model=ModelMismatch())   # as simulate
        unit = formats.get(cfg.scenario.arith)
        prog = ranged_program(cfg, unit, program_for(cfg.firmware, cfg.board, unit.capabilities))
        prog = profiles.attach(prog, cfg.scenario.code_profile)
        rom = build_rom(prog, unit.name, cfg.scenario.code_profile, cfg.board)
    except ConfigError as exc:
        sys.stderr.write(f"smc68k rom: error: {for_the_command_line(exc)}\n")
        return 2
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
    print(Report(title, data, [Table("memory", ["region", "address", "bytes", ""], rows)],
                 notes).render(args.format))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
