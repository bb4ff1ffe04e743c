"""The statements around the FFP routines (emulator/formats/ffp/costs.py), measured on the ISS.

Each statement of a code profile runs as a stub linked with firmware/runtime/ffp (and,
in pascal, the runtime's Pascal entries) on the operands :data:`OPERANDS`; the
statement's part is the stub's total less the routine's own and the stub's ``RTS``
(:data:`.harness.STUB_RTS`): the routine's clocks from the FFP cycle model
(:func:`emulator.formats.ffp.kernels.cycles_op`, exact), its bus cycles from the
routine run alone on the same board.
"""
from __future__ import annotations

import re

from smc68k.emulator import ops
from smc68k.emulator.costs import profiles
from smc68k.emulator.formats.ffp import costs, kernels
from smc68k.emulator.formats.ffp.unit import UNIT

from . import harness

__all__ = ["OPERANDS", "calls_table", "call_bus"]

#: ``(a, b)``: FFP 1.0 and 3.0 (any valid words will do); I2F converts the integer 3.
OPERANDS = (0x80000041, 0xC0000042)
_I2F_OPERAND = 3


def _operand_a(op: int) -> int:
    return _I2F_OPERAND if op == ops.I2F else OPERANDS[0]


def _routine(op: int) -> str:
    """The runtime routine the gcc statement of ``op`` calls (its ``JSR`` target)."""
    return re.search(r"\bjsr\s+(\w+)", costs.CALLS[op][1]).group(1)


def _calls(profile):
    """``(calls, board, registers)``: ``{op: (name, statement)}`` of ``profile`` and the
    board running a stub ``call_<name>`` per statement."""
    calls = costs.calls(profile)
    board, img = harness.statement_board(
        UNIT, profile, {f"call_{name}": seq for name, seq in calls.values()}, "ffpcalls.s")
    return calls, board, harness.registers(img, profile)


def calls_table(log=print, profile=None) -> dict:
    """Clocks of the statement around each FFP routine in code ``profile`` (None: gcc):
    the call less the routine itself (pascal: the runtime's Pascal entry is part of the
    statement), as the table ``ffp_calls.json`` (``ffp_calls.pascal.json``)."""
    profile = profile or profiles.get()
    calls, board, regs = _calls(profile)
    one, two = OPERANDS
    doc = {"cpu": "MC68000, no wait states",
           "source": "statements as compiled code would call firmware/runtime/ffp on 32-bit "
                     "variables at absolute long addresses; clocks by emulator.iss.timing; "
                     "wrapper = statement - routine (entry through RTS) - the stub's own RTS",
           "provenance": {**harness.made_by("smc68k calibrate"),
                          "operands": {"a": f"{one:#010x}", "b": f"{two:#010x}",
                                       "i2f": _I2F_OPERAND}},
           "ops": {}}
    if profile.structured:
        doc["profile"] = profile.name
        doc["source"] = ("code profile pascal (emulator/costs/profiles.py): operands pushed from "
                         "d16(A5), the routine's Pascal entry (emulator/costs/pascal/"
                         "ffp_entries.s), the caller's clean-up; clocks by emulator.iss.timing; "
                         "wrapper = statement with the entry - routine (entry through RTS) - "
                         "the stub's own RTS")
    for op, (name, seq) in calls.items():
        a = _operand_a(op)
        r = board.call(f"call_{name}", a=regs, memory={"in_a": a, "in_b": two})
        routine = int(kernels.cycles_op(op, a, two))
        wrapper = r.cycles - harness.STUB_RTS.clocks - routine
        doc["ops"][name] = {"opcode": op, "sequence": seq, "wrapper_cycles": wrapper}
        log(f"ffp {profile.name:6s} {name:7s} statement {wrapper:3d} + routine {routine}  {seq}")
    return doc


def call_bus(profile) -> dict:
    """``{name: bus cycles}`` of the statement around each FFP routine in ``profile``
    (pascal: the runtime's Pascal entry included), the routine's own taken off."""
    calls, board, regs = _calls(profile)
    two = OPERANDS[1]
    out = {}
    for op, (name, _seq) in calls.items():
        a = _operand_a(op)
        whole = board.call(f"call_{name}", a=regs, memory={"in_a": a, "in_b": two}).bus_cycles
        routine = board.call(_routine(op), d=[a, two]).bus_cycles
        out[name] = whole - sum(harness.STUB_RTS.bus) - routine
    return out
