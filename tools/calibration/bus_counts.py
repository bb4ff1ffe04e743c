"""Measure the bus cycles of the statements whose clocks ``smc68k calibrate`` measures.

``smc68k bus-counts`` assembles the same texts ``smc68k calibrate`` measures
the clocks of (inline statements per branch path, in each code profile, and the pascal
step's frame), runs each on the instruction-level 68000 and writes their bus read +
write cycles (the stub's final ``RTS``, emulator.calibration.harness.STUB_RTS, taken off)
to ``emulator/costs/bus_counts.json``; with them the counts each format's wait-state
model reads (``NumberFormat.bus_calibrations``: the statements around the FFP routines,
the routine's own cycles taken off; each fixed-point instruction form's, its clocks at
one wait state less at none), and the clocks and bus cycles of the board overheads'
texts, the EPROM timer handler's pieces among them (emulator.handler).
"""
from __future__ import annotations

import datetime
import json

from smc68k.emulator import formats, ops
from smc68k.emulator import overheads as O
from smc68k.emulator.calibration import harness, inline
from smc68k.emulator.costs import bus_counts, profiles
from smc68k.emulator.formats.unit import resolve
from smc68k.emulator.handler import PIECES, SIGN_BITS, latch_lines
from smc68k.emulator.iss import target, timing, toolchain
from smc68k.emulator.rom import memory_map as M

__all__ = ["add_args", "needs", "run", "measure", "measure_handler", "price"]


def _inline_counts(profile) -> dict:
    """Bus cycles per inline opcode and branch path of ``profile``'s texts."""
    rts = sum(harness.STUB_RTS.bus)
    return {ops.NAMES[op]: {label: r.bus_cycles - rts for label, _c, r in runs}
            for op, runs in inline.runs(profile).items()}


def _frame_counts(profile) -> dict:
    """Bus cycles of the step's entry and exit and a procedure's call + entry and exit
    (``profile`` structured): the frame's spans on a board at 1 wait state less the
    same spans at 0 (a wait state adds one clock per bus cycle)."""
    img = harness.inline_image(profile)
    at = [harness.frame(target.Board(img, wait_states=ws), img) for ws in (0, 1)]
    return {name: at[1][name]["cycles"] - at[0][name]["cycles"] for name in at[0]}


def _format_counts(profile) -> dict:
    """The counts every registered format's wait-state model reads for ``profile``
    (``NumberFormat.bus_calibrations``), by their keys."""
    return {key: resolve(count)(profile) for name in formats.names()
            for key, count in formats.get(name).bus_calibrations(profile).items()}


def measure() -> dict:
    """The gcc profile's counts at the top level, each other profile's under ``profiles``
    (its key: inline, the formats' own, frame), and the board overheads."""
    out = {"inline": _inline_counts(profiles.get()), **_format_counts(profiles.get()),
           "overheads": overheads(), "profiles": {}}
    for checks in (True, False):
        p = profiles.get("pascal", checks)
        out["profiles"][p.key] = {"inline": _inline_counts(p), **_format_counts(p),
                                  "frame": _frame_counts(p)}
    return out


def _static(text: str) -> dict:
    """Clocks and bus cycles of straight-line ``text`` by the timing model's decoder."""
    src = "\t.text\n\t.globl t\nt:\n" + "".join(f"\t{p.strip()}\n" for p in text.split(";"))
    src += "\t.globl t_end\nt_end:\n\tnop\n\t.data\ntimer_tsr:\t.long 0\n"
    img = toolchain.assemble([("t.s", src)])
    pc, end, clocks, bus = img.address("t"), img.address("t_end"), 0, 0
    read16 = lambda a: int.from_bytes(img.data[a - img.base:a - img.base + 2], "big")  # noqa: E731
    while pc < end:
        t = timing.decode(read16, pc)
        clocks, bus, pc = clocks + t.cycles, bus + t.reads + t.writes, pc + t.length
    return {"text": text, "clocks": clocks, "bus": bus}


def log_image(n: int):
    """The logging statement for ``n`` values as a routine ``log`` with its RAM."""
    body = "".join(f"\t{p.strip()}\n" for p in O.logging_text(n).split(";"))
    data = "".join(f"log_v{i}:\t.long {i + 1}\n" for i in range(n))
    src = (f"\t.text\n\t.globl log\nlog:\n{body}\trts\n\t.data\n\t.balign 4\n"
           f"log_ptr:\t.long 0\n{data}log_buf:\t.space {O.LOG_BYTES}\nlog_end:\n")
    return toolchain.assemble([("log.s", src)])


def log_run(n: int, wrap: bool, wait_states: int = 0):
    """One run of the logging statement on the ISS (CallResult, its final RTS included)."""
    img = log_image(n)
    ptr = img.address("log_end") - 4 * n if wrap else img.address("log_buf")
    board = target.Board(img, ram_kib=256, wait_states=wait_states)
    return board.call("log", memory={"log_ptr": ptr})


def overheads() -> dict:
    """Interrupt entry and exit (Table 8-14 and the handler's texts), the pieces of the
    EPROM's handler (emulator.handler) and the logging pieces."""
    out = {"exception": {"text": "interrupt exception processing (Table 8-14)",
                         "clocks": timing.INTERRUPT.clocks,
                         "bus": timing.INTERRUPT.reads + timing.INTERRUPT.writes},
           "isr_entry": _static(O.ISR_ENTRY), "isr_exit": _static(O.ISR_EXIT)}
    runs = {(n, w): log_run(n, w) for n in (0, 1) for w in (False, True)}
    piece = lambda x, y: {"clocks": x.cycles - y.cycles, "bus": x.bus_cycles - y.bus_cycles}  # noqa: E731
    head = runs[0, False]
    rts = harness.STUB_RTS
    out["log_head"] = {"text": O.logging_text(0), "clocks": head.cycles - rts.clocks,
                       "bus": head.bus_cycles - sum(rts.bus)}
    out["log_value"] = piece(runs[1, False], head)
    out["log_nowrap"] = {"clocks": 0, "bus": 0}
    out["log_wrap"] = piece(runs[0, True], head)
    out["handler"] = measure_handler()
    return out


class _State:
    """timing.State for a piece's dynamic instructions: the Z flag and D1 given."""

    def __init__(self, z: int, d1: int):
        self._z, self._d1 = z, d1

    def reg(self, n):
        return self._d1 if n == 1 else 0

    def sr(self):
        return 0x2700 | (4 if self._z else 0)


def price(lines, z: int = 0, d1: int = 0) -> dict:
    """Clocks and bus cycles of ``lines`` run once from the first, by the timing model
    (needs the cross assembler), with the Z flag ``z`` and D1 ``d1`` before them; a taken
    branch ends the run (the pieces branch to their end)."""

    equs = "".join(f"\t.equ {n},{a:#x}\n" for n, a in (
        ("enc1", M.ENC[0]), ("dac1", M.DAC[0]), ("timer_tcnt", M.TCNT)))
    src = (equs + "\t.text\n\t.globl t, step\nt:\n" + "".join(f"\t{ln}\n" for ln in lines)
           + "\t.globl t_end\nt_end:\n\tnop\nstep:\trts\n\t.data\n\t.balign 4\n"
           + "slot_a:\t.long 0\nslot_b:\t.long 0\nrom_powered:\t.long 0\n"
           + "step_slots_end:\t.long 0\n")
    img = toolchain.assemble([("t.s", src)])
    read16 = lambda a: int.from_bytes(img.data[a - img.base:a - img.base + 2], "big")  # noqa: E731
    state = _State(z, d1)
    pc, end, clocks, bus = img.address("t"), img.address("t_end"), 0, 0
    while pc < end:
        t = timing.decode(read16, pc)
        clocks += t.clocks(state)
        bus += sum(t.bus(state))
        # the pieces' one conditional branch is BNE: taken on Z clear, to the piece's end
        pc = end if t.name.startswith("BNE") and not z else pc + t.length
    return {"text": "; ".join(lines), "clocks": clocks, "bus": bus}


def measure_handler() -> dict:
    """Every piece of the EPROM's handler (emulator.handler) priced (stored under
    ``overheads.handler``)."""
    out = {name: price(lines, *(flags or (0, 0))) for name, (lines, flags) in PIECES.items()}
    for bits in SIGN_BITS:
        out[f"latch_sign_{bits}"] = price(latch_lines("slot_a", "slot_b", bits), 0, 32 - bits)
    return out


def needs(args) -> dict:
    """The ISS and the cross assembler (the statements are measured with a stub, not
    libgcc's routines)."""
    return {"libgcc": False}


def add_args(p) -> None:
    """``smc68k bus-counts`` takes no options."""


def run(args) -> int:
    """``smc68k bus-counts``: measure and write the package's table."""
    doc = measure()
    doc["provenance"] = {"command": "smc68k bus-counts",
                         "date": datetime.date.today().isoformat()}
    bus_counts.TABLE_PATH.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"wrote {bus_counts.TABLE_PATH}")
    return 0
