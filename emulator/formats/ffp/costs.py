"""Cycle cost of the ffp REAL opcodes, in one place: the call statement plus the routine.

The routine's part is exact for every operand: :mod:`emulator.formats.ffp.kernels`
follows each routine of ``firmware/runtime/ffp`` block by block (checked against
the instruction-level 68000 by ``smc68k verify-ffp``).  The statement around the
call (:data:`CALLS`: operands loaded into D0/D1 from memory, ``JSR abs.L``, results
stored) is measured on the instruction-level 68000 by ``smc68k calibrate`` and
stored with its text in ``ffp_calls.json`` beside this file.  The ``pascal`` code
profile's statements (:data:`PASCAL_CALLS`: operands pushed, the runtime's Pascal entry
in emulator/costs/pascal/ffp_entries.s, the caller's clean-up) are measured the same way
into ``ffp_calls.pascal.json``.

``table = load_table()``: the statement's clocks per opcode (float64,
``ops.N_OPCODES`` entries, -1 where there is no call).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from smc68k.emulator import ops
from smc68k.emulator.costs import tables

from . import kernels

__all__ = ["CALLS", "PASCAL_CALLS", "calls", "table_path", "TABLE_PATH", "load_json", "load_table", "cycles", "wcet", "py_cycles"]

TABLE_PATH = Path(__file__).resolve().parent / "ffp_calls.json"

# The statement compiled code wraps around each FFP routine (register convention of
# firmware/runtime/ffp: a in D0, b in D1, results in D0 (and D1 for sincos)).
CALLS = {
    ops.ADD: ("add", "move.l in_a,d0; move.l in_b,d1; jsr ffp_add; move.l d0,in_r"),
    ops.SUB: ("sub", "move.l in_a,d0; move.l in_b,d1; jsr ffp_sub; move.l d0,in_r"),
    ops.MUL: ("mul", "move.l in_a,d0; move.l in_b,d1; jsr ffp_mul; move.l d0,in_r"),
    ops.DIV: ("div", "move.l in_a,d0; move.l in_b,d1; jsr ffp_div; move.l d0,in_r"),
    ops.CMP: ("cmp", "move.l in_a,d0; move.l in_b,d1; jsr ffp_cmp; move.l d0,in_r"),
    ops.NEG: ("neg", "move.l in_a,d0; jsr ffp_neg; move.l d0,in_r"),
    ops.ABS: ("abs", "move.l in_a,d0; jsr ffp_abs; move.l d0,in_r"),
    ops.I2F: ("i2f", "move.l in_a,d0; jsr ffp_from_int; move.l d0,in_r"),
    ops.F2I: ("f2i", "move.l in_a,d0; jsr ffp_to_int; move.l d0,in_r"),
    ops.SINCOS: ("sincos", "move.l in_a,d0; jsr ffp_sincos; move.l d0,in_r; move.l d1,in_s"),
}


def _pascal(name: str, routine: str, operands: int) -> tuple:
    push = "move.l in_a,-(sp)" + ("; move.l in_b,-(sp)" if operands == 2 else "")
    return (name, f"{push}; jsr pas_{routine}; addq.l #{4 * operands},sp; move.l d0,in_r")


# The pascal profile's statements: REAL arguments pushed left to right, the entry of the
# routine for the Pascal convention, the caller's clean-up, result from D0; sincos is
# the procedure sincos(x; var s, c) (emulator/costs/profiles.py has the provenance).
PASCAL_CALLS = {
    ops.ADD: _pascal("add", "ffp_add", 2), ops.SUB: _pascal("sub", "ffp_sub", 2),
    ops.MUL: _pascal("mul", "ffp_mul", 2), ops.DIV: _pascal("div", "ffp_div", 2),
    ops.CMP: _pascal("cmp", "ffp_cmp", 2), ops.NEG: _pascal("neg", "ffp_neg", 1),
    ops.ABS: _pascal("abs", "ffp_abs", 1), ops.I2F: _pascal("i2f", "ffp_from_int", 1),
    ops.F2I: _pascal("f2i", "ffp_to_int", 1),
    ops.SINCOS: ("sincos", "move.l in_a,-(sp); pea in_r; pea in_s; jsr pas_ffp_sincos; "
                           "lea 12(sp),sp"),
}


def calls(profile=None) -> dict:
    """``{opcode: (name, statement)}`` of code ``profile`` (None: gcc)."""
    return CALLS if profile is None or profile.name == "gcc" else PASCAL_CALLS


def table_path(profile=None) -> Path:
    """The package's call-statement table of code ``profile`` (None: gcc)."""
    return TABLE_PATH if profile is None else TABLE_PATH.with_name(
        profile.table_name(TABLE_PATH.name))


def load_json(path: str | None = None, profile=None) -> dict:
    """The call-statement table as stored (text, clocks, provenance) of code ``profile``."""
    return tables.load(Path(path) if path else table_path(profile), "ffp call statement")


def load_table(path: str | None = None, profile=None) -> np.ndarray:
    """The statement's clocks per opcode in code ``profile`` (None: gcc)."""
    doc = load_json(str(path) if path else None, profile)
    table = np.full(ops.N_OPCODES, -1.0)
    for name, entry in doc["ops"].items():
        table[ops.BY_NAME[name]] = entry["wrapper_cycles"]
    return table


@njit(cache=True)
def cycles(table, opcode, a, b):
    """Clocks of one ffp operation on words ``a``, ``b`` (I2F: ``a`` is the integer)."""
    return np.int64(table[opcode]) + kernels.cycles_op(opcode, a, b)


@njit(cache=True)
def wcet(table, opcode):
    """Worst-case clocks of one ffp operation (the routine's derived bound)."""
    return np.int64(table[opcode]) + kernels.wcet_op(opcode)


def py_cycles(op, a_bits, b_bits=0) -> int:
    """Checked Python form of :func:`cycles` (``op`` an opcode or its name)."""
    code = ops.BY_NAME[op] if isinstance(op, str) else int(op)
    return int(cycles(load_table(), code, int(a_bits), int(b_bits)))
