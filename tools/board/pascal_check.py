"""The Free Pascal image against the traced law and the ``--code pascal`` profile.

One closed-loop run of the compiled image (:func:`hostsim.image_loop.simulate_image`, its
clocks per block procedure measured on the board model) gives per sample the port readings
the firmware saw (the encoders latched at the tick; the timer's count as the step read it,
a global of the image) and the D/A codes it wrote.  The traced law in the REAL's format
(:data:`firmware.pascal.build.FORMAT_OF`), priced as the ``--code pascal`` profile, runs on
those same readings (:func:`tools.checks.verify_step.run_executor`): its codes against the
image's, sample by sample, and its clocks per block against FPC's.  With the FFP REAL both
programs call the same runtime entries on the same operands, so a block's difference is the
code each puts around the calls.  The static bounds beside them: ``smc68k wcet`` of the
image (per procedure, and of vector 64 with the interrupt's entry) and the profile's static
worst case per block (``smc68k budget --code pascal``).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator import wcet
from smc68k.emulator.firmware_api import INPUTS
from smc68k.firmware.pascal import shapes
from smc68k.firmware.pascal.build import BLOCKS, FORMAT_OF, TICK_READ
from smc68k.emulator.program import C_BLOCK, C_OP
from smc68k.emulator.rom.image_file import load_elf
from smc68k.hostsim.image_loop import handler_span, parse_probe, simulate_image
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.verdict import verdict
from smc68k.tools.board.wcet import INTERRUPT_ENTRY, collect_facts
from smc68k.tools.checks.verify_step import inputs_from_trace, run_executor
from smc68k.tools.reports.budget import budget_report, profile

__all__ = ["statement_shapes", "block_of_op", "traced_config", "code_agreement", "static_bounds", "check_run", "block_rows",
           "profile_worst_cases"]


def block_of_op(program) -> np.ndarray:
    """Each operation's firmware block; a ``runtime`` operation (a sin/cos the runtime
    computes) goes to the block of the first operation after it, the block that called it
    in the paper's firmware (the regressor's sin/cos come first in it).  The ``--code
    pascal`` profile prices such calls in the procedure before them
    (emulator.costs.profiles.procedures): the same clocks in all, split differently."""
    names = [program.blocks[int(b)] for b in program.code[:, C_BLOCK]]
    out = np.zeros(program.n_ops, np.int64)
    following = None
    for k in range(program.n_ops - 1, -1, -1):
        if names[k] != "runtime":
            following = int(program.code[k, C_BLOCK])
        out[k] = following if following is not None else int(program.code[k, C_BLOCK])
    return out


def traced_config(cfg, real: str):
    """``cfg`` with the traced law in ``real``'s format, priced as ``--code pascal``."""
    return replace(cfg, scenario=replace(cfg.scenario, arith=FORMAT_OF[real], code="pascal"))


def code_agreement(image_trace, program, exe) -> dict:
    """The image's D/A codes against the traced law's (``exe``: its run on the image's
    readings): samples, equal ones, and the first differing ones."""
    mine = np.stack([exe["int"][:, program.outputs[f"dac{j}"]] for j in (1, 2)], axis=1)
    theirs = image_trace.codes
    equal = (mine == theirs).all(axis=1)
    differ = np.flatnonzero(~equal)
    return {"samples": int(len(equal)), "equal": int(equal.sum()),
            "share": float(equal.mean()) if len(equal) else 1.0,
            "differences": [{"sample": int(k), "tick": int(image_trace.ticks[k]),
                             "image": theirs[k].tolist(), "traced": mine[k].tolist()}
                            for k in differ[:10]]}


def static_bounds(elf) -> dict:
    """``smc68k wcet`` of the image: ``total`` (vector 64 through RTE, the interrupt's entry
    added) and each block procedure's bound (its callees included); with no bound (an
    unbounded loop, an indirect call no fact names) ``total`` is None, ``blocks`` empty and
    ``reason`` the analysis's one line."""
    binary = wcet.read_elf(elf)
    placed, _ = wcet.resolve(collect_facts(), binary)
    try:
        result = wcet.analyse(binary, None, placed)
    except wcet.WcetError as exc:
        return {"total": None, "blocks": {}, "reason": str(exc)}
    per = {name: result.functions[binary.symbols[sym]].clocks for name, sym in BLOCKS.items()}
    return {"total": result.clocks + INTERRUPT_ENTRY[0], "blocks": per, "reason": None}


def check_run(elf, real: str, cfg) -> dict:
    """One closed-loop run of the image ``elf`` (REAL ``real``) with ``cfg``'s plant and
    payload, and the traced law on its readings.

    Returns
    -------
    dict
        ``trace`` (the image's), ``verdict``, ``agreement`` (:func:`code_agreement`),
        ``blocks`` name -> ``{fpc, profile}`` per-sample clocks (arrays; the image's
        ``handler`` row is its own code, the profile's ``frame`` row the rest of its step),
        ``calls`` name -> runtime calls of the block in the traced law, ``handler`` the
        image's clocks per sample from the interrupt to RTE, ``traced`` the traced law's
        own closed-loop run (``cfg`` in ``real``'s format, :func:`traced_config`).
    """
    image = load_elf(elf)
    tick_read = parse_probe(f"{TICK_READ}:int32:1", image)
    trace = simulate_image(image, cfg, probes=[tick_read], procedures=BLOCKS, name=str(elf))
    traced = simulate(traced_config(cfg, real))
    program = traced.program
    inputs = inputs_from_trace(program, trace)
    inputs[:, INPUTS.index("tick")] = trace.probes[tick_read.name].astype(np.int64)
    exe = run_executor(program, FORMAT_OF[real], inputs)
    spent = trace.meta["image"]["procedures"]
    blocks, calls = {}, {}
    owner = block_of_op(program)
    for b, name in enumerate(program.blocks):
        sel = owner == b
        if name in BLOCKS and sel.any():
            blocks[name] = {"fpc": np.asarray(spent[name]),
                            "profile": exe["op_cycles"][:, sel].sum(axis=1)}
            calls[name] = int(O.IS_RUNTIME[program.code[sel, C_OP]].sum())
    in_blocks = sum(v["profile"] for v in blocks.values())
    blocks["step (calls, entry, exit)"] = {"fpc": np.asarray(spent["handler"]),
                                           "profile": exe["total"] - in_blocks}
    return {"trace": trace, "verdict": verdict(trace.summary()),
            "agreement": code_agreement(trace, program, exe), "blocks": blocks,
            "calls": calls, "handler": trace.cycles, "profile_total": exe["total"],
            "traced": traced}


def block_rows(run: dict, bounds: dict, profile_blocks: dict) -> list:
    """Rows of the per-block table: block, calls, FPC mean / max / bound, the profile's mean
    / max / worst case, FPC mean minus the profile's, and that per runtime call."""
    rows = []
    for name, v in run["blocks"].items():
        fpc, prof = v["fpc"], v["profile"]
        calls = run["calls"].get(name)
        diff = float(fpc.mean() - prof.mean())
        rows.append([name, calls if calls is not None else "", float(fpc.mean()),
                     int(fpc.max()), bounds["blocks"].get(name, ""), float(prof.mean()),
                     int(prof.max()), profile_blocks.get(name, ""), diff,
                     diff / calls if calls else ""])
    return rows


def profile_worst_cases(cfg, real: str, traced=None) -> dict:
    """The ``--code pascal`` budget of the traced law: ``blocks`` name -> static worst case
    (:func:`block_of_op`'s blocks), ``total`` the step's with the board overheads and
    ``fits`` (``smc68k budget --code pascal``'s figures); ``traced``: the traced law's run
    of ``cfg`` already made (:func:`check_run`'s), else it is run."""
    profiled = profile(traced_config(cfg, real), trace=traced)
    data = budget_report(profiled=profiled).data
    _, program, _, _, op_wcet = profiled
    owner = block_of_op(program)
    per = {name: int(op_wcet[owner == b].sum()) for b, name in enumerate(program.blocks)
           if name in BLOCKS}
    return {"blocks": per, "total": data["wcet_cycles"], "fits": data["fits"]}


def _span(image, first: str, last: str) -> tuple:
    """``(address, bytes)`` from symbol ``first`` to the end of symbol ``last`` (its size, or
    the next symbol's address where the assembly gave it none)."""
    start, tail = image.symbols[first], image.symbols[last]
    size = image.sizes.get(last, 0)
    if not size:
        size = min(a for a in image.symbols.values() if a > tail) - tail
    return start, tail + size - start


def _frame_clocks(image, start: int, size: int) -> int:
    """The clocks of a procedure's frame: its ``LINK`` (if it has one), ``UNLK`` and final
    ``RTS`` (emulator.iss.timing, fixed clocks), which are no statement's."""
    from smc68k.emulator.iss import timing

    data = image.data

    def read16(a):
        return int.from_bytes(bytes(data[a:a + 2]), "big")

    end = start + size - 2
    parts = [end] + ([start] if read16(start) == 0x4E56 else []) + \
        ([end - 2] if read16(end - 2) == 0x4E5E else [])
    return sum(timing.decode(read16, a).cycles for a in parts)


def statement_shapes(elf, wrappers: dict) -> list:
    """FPC's clocks per statement shape (:data:`firmware.pascal.shapes.SHAPES`) in the shapes
    image ``elf`` against the profile's statements (``wrappers``: call statement -> its
    clocks with the Pascal entry, the routine apart; ``ffp_calls.pascal.json``'s).

    Each shape runs once, at its tick, on the board model; its clocks are its procedure's
    code and the Pascal entries it calls, less the procedure's frame (:func:`_frame_clocks`;
    the routines themselves, the same in both, are left out).  Rows: ``(statement, profile
    statements, profile clocks, FPC clocks)``.
    """
    from smc68k.emulator.rom.board import ProcedureBoard
    from smc68k.hostsim.config import Config

    image = load_elf(elf)
    names = [shapes.procedure_name(k) for k in range(1, len(shapes.SHAPES) + 1)]
    spans = [_span(image, n, n) for n in names]
    entries = sorted((a, n) for n, a in image.symbols.items() if n.startswith("pas_ffp_"))
    routines = sorted((a, n) for n, a in image.symbols.items() if n.startswith("ffp_"))
    spans.append((routines[0][0], entries[0][0] - routines[0][0]))
    spans.append(_span(image, entries[0][1], entries[-1][1]))
    period = Config().board.budget_cycles
    board = ProcedureBoard(image.data, period, handler_span(image), spans=spans)
    rows = []
    for k, ((statement, calls), span) in enumerate(zip(shapes.SHAPES, spans), start=1):
        op = board.interrupt(k * period).op
        fpc = int(op[k - 1]) + int(op[len(names) + 1]) - _frame_clocks(image, *span)
        rows.append((statement, " + ".join(calls), sum(wrappers[c] for c in calls), fpc))
    return rows
