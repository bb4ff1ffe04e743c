"""Cycle cost of the ieee32 REAL opcodes on the 68000, as compiled code calls lb1sf68.

One operation costs the statement around the call (operand loads, pushes,
``JSR abs.L``, ``ADDQ`` stack cleanup, result store; measured, see
emulator/iss/sfcalls.s) plus the routine itself, first instruction through
``RTS``.  (The ``pascal`` code profile's statements, :data:`PASCAL_CALLS`, push the
operands left to right and call the routine's Pascal entry in
emulator/costs/pascal/ieee32_entries.s; their clocks, the routine apart, are in
``lb1sf68.pascal.json``, and replace the gcc statement's in :func:`load_table`.)  The routine's part is ``coef[class, 0] + Σ coef[class, 1 + i] · f_i``
with the path class and loop counts of :mod:`.features`, fitted on the
instruction-level 68000 by ``smc68k calibrate`` and stored in ``lb1sf68.json``
beside this file (with its provenance).  NEG and ABS are inline
(``add.l #$80000000`` / ``bclr #31``): a constant.  SINCOS has no lb1sf68
routine: it is unsupported here (-1).

The executor uses the jitted pair

- ``cycles(table, opcode, a, b) -> int64``: the clocks of one operation on the
  words ``a``, ``b``, clamped to the measured range [min, wcet];
- ``wcet(table, opcode) -> int64``: the worst case (the largest total found by
  the calibration's worst-case search, never below any measured sample);

with ``table = load_table()`` passed as an argument (not a global, so numba's
cache never holds a stale table).  :func:`py_cycles` is the checked Python form.
"""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
from numba import njit

import re

from emulator import ops
from emulator.costs import tables
from emulator.errors import ConfigError

from .features import N_CLASSES, N_FEATURES, features

__all__ = ["TABLE_PATH", "BUS_PATH", "with_wait_states", "SFCALLS", "PASCAL_CALLS", "table_path", "call_statements", "load_table", "load_json", "cycles", "wcet", "py_cycles", "py_wcet",
           "META", "SUPPORTED", "WRAPPER", "WCET", "MIN", "MEAN"]

TABLE_PATH = Path(__file__).resolve().parent / "lb1sf68.json"
# the bus cycles of the routines (fitted per class) and statements: python3 -m tools.ieee32_bus
BUS_PATH = TABLE_PATH.with_name("lb1sf68_bus.json")
# the statements around each call, as the measurement harness runs them (call_<op> stubs)
SFCALLS = Path(__file__).resolve().parents[2] / "iss" / "sfcalls.s"

# Row N_CLASSES of each opcode's block holds these (column index):
META = N_CLASSES
SUPPORTED, WRAPPER, WCET, MIN, MEAN = range(5)

_ROUTINES = {ops.ADD: "addsf3", ops.SUB: "subsf3", ops.MUL: "mulsf3", ops.DIV: "divsf3",
             ops.CMP: "cmpsf2", ops.I2F: "floatsisf", ops.F2I: "fixsfsi"}
# The pascal profile's statements (emulator/costs/profiles.py has the provenance): REAL
# arguments pushed left to right, the routine's Pascal entry, the caller's clean-up; NEG
# and ABS inline on the sign bit as in gcc's.
PASCAL_CALLS = {
    **{op: (f"move.l in_a,-(sp); move.l in_b,-(sp); jsr pas_{r}; addq.l #8,sp; move.l d0,in_r"
            if op not in (ops.I2F, ops.F2I) else
            f"move.l in_a,-(sp); jsr pas_{r}; addq.l #4,sp; move.l d0,in_r")
       for op, r in _ROUTINES.items()},
    ops.NEG: "move.l in_a,d0; add.l #0x80000000,d0; move.l d0,in_r",
    ops.ABS: "move.l in_a,d0; bclr #31,d0; move.l d0,in_r",
}


def table_path(profile=None) -> Path:
    """The package's table of code ``profile``: the fitted model (gcc) or the pascal
    statements' clocks (``lb1sf68.pascal.json``)."""
    return TABLE_PATH if profile is None else TABLE_PATH.with_name(
        profile.table_name(TABLE_PATH.name))


def load_json(path: str | None = None, profile=None) -> dict:
    """The cost table as stored (provenance, per-op classes, statistics); with a pascal
    ``profile``, that profile's statement table."""
    return tables.load(Path(path) if path else table_path(profile), "ieee32 (lb1sf68) cost")


def load_table(path: str | None = None, profile=None) -> np.ndarray:
    """The table as a float64 array ``(ops.N_OPCODES, N_CLASSES + 1, 1 + N_FEATURES)``;
    a non-gcc ``profile``: its statement's clocks in place of gcc's (the totals' bounds
    moved by the difference, the routine's model the same)."""
    table = _load_table(path)
    if profile is None or profile.name == "gcc":
        return table
    for name, entry in load_json(profile=profile)["ops"].items():
        op = ops.BY_NAME[name]
        delta = entry["wrapper"]["cycles"] - table[op, META, WRAPPER]
        table[op, META, WRAPPER] += delta
        for col in (WCET, MIN, MEAN):
            table[op, META, col] += delta
    return table


def with_wait_states(table: np.ndarray, wait_states: int, profile=None) -> np.ndarray:
    """``table`` (:func:`load_table`) for a board whose memory adds ``wait_states`` clocks to
    each bus cycle: each class's coefficients plus ``wait_states`` times its bus-cycle fit
    (``lb1sf68_bus.json``, fitted on the same features; its largest error per opcode is
    stored there as ``model_max_error``), the statement's clocks plus its bus cycles in
    code ``profile``, the bounds moved by their bus counts (the worst case by the largest
    routine bus count measured, on the same operands as its clocks' search)."""
    import json
    doc = json.loads(BUS_PATH.read_text())["ops"]
    code = "gcc" if profile is None or profile.name == "gcc" else "pascal"
    out = np.array(table, copy=True)
    for name, e in doc.items():
        op = ops.BY_NAME[name]
        for cls in e["classes"]:
            out[op, cls["class"], :] += wait_states * np.asarray(cls["coef"])
        w = e["wrapper_bus"][code]
        out[op, META, WRAPPER] += wait_states * w
        out[op, META, WCET] += wait_states * (w + e["routine_max"])
        out[op, META, MIN] += wait_states * (w + e["routine_min"])
        out[op, META, MEAN] += wait_states * (w + e["routine_mean"])
    return out


def _load_table(path: str | None = None) -> np.ndarray:
    doc = load_json(str(path) if path else None)
    table = np.zeros((ops.N_OPCODES, N_CLASSES + 1, 1 + N_FEATURES), np.float64)
    for name, entry in doc["ops"].items():
        op = entry["opcode"]
        if ops.NAMES.get(op) != name:
            raise ValueError(f"cost table: opcode {op} is not {name!r} in emulator.ops")
        for cls in entry["classes"]:
            table[op, cls["class"], :] = cls["coef"]
        table[op, META, SUPPORTED] = 1.0
        table[op, META, WRAPPER] = entry["wrapper"]["cycles"]
        table[op, META, WCET] = entry["wcet"]
        table[op, META, MIN] = entry["measured"]["min"]
        table[op, META, MEAN] = entry["measured"]["mean"]
    return table


@njit(cache=True, inline="always")
def cycles(table, opcode, a, b):
    """Clocks of REAL ``opcode`` on binary32 words ``a``, ``b`` (-1 for an opcode without a
    routine: a program holding one is refused before it runs, so no run asks).

    Inlined where it is called: as a separate call inside the format's kernel it cost
    the executor a quarter of its time.
    """
    f = features(opcode, a, b)
    cls = f[0]
    if cls < 0:
        return np.int64(-1)
    row = table[opcode, cls]
    c = (table[opcode, META, WRAPPER] + row[0] + row[1] * f[1] + row[2] * f[2] + row[3] * f[3]
         + row[4] * f[4] + row[5] * f[5] + row[6] * f[6] + row[7] * f[7] + row[8] * f[8]
         + row[9] * f[9] + row[10] * f[10])
    lo = table[opcode, META, MIN]
    hi = table[opcode, META, WCET]
    if c < lo:
        c = lo
    if c > hi:
        c = hi
    return np.int64(np.floor(c + 0.5))


@njit(cache=True)
def wcet(table, opcode):
    """Worst-case clocks of REAL ``opcode`` (-1 if unsupported)."""
    if opcode < 0 or opcode >= table.shape[0] or table[opcode, META, SUPPORTED] == 0.0:
        return np.int64(-1)
    return np.int64(table[opcode, META, WCET])


def call_statements(path: Path = SFCALLS, profile=None) -> dict[int, str]:
    """The lb1sf68 call statements of ``sfcalls.s``, as ``{opcode: "a; b; ..."}``.

    Each ``call_<op>`` body up to (not including) its ``RTS``, comments dropped,
    the file's variables ``sf_a, sf_b, sf_r`` renamed to the placeholders
    ``in_a, in_b, in_r`` (the statement texts the cost table was measured with); a
    non-gcc code ``profile``: its statements (:data:`PASCAL_CALLS`).
    """
    if profile is not None and profile.name != "gcc":
        return dict(PASCAL_CALLS)
    out: dict[int, str] = {}
    name, body = None, []
    for raw in Path(path).read_text().splitlines():
        line = raw.split("|", 1)[0].strip()
        if not line:
            continue
        m = re.match(r"^call_(\w+):\s*(.*)$", line)
        if m:
            name, body = m.group(1), []
            line = m.group(2)
            if not line:
                continue
        if name is None or line.startswith("."):
            continue
        if line.split(None, 1)[0] == "rts":
            if name not in ops.BY_NAME:
                raise ValueError(f"{path}: call_{name} is not an opcode of emulator.ops")
            text = "; ".join(body)
            out[ops.BY_NAME[name]] = re.sub(r"\bsf_(a|b|r)\b", r"in_\1", text)
            name = None
            continue
        body.append(" ".join(line.split()))
    return out


@functools.lru_cache(maxsize=1)
def _default_table() -> np.ndarray:   # the Python helpers only; runs pass their table
    return load_table()


def _opcode(op) -> int:
    code = ops.BY_NAME.get(op) if isinstance(op, str) else op
    if not isinstance(code, (int, np.integer)) or code not in ops.RUNTIME_OPS:
        raise ConfigError("op", f"a REAL opcode or name {ops.RUNTIME_NAMES}", op)
    return int(code)


def _word(name, x) -> int:
    if not isinstance(x, (int, np.integer)) or not 0 <= int(x) <= 0xFFFFFFFF:
        raise ConfigError(name, "a 32-bit word 0 .. 2**32 - 1", x)
    return int(x)


def py_cycles(op, a_bits, b_bits=0) -> int:
    """Clocks of one REAL operation (``op``: opcode or name) on the words a, b.

    For I2F ``a_bits`` is the int32 in two's complement.  Raises ConfigError for an
    opcode the table does not cover (SINCOS).
    """
    code = _opcode(op)
    c = int(cycles(_default_table(), code, _word("a_bits", a_bits), _word("b_bits", b_bits)))
    if c < 0:
        raise ConfigError("op", "an operation with an lb1sf68 routine (not sincos)", op)
    return c


def py_wcet(op) -> int:
    """Worst-case clocks of one REAL operation."""
    code = _opcode(op)
    c = int(wcet(_default_table(), code))
    if c < 0:
        raise ConfigError("op", "an operation with an lb1sf68 routine (not sincos)", op)
    return c
