"""``smc68k wcet FILE``: a worst-case execution time proved from a linked 68000 image.

FILE is the ELF the linker wrote (``smc68k rom --out DIR`` writes ``DIR/firmware.elf``).
The bound is of the timer handler (vector 64 of the image's vector table) with everything
it calls, from its first instruction through its ``RTE`` (the interrupt's own entry,
Table 8-14's 44(5/3), comes before it), or of ``--entry SYMBOL`` through its return.
Each instruction is priced by the project's timing model at its worst
(emulator/iss/timing.py; ``--wait-states N`` adds N clocks per bus cycle), loops are
bounded by their DBcc count or a flow fact, and the worst path is an integer linear
program (emulator/wcet).  The package's runtimes carry their facts as ``| @bound N`` /
``| @count N`` comments, found wherever those routines are linked; ``--source FILE.s``
reads the same comments from your own assembly, ``--facts FILE`` a facts file
(``SYMBOL+OFFSET bound N`` a line).

Prints the bound, the worst path's blocks of the entry with their counts, and the
heaviest functions on it (``--format json``: every function's blocks).  Exit 0 with a
bound; 2 when there is none (an unbounded loop, an indirect call with no fact, an
instruction the timing model does not know: one line naming the address and function),
or on a bad option or a missing cross toolchain.
"""
from __future__ import annotations

import sys
from pathlib import Path

from smc68k.emulator import wcet
from smc68k.tools.cli.options import integer_range
from smc68k.tools.cli.paths import readable_file
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "report", "collect_facts", "image_bound",
           "INTERRUPT_ENTRY"]

#: The timer interrupt's own entry, before the handler's first instruction (Table 8-14's
#: 44(5/3): 44 clocks, 8 bus cycles).
INTERRUPT_ENTRY = (44, 8)


def add_args(p) -> None:
    """The options of ``smc68k wcet``."""
    p.add_argument("file", metavar="FILE", help="the image: an ELF file with its symbols")
    p.add_argument("--entry", metavar="SYMBOL",
                   help="the routine to bound (default: the timer handler, vector 64)")
    p.add_argument("--wait-states", type=integer_range(0, 15), default=0, metavar="N",
                   help="wait states per bus cycle of the board's memory (default 0)")
    p.add_argument("--facts", action="append", default=[], metavar="FILE",
                   help="a flow-facts file (repeatable)")
    p.add_argument("--source", action="append", default=[], metavar="FILE.s",
                   help="read '| @bound N' style annotations from this assembly source "
                        "(repeatable)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args) -> dict:
    """The cross assembler (it lists the annotated sources); no ISS."""
    return {"machine": False, "libgcc": False}


def image_bound(cfg) -> dict:
    """The bound proved from the EPROM image of ``cfg`` (``smc68k rom``'s, its format, code
    profile and board), as ``smc68k budget --wcet binary`` sets it beside the model's.

    With the interrupt off the model prices the step alone, so the bound is the step's
    (through its ``RTS``); with it on, the timer handler's with the interrupt's entry.
    ``{"clocks", "entry", "wait_states"}``.
    """
    import tempfile
    from dataclasses import replace

    from smc68k.tools.board.rom import rom_for
    ws = cfg.board.wait_states
    # the image is the same code at any wait states (the board model builds it at 0); the
    # analysis prices them
    rom, _, cfg = rom_for(replace(cfg, board=replace(cfg.board, wait_states=0)))
    with tempfile.TemporaryDirectory(prefix="smc68k-wcet-") as d:
        elf = Path(d) / "firmware.elf"
        elf.write_bytes(rom.elf)
        binary = wcet.read_elf(elf)
    placed, _ = wcet.resolve(collect_facts(), binary)
    if cfg.board.interrupt:
        result = wcet.analyse(binary, None, placed, ws)
        clocks = result.clocks + INTERRUPT_ENTRY[0] + ws * INTERRUPT_ENTRY[1]
        entry = "timer handler with the interrupt's entry"
    else:
        result = wcet.analyse(binary, binary.symbols["step"], placed, ws)
        clocks, entry = result.clocks, "step, through its RTS"
    return {"clocks": int(clocks), "entry": entry, "wait_states": int(ws)}


def collect_facts(fact_files=(), sources=()) -> list:
    """The package runtimes' facts, those of ``sources`` (.s) and of ``fact_files``."""
    facts = wcet.runtime_facts() + wcet.from_sources(sources)
    for path in fact_files:
        facts += wcet.parse(Path(path).read_text(), str(path))
    return facts


def _hex(a: int) -> str:
    return f"{a:#07x}"


def report(result, binary) -> Report:
    """The bound as a :class:`~smc68k.tools.reports.report.Report`."""
    top = result.functions[result.entry]
    path_rows = [[_hex(b["start"]), b["at"], b["clocks"], b["count"], b["clocks"] * b["count"]]
                 for b in top.blocks if b["count"]]
    heavy_rows = [[name, times, inclusive, own] for name, times, inclusive, own in result.heaviest]
    loop_rows = [[f.name, _hex(loop["head"]), loop["at"], loop["bound"], loop["by"]]
                 for f in result.functions.values() for loop in f.loops]
    data = {"entry": result.name, "entry_address": result.entry, "wcet_clocks": result.clocks,
            "wait_states": result.wait_states,
            "heaviest": [dict(zip(("function", "times", "inclusive", "exclusive"), r))
                         for r in result.heaviest],
            "functions": {f.name: {"entry": f.entry, "wcet_clocks": f.clocks,
                                   "blocks": list(f.blocks), "loops": list(f.loops),
                                   "calls": {binary.function_name(a): n
                                             for a, n in f.calls.items()}}
                          for f in result.functions.values()},
            "notes": list(result.notes)}
    tables = [Table(f"worst path of {result.name}: its blocks (clocks per pass, branch edges "
                    f"apart; calls at their callee's bound)",
                    ["block", "at", "clocks", "count", "total"], path_rows),
              Table("heaviest functions on the worst path", ["function", "times",
                                                             "inclusive clocks",
                                                             "exclusive clocks"], heavy_rows)]
    if loop_rows:
        tables.append(Table("loop bounds (passes of the head per entry)",
                            ["function", "head", "at", "bound", "from"], loop_rows))
    title = (f"smc68k wcet: {result.name} at {result.entry:#x}, {result.clocks:,} clocks "
             f"({result.wait_states} wait states)")
    notes = list(result.notes)
    return Report(title, data, tables, notes)


def run(args) -> int:
    """``smc68k wcet``: print the bound, or the one-line reason there is none (exit 2)."""
    path = readable_file(args.file, "FILE")
    try:
        binary = wcet.read_elf(path)
        for f in args.facts + args.source:
            readable_file(f, "--facts" if f in args.facts else "--source")
        placed, skipped = wcet.resolve(collect_facts(args.facts, args.source), binary)
        if args.entry is not None and args.entry not in binary.symbols:
            raise wcet.WcetError(f"--entry: symbol {args.entry!r} is not defined in {path}")
        entry = None if args.entry is None else binary.symbols[args.entry]
        result = wcet.analyse(binary, entry, placed, args.wait_states, notes=skipped)
    except (wcet.WcetError, wcet.FactError, wcet.ElfError) as exc:
        sys.stderr.write(f"smc68k wcet: error: {exc}\n")
        return 2
    print(report(result, binary).render(args.format))
    return 0
