"""Measure the bus cycles of the inline statements and the FFP call statements on the ISS.

``python3 -m tools.bus_counts`` assembles the same texts ``smc68k calibrate`` measures
the clocks of (inline statements per branch path, the statement around each FFP
routine; in each code profile, and the pascal step's frame), runs each on the
instruction-level 68000 and writes their bus read + write cycles (the stub's final
``RTS``, 16(4/0), and for a call the routine's own cycles taken off) to
``emulator/costs/bus_counts.json``; and the bus cycles of each fixed-point instruction
form (its clocks at one wait state less at none); and the clocks and bus cycles of the board
overheads' texts, the EPROM timer handler's pieces among them (emulator.handler).
"""
from __future__ import annotations

import datetime
import json
import sys

__all__ = ["measure", "measure_handler", "price", "main"]

_RTS_BUS = 4


def _inline_counts(profile) -> dict:
    """Bus cycles per inline opcode and branch path of ``profile``'s texts."""
    from emulator import ops
    from emulator.iss import target, toolchain
    from tools import calibrate

    img = toolchain.assemble([("inline.s", calibrate._inline_source(profile))])
    board = target.Board(img)
    regs = (0, 0, 0, 0, 0, img.symbols["pframe"]) if profile.structured else ()
    return {ops.NAMES[op]: {
        label: board.call(calibrate.inline_routine(op, c), a=regs,
                          memory={"in_a": a, "in_b": b, "in_c": c}).bus_cycles - _RTS_BUS
        for label, a, b, c in paths} for op, (_, paths) in profile.inline().items()}


def _frame_counts(profile) -> dict:
    """Bus cycles of the step's entry and exit and a procedure's call + entry and exit
    (``profile`` structured): calibrate's frame spans on a board at 1 wait state less the
    same spans at 0 (a wait state adds one clock per bus cycle)."""
    from emulator.iss import target, toolchain
    from tools import calibrate

    img = toolchain.assemble([("inline.s", calibrate._inline_source(profile))])
    at = [calibrate._frame(target.Board(img, wait_states=ws), img) for ws in (0, 1)]
    return {name: at[1][name]["cycles"] - at[0][name]["cycles"] for name in at[0]}


def _ffp_call_counts(profile) -> dict:
    """Bus cycles of the statement around each FFP routine in ``profile`` (pascal: the
    runtime's Pascal entry included), the routine's own taken off."""
    from emulator import ops
    from emulator.formats import get
    from emulator.formats.ffp import costs as ffp_costs
    from emulator.iss import target, toolchain
    from tools import calibrate, verify_ffp

    calls = ffp_costs.calls(profile)
    lines = calibrate._harness_data()
    for op, (name, seq) in calls.items():
        lines += calibrate._routine(f"call_{name}", seq, profile)
    img = toolchain.assemble(list(verify_ffp.sources()) + profile.runtime_sources(get("ffp"))
                             + [("ffpcalls.s", "\n".join(lines) + "\n")])
    board = target.Board(img)
    regs = (0, 0, 0, 0, 0, img.symbols["pframe"]) if profile.structured else ()
    one, two = 0x80000041, 0xC0000042
    out = {}
    for op, (name, _seq) in calls.items():
        a = 3 if op == ops.I2F else one
        whole = board.call(f"call_{name}", a=regs, memory={"in_a": a, "in_b": two}).bus_cycles
        routine = board.call(verify_ffp.SYMBOLS[name], d=[a, two]).bus_cycles
        out[name] = whole - _RTS_BUS - routine
    return out


def _fixed_forms() -> dict:
    """Bus cycles of each fixed-point instruction form (emulator/formats/fixed/forms.py)."""
    from emulator.formats.fixed import forms
    return forms.measure_bus()


def measure() -> dict:
    """The gcc profile's counts at the top level, each other profile's under ``profiles``
    (its key: inline, ffp_calls, frame), and the board overheads."""
    from emulator.costs import profiles
    gcc = profiles.get("gcc")
    out = {"inline": _inline_counts(gcc), "ffp_calls": _ffp_call_counts(gcc),
           "overheads": overheads(), "profiles": {}, "fixed_forms": _fixed_forms()}
    for checks in (True, False):
        p = profiles.get("pascal", checks)
        out["profiles"][p.key] = {"inline": _inline_counts(p), "ffp_calls": _ffp_call_counts(p),
                                  "frame": _frame_counts(p)}
    return out


def _static(text: str) -> dict:
    """Clocks and bus cycles of straight-line ``text`` by the timing model's decoder."""
    from emulator.iss import timing, toolchain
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
    from emulator import overheads
    from emulator.iss import toolchain
    body = "".join(f"\t{p.strip()}\n" for p in overheads.logging_text(n).split(";"))
    data = "".join(f"log_v{i}:\t.long {i + 1}\n" for i in range(n))
    src = (f"\t.text\n\t.globl log\nlog:\n{body}\trts\n\t.data\n\t.balign 4\n"
           f"log_ptr:\t.long 0\n{data}log_buf:\t.space {overheads.LOG_BYTES}\nlog_end:\n")
    return toolchain.assemble([("log.s", src)])


def log_run(n: int, wrap: bool, wait_states: int = 0):
    """One run of the logging statement on the ISS (CallResult, its final RTS included)."""
    from emulator.iss import target
    img = log_image(n)
    ptr = img.address("log_end") - 4 * n if wrap else img.address("log_buf")
    board = target.Board(img, ram_kib=256, wait_states=wait_states)
    return board.call("log", memory={"log_ptr": ptr})


def overheads() -> dict:
    """Interrupt entry and exit (Table 8-14 and the handler's texts), the pieces of the
    EPROM's handler (emulator.handler) and the logging pieces."""
    from emulator import overheads as O
    from emulator.iss import timing
    out = {"exception": {"text": "interrupt exception processing (Table 8-14)",
                         "clocks": timing.INTERRUPT.clocks,
                         "bus": timing.INTERRUPT.reads + timing.INTERRUPT.writes},
           "isr_entry": _static(O.ISR_ENTRY), "isr_exit": _static(O.ISR_EXIT)}
    runs = {(n, w): log_run(n, w) for n in (0, 1) for w in (False, True)}
    piece = lambda x, y: {"clocks": x.cycles - y.cycles, "bus": x.bus_cycles - y.bus_cycles}  # noqa: E731
    head = runs[0, False]
    out["log_head"] = {"text": O.logging_text(0), "clocks": head.cycles - 16,
                       "bus": head.bus_cycles - _RTS_BUS}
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
    from emulator.iss import timing, toolchain
    from emulator.rom import memory_map as M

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
    from emulator.handler import PIECES, SIGN_BITS, latch_lines
    out = {name: price(lines, *(flags or (0, 0))) for name, (lines, flags) in PIECES.items()}
    for bits in SIGN_BITS:
        out[f"latch_sign_{bits}"] = price(latch_lines("slot_a", "slot_b", bits), 0, 32 - bits)
    return out


def main(argv=None) -> int:
    from emulator.costs import bus_counts
    from emulator.iss import toolchain
    reason = toolchain.missing(libgcc=False)
    if reason:
        sys.stderr.write(f"tools.bus_counts: cannot run: {reason}\n")
        return 2
    doc = measure()
    doc["provenance"] = {"command": "python3 -m tools.bus_counts",
                         "date": datetime.date.today().isoformat()}
    bus_counts.TABLE_PATH.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    print(f"wrote {bus_counts.TABLE_PATH}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
