"""The inline integer statements (IADD .. IEQ0) and the step's frame, measured on the ISS.

:func:`runs` calls each inline statement's stub once per branch path (the path's
operands in ``in_a``, ``in_b``, ``in_c``); :func:`table` is ``m68000_inline.json``
(and a code profile's ``m68000_inline.<profile>.json``): the clocks per path, the
stub's ``RTS`` taken off (:data:`.harness.STUB_RTS`), and in a structured profile
the clocks of the step's frame (:func:`.harness.frame`).
"""
from __future__ import annotations

from smc68k.emulator import ops
from smc68k.emulator.costs import profiles
from smc68k.emulator.costs.statements import INLINE

from . import harness

__all__ = ["runs", "table"]


def runs(profile, wait_states: int = 0) -> dict:
    """``{opcode: [(path label, constant operand, CallResult)]}``: each branch path of each
    inline statement of ``profile`` run once, on a board with ``wait_states``."""
    return _run(*harness.inline_board(profile, wait_states), profile)


def _run(board, img, profile) -> dict:
    regs = harness.registers(img, profile)
    return {op: [(label, c, board.call(harness.inline_routine(op, c), a=regs,
                                       memory={"in_a": a, "in_b": b, "in_c": c}))
                 for label, a, b, c in paths]
            for op, (_, paths) in profile.inline().items()}


def table(log=print, profile=None) -> dict:
    """Clocks of each inline integer opcode's statement, per branch path, in code
    ``profile`` (None: gcc; a structured one: and the step's frame), as a table."""
    profile = profile or profiles.get()
    where = ("the globals at d16(A5) (A5 = pframe)" if profile.structured else
             "32-bit variables in memory (absolute long addresses)")
    doc = {"cpu": "MC68000, no wait states", "profile": profile.key,
           "source": f"code profile {profile.label} (emulator/costs/profiles.py) for {where}; "
                     f"clocks by emulator.iss.timing",
           "provenance": {**harness.made_by("smc68k calibrate"),
                          "paths_per_op": {ops.NAMES[o]: len(p) for o, (_, p) in INLINE.items()}},
           "ops": {}}
    if profile.name == "gcc":
        doc["source"] = ("m68k-linux-gnu-gcc -m68000 -O2 output for 32-bit variables in memory "
                         "(absolute long addresses); clocks by emulator.iss.timing")
        del doc["profile"]
    board, img = harness.inline_board(profile)
    measured = _run(board, img, profile)
    for op, (seq, _) in profile.inline().items():
        paths = []
        for label, c, r in measured[op]:
            paths.append({"path": label, "cycles": r.cycles - harness.STUB_RTS.clocks,
                          "musashi": r.musashi_cycles - harness.STUB_RTS.clocks})
            text = profile.sequence(op, c).replace("{bound}", "3")
            if text != seq:                 # a text per path (IDIFF: the width)
                paths[-1]["sequence"] = text
        cyc = [p["cycles"] for p in paths]
        doc["ops"][ops.NAMES[op]] = {"opcode": op, "sequence": seq, "paths": paths,
                                     "cycles": max(cyc), "min": min(cyc)}
        log(f"{profile.key:8s} {ops.NAMES[op]:8s} {min(cyc):3d}..{max(cyc):3d}  {seq}")
    if profile.structured:
        doc["frame"] = harness.frame(board, img)
        log(f"{profile.key:8s} frame " + ", ".join(f"{k} {v['cycles']}"
                                                    for k, v in doc["frame"].items()))
    return doc
