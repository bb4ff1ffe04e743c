"""The measuring harness: stubs that run one 68000 text each on the instruction-level 68000.

A measurement assembles a text (an inline statement, the statement around a runtime
call, the step's frame) as a stub ``name: <text>; rts`` beside the harness's variables
(:data:`VARIABLES`, then ``pframe``: the globals' base, A5, in a structured code
profile), runs it on an :class:`emulator.iss.target.Board` and takes the stub's own
final ``RTS`` (:data:`STUB_RTS`) off the clocks and bus cycles it reads.

What calibrate and the bus-count tools measure with it: :mod:`.inline` (the inline
statements and the frame), :mod:`.ffp` and :mod:`.ieee32` (the call statements),
:mod:`.fixed` (the instruction forms).
"""
from __future__ import annotations

import datetime
from importlib import metadata

from smc68k.emulator import ops
from smc68k.emulator.codegen import fill_operands
from smc68k.emulator.costs import profiles
from smc68k.emulator.iss import target, toolchain
from smc68k.emulator.iss.timing import Cost

__all__ = ["STUB_RTS", "VARIABLES", "operands", "harness_data", "stub", "registers",
           "inline_routine", "inline_routines", "inline_source", "inline_image", "inline_board",
           "frame",
           "statement_board", "made_by"]

#: The final RTS of every stub, 16(4/0) (Table 8-13), which no measured text contains.
STUB_RTS = Cost.parse("16(4/0)")

#: The harness's variables, (label, bytes); ``pframe`` follows them.
VARIABLES = (("in_a", 4), ("in_b", 4), ("in_c", 4), ("in_r", 4), ("in_s", 4), ("in_tab", 16))


def operands(profile) -> dict:
    """``{placeholder: (label, offset from pframe)}`` of the harness's variables (the
    offset None where ``profile`` addresses them absolutely)."""
    out, off = {}, -sum(n for _, n in VARIABLES)
    for label, n in VARIABLES:
        out[label[3:]] = (label, off if profile.structured else None)
        off += n
    return out


def harness_data() -> list:
    """The assembly lines of the harness's variables and ``pframe``, ending in ``.text``."""
    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_c, in_r, in_s, in_tab, pframe"]
    lines += [f"{label}:\t.space {n}" for label, n in VARIABLES]
    return lines + ["pframe:", "\t.text"]


def stub(name: str, text: str, profile) -> list:
    """The assembly lines of a stub ``name`` running ``text`` (``;``-separated, its
    placeholders addressed as ``profile`` addresses variables), then ``RTS``."""
    body = [fill_operands(part.strip(), operands(profile), profile)
            for part in text.split(";") if part.strip()]
    return [f"\t.globl {name}", f"{name}:"] + ["\t" + b for b in body] + ["\trts"]


def registers(img, profile) -> tuple:
    """The address registers a stub starts with: A5 = ``pframe`` in a structured profile."""
    return (0, 0, 0, 0, 0, img.symbols["pframe"]) if profile.structured else ()


def inline_routine(op: int, c: int = 0) -> str:
    """The label of the stub that runs inline ``op``'s text for constant operand ``c``
    (one stub per opcode; IDIFF: one per port width)."""
    return f"inl_{ops.NAMES[op]}" + (str(int(c)) if op == ops.IDIFF else "")


def inline_routines(profile) -> dict:
    """``{label: text}`` of every inline stub measured in ``profile``."""
    out = {}
    for op, (_, paths) in profile.inline().items():
        for _label, _a, _b, c in paths:
            out[inline_routine(op, c)] = profile.sequence(op, c).replace("{bound}", "3")
    return out


def inline_source(profile=None) -> str:
    """The assembly of every inline stub of ``profile`` (None: gcc) and, in a structured
    profile, the step's frame: a step calling one procedure (:func:`frame`)."""
    profile = profile or profiles.get()
    lines = harness_data()
    for name, seq in inline_routines(profile).items():
        lines += stub(name, seq, profile)
    if profile.structured:
        lines += ["\t.globl frm_step", "frm_step:", f"\t{profiles.STEP_ENTRY}", "frm_call:",
                  "\t" + profiles.PROC_ENTRY.split("; ", 1)[0].format(proc="frm_proc"),
                  "frm_after:", f"\t{profiles.STEP_EXIT}", "frm_end:", "\trts", "frm_proc:"]
        lines += ["\t" + t for t in profiles.PROC_ENTRY.split("; ")[1:]]
        lines += ["frm_body:"] + ["\t" + t for t in profiles.PROC_EXIT.split("; ")]
        lines += ["frm_done:"]
    return "\n".join(lines) + "\n"


def inline_image(profile):
    """:func:`inline_source` of ``profile`` assembled."""
    return toolchain.assemble([("inline.s", inline_source(profile))])


def inline_board(profile, wait_states: int = 0):
    """``(board, image)``: :func:`inline_image` of ``profile`` on a Board with
    ``wait_states``."""
    img = inline_image(profile)
    return target.Board(img, wait_states=wait_states), img


def frame(board, img) -> dict:
    """Clocks of the step's entry and exit and of a procedure's call + entry and exit
    (``img``: :func:`inline_source` of a structured profile), by their spans' trace."""
    sym = img.symbols
    r = board.call("frm_step", trace=True)
    parts = {"step_entry": [(sym["frm_step"], sym["frm_call"])],
             "proc_entry": [(sym["frm_call"], sym["frm_after"]), (sym["frm_proc"], sym["frm_body"])],
             "proc_exit": [(sym["frm_body"], sym["frm_done"])],
             "step_exit": [(sym["frm_after"], sym["frm_end"])]}
    texts = {"step_entry": profiles.STEP_ENTRY, "proc_entry": profiles.PROC_ENTRY,
             "proc_exit": profiles.PROC_EXIT, "step_exit": profiles.STEP_EXIT}
    return {name: {"text": texts[name],
                   "cycles": int(sum(c for pc, c in r.trace if any(a <= pc < b for a, b in spans)))}
            for name, spans in parts.items()}


def statement_board(unit, profile, statements: dict, file_name: str):
    """``(board, image)``: a stub per ``{label: text}`` of ``statements``, linked with
    ``unit``'s runtime and what ``profile`` adds to it (pascal: its entries), assembled as
    ``file_name``."""
    lines = harness_data()
    for label, text in statements.items():
        lines += stub(label, text, profile)
    img = toolchain.assemble([*unit.runtime_sources(), *profile.runtime_sources(unit),
                              (file_name, "\n".join(lines) + "\n")])
    return target.Board(img), img


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:  # pragma: no cover
        return ""


def made_by(command: str) -> dict:
    """How a table was made: the command, the tools' versions, the timing model, the date."""
    return {"command": command, "smc68k": _version("smc68k"), "machine68k": _version("machine68k"),
            "packages": toolchain.package_versions(),
            "timing_model": "emulator.iss.timing (MC68000 user manual tables, exact MULU/MULS, "
                            "DIVU/DIVS)",
            "date": datetime.date.today().isoformat()}
