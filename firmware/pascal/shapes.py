"""Statement shapes: one Pascal statement per procedure, for the clocks FPC's code puts
around a runtime call against the ``--code pascal`` profile's statement.

:func:`shapes_unit` writes a unit whose ``timer_handler`` runs shape ``k`` at tick ``k``
(1 to ``len(SHAPES)``), on REAL globals of fixed values (valid FFP
words: 1.5, -2.25, 0.75) and an integer 1234.  Each shape names the profile's statements
that compute it (the runtime calls of ``ffp_calls.pascal.json``, one per operation, the
operands and results in ``d16(A5)`` globals).
"""
from __future__ import annotations

import json

__all__ = ["REAL", "SHAPES", "shapes_unit", "procedure_name", "profile_statement_clocks"]

#: the REAL the shapes are built with: the profile's statements call FFP's Pascal entries
REAL = "ffp"

#: (Pascal statement, the profile's call statements that compute it)
SHAPES = (
    ("r := a + b", ("add",)),
    ("r := a - b", ("sub",)),
    ("r := a * b", ("mul",)),
    ("r := a / b", ("div",)),
    ("r := -a", ("neg",)),
    ("r := fabs(b)", ("abs",)),
    ("r := itor(i)", ("i2f",)),
    ("i := rtoi(a)", ("f2i",)),
    ("flag := a < b", ("cmp",)),
    ("sincos(a, s, c)", ("sincos",)),
    ("r := a * b + c", ("mul", "add")),
    ("r := ((a * b + c) * b + a) * c", ("mul", "add", "mul", "add", "mul")),
    ("r := x[j] * y[j]", ("mul",)),
)


def procedure_name(k: int) -> str:
    """The symbol of shape ``k``'s procedure (from 1)."""
    return f"SHAPES_$$_SHAPE_{k}"


def shapes_unit() -> tuple:
    """``("shapes", source)``: the unit of :data:`SHAPES` for :func:`.build.build`'s ``main``."""
    words = {"a": "$C0000041", "b": "$900000C2", "c": "$C0000040"}
    lines = ["{ shapes: one statement per procedure, shape k at tick k (firmware/pascal/"
             "shapes.py) }", "unit shapes;", "", "interface", "",
             "procedure timer_handler; cdecl;", "", "implementation", "",
             "uses reals, board;", "", "var"]
    for name, w in words.items():
        lines += [f"  {name}_w: longword = {w};", f"  {name}: real absolute {name}_w;"]
    lines += ["  x_w: array[1..2] of longword = ($C0000041, $C0000040);",
              "  x: array[1..2] of real absolute x_w;",
              "  y_w: array[1..2] of longword = ($900000C2, $C0000040);",
              "  y: array[1..2] of real absolute y_w;",
              "  r, s: real;", "  i: longint = 1234;", "  j: integer = 2;", "  flag: boolean;",
              ""]
    for k, (statement, _) in enumerate(SHAPES, start=1):
        lines.append(f"procedure shape_{k}; begin {statement} end;")
    lines += ["", "procedure timer_handler; cdecl; public name 'timer_handler';", "begin",
              "  case tick of"]
    lines += [f"    {k}: shape_{k};" for k in range(1, len(SHAPES) + 1)]
    lines += ["  end", "end;", "", "end.", ""]
    return "shapes", "\n".join(lines)


def profile_statement_clocks() -> dict:
    """The ``--code pascal`` profile's call statements in :data:`REAL`'s format: name ->
    clocks with the Pascal entry, the routine apart (the format unit's calibrated table,
    ``wrapper_cycles``)."""
    from smc68k.emulator import formats
    from smc68k.firmware.pascal.build import FORMAT_OF

    unit = formats.get(FORMAT_OF[REAL])
    for cal in unit.calibrations():
        doc = json.loads(cal.path.read_text())
        if cal.profile == "pascal" and "ops" in doc:
            return {name: e["wrapper_cycles"] for name, e in doc["ops"].items()}
    raise LookupError(f"format {unit.name} has no calibrated pascal call statements")

