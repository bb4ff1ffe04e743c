"""Cycle cost of the ieee32 REAL opcodes on the 68000, as compiled code calls lb1sf68.

One operation costs the statement around the call (operand loads, pushes,
``JSR abs.L``, ``ADDQ`` stack cleanup, result store; measured, see
emulator/iss/sfcalls.s) plus the routine itself, first instruction through
``RTS``.  (The ``pascal`` code profile's statements, :data:`PASCAL_CALLS`, push the
operands left to right and call the routine's Pascal entry in
emulator/costs/pascal/ieee32_entries.s; their clocks, the routine apart, are in
``lb1sf68.pascal.json``, and replace the gcc statement's in :func:`load_table`.)

The routine's part is exact: the routine's own code is run on the operands (the
linked lb1sf68 image decoded once, each instruction timed by the manual's tables),
so every path, loop count and bus cycle is the one the 68000 takes.  It runs as
straight code generated from the decoded image (:mod:`.compiled`); the interpreter
of the same rows (:mod:`.replay`, :func:`replay_routine`) is its oracle and takes
over any run the compiled code does not follow.  NEG and ABS are inline
(``add.l #$80000000`` / ``bclr #31``): a constant.  SINCOS has no lb1sf68 routine:
it is unsupported here (-1).  The statements' clocks, the measured statistics and
the worst case found by ``smc68k calibrate``'s search are in ``lb1sf68.json``
beside this file (with its provenance).

The executor uses the jitted pair

- ``cycles(table, opcode, a, b) -> int64``: the clocks of one operation on the
  words ``a``, ``b``;
- ``wcet(table, opcode) -> int64``: the worst case (the largest total found by
  the calibration's worst-case search, never below any measured sample);

with ``table = load_table()`` passed as an argument (not a global, so numba's
cache never holds a stale table): one int64 array holding the statements'
clocks, the routines' entry points and the decoded image with its fingerprint
(:func:`load_table` builds it from the cross toolchain's libgcc, once per process).
:func:`py_cycles` is the checked Python form.
"""
from __future__ import annotations

import functools
import json
from pathlib import Path

import numpy as np
from numba import njit

import re

from smc68k.emulator import ops
from smc68k.emulator.costs import tables
from smc68k.emulator.errors import ConfigError

from . import compiled, lb1sf68_rows, program, replay
from .program import ROUTINES

__all__ = ["TABLE_PATH", "BUS_PATH", "with_wait_states", "SFCALLS", "PASCAL_CALLS", "ROUTINES",
           "table_path", "call_statements", "load_table", "load_json", "cycles", "routine", "routines",
           "compiled_routine", "replay_routine", "FINGERPRINT", "SCRATCH",
           "wcet", "meta", "py_cycles", "py_wcet", "SUPPORTED", "WRAPPER", "WCET", "MIN"]

TABLE_PATH = Path(__file__).resolve().parent / "lb1sf68.json"
# the bus cycles of the statements and the routines' largest: smc68k ieee32-bus
BUS_PATH = TABLE_PATH.with_name("lb1sf68_bus.json")
# the statements around each call, as the measurement harness runs them (call_<op> stubs)
SFCALLS = Path(__file__).resolve().parents[2] / "iss" / "sfcalls.s"

# per opcode in the table's meta block (column index)
SUPPORTED, WRAPPER, WCET, MIN = range(4)
_N_META = 4
# header slots of the packed table
(_H_BASE, _H_WRITABLE, _H_WAIT, _H_NROWS, _H_ROWS, _H_NPC, _H_PC, _H_NDYN, _H_DYN, _H_NDATA,
 _H_DATA, _H_META, _H_ENTRY) = range(13)
#: The header slot of the decoded image's fingerprint (:attr:`.program.Program.fingerprint`).
FINGERPRINT = 13
#: The header slot of where the compiled routines' memory starts (:func:`compiled_routine`),
#: one byte a word: a mark, the :data:`.replay.STACK_BYTES` of the stack, then the data.
SCRATCH = 14
_HEADER = 16
_MAX_STEPS = 100_000        # far above any routine's longest path (about 1,500 instructions)

_ROUTINES = {op: r[2:] for op, r in ROUTINES.items()}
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
    """The package's table of code ``profile``: gcc's (``lb1sf68.json``) or the pascal
    statements' clocks (``lb1sf68.pascal.json``)."""
    return TABLE_PATH if profile is None else TABLE_PATH.with_name(
        profile.table_name(TABLE_PATH.name))


def load_json(path: str | None = None, profile=None) -> dict:
    """The cost table as stored (provenance, statements, statistics, worst cases); with a
    pascal ``profile``, that profile's statement table."""
    return tables.load(Path(path) if path else table_path(profile), "ieee32 (lb1sf68) cost")


def load_table(path: str | None = None, profile=None) -> np.ndarray:
    """The packed int64 table: the statements' clocks of code ``profile`` (none: gcc),
    each opcode's worst case and least measured total, its routine's entry, and the
    decoded image.

    Raises :class:`~emulator.errors.ToolMissing` (saying what to install) where the m68k
    cross binutils or libgcc are missing: the routines' clocks are their code's.
    """
    doc = load_json(str(path) if path else None)
    prog = program.decoded()
    rows, pcidx, dyn, data, entries = prog.rows, prog.pcidx, prog.dyn, prog.data, prog.entries
    parts = [rows.ravel(), pcidx, dyn.ravel(), data]
    meta = np.zeros((ops.N_OPCODES, _N_META), np.int64)
    for name, entry in doc["ops"].items():
        op = entry["opcode"]
        if ops.NAMES.get(op) != name:
            raise ValueError(f"cost table: opcode {op} is not {name!r} in emulator.ops")
        meta[op] = (1, entry["wrapper"]["cycles"], entry["wcet"], entry["measured"]["min"])
    if profile is not None and profile.name != "gcc":
        for name, entry in load_json(profile=profile)["ops"].items():
            op = ops.BY_NAME[name]
            delta = entry["wrapper"]["cycles"] - meta[op, WRAPPER]
            meta[op, WRAPPER:] += delta                 # the totals' bounds move with it
    header = np.zeros(_HEADER, np.int64)
    header[_H_BASE], header[_H_WRITABLE] = prog.base, prog.writable
    header[FINGERPRINT] = prog.fingerprint
    off = _HEADER
    for (n_slot, o_slot), part, count in zip(
            ((_H_NROWS, _H_ROWS), (_H_NPC, _H_PC), (_H_NDYN, _H_DYN), (_H_NDATA, _H_DATA)),
            parts, (len(rows), len(pcidx), len(dyn), len(data))):
        header[n_slot], header[o_slot] = count, off
        off += part.size
    header[_H_META] = off
    header[_H_ENTRY] = off + meta.size
    header[SCRATCH] = off + meta.size + entries.size
    scratch = np.concatenate([np.zeros(1 + replay.STACK_BYTES, np.int64), data])
    return np.concatenate([header, *parts, meta.ravel(), entries, scratch])


def meta(table: np.ndarray, opcode: int, field: int) -> int:
    """One of ``SUPPORTED, WRAPPER, WCET, MIN`` of ``opcode`` in ``table``."""
    return int(table[table[_H_META] + opcode * _N_META + field])


def with_wait_states(table: np.ndarray, wait_states: int, profile=None) -> np.ndarray:
    """``table`` (:func:`load_table`) for a board whose memory adds ``wait_states`` clocks to
    each bus cycle: the routines' bus cycles are their code's (counted as they run), the
    statements' clocks plus their bus cycles in code ``profile`` (``lb1sf68_bus.json``),
    the worst case and least total moved by the statement's and by the largest and least
    routine bus counts measured (a bound: the slowest path and the busiest need not be one)."""
    doc = json.loads(BUS_PATH.read_text())["ops"]
    code = "gcc" if profile is None or profile.name == "gcc" else "pascal"
    out = np.array(table, copy=True)
    out[_H_WAIT] = wait_states
    m = out[out[_H_META]:out[_H_META] + ops.N_OPCODES * _N_META].reshape(ops.N_OPCODES, _N_META)
    for name, e in doc.items():
        op = ops.BY_NAME[name]
        w = e["wrapper_bus"][code]
        m[op, WRAPPER] += wait_states * w
        m[op, WCET] += wait_states * (w + e["routine_max"])
        m[op, MIN] += wait_states * (w + e["routine_min"])
    return out


@njit(cache=True, inline="always")
def _nargs(opcode):
    return 1 if (opcode == ops.I2F or opcode == ops.F2I) else 2


@njit(cache=True)
def replay_routine(table, opcode, a, b, max_steps):
    """(D0, clocks, bus reads, bus writes) of ``opcode``'s lb1sf68 routine on ``a``, ``b``
    as :func:`.replay.run` interprets it, at most ``max_steps`` instructions (clocks -1 if
    it has none or runs longer), the table's wait states included in the clocks: the
    oracle of :func:`compiled_routine`."""
    entry = table[table[_H_ENTRY] + opcode]
    if entry < 0:
        return np.int64(0), np.int64(-1), np.int64(0), np.int64(0)
    nr, o = table[_H_NROWS], table[_H_ROWS]
    rows = table[o:o + nr * lb1sf68_rows.NF].reshape((nr, lb1sf68_rows.NF))
    pcidx = table[table[_H_PC]:table[_H_PC] + table[_H_NPC]]
    nd, o = table[_H_NDYN], table[_H_DYN]
    width = 1 + 3 * lb1sf68_rows.DYN_KEYS
    dyn = table[o:o + nd * width].reshape((nd, width))
    data = table[table[_H_DATA]:table[_H_DATA] + table[_H_NDATA]]
    return replay.run(rows, pcidx, dyn, table[_H_BASE], data, table[_H_WRITABLE], entry,
                      a, b, _nargs(opcode), table[_H_WAIT], max_steps)


@njit(cache=True)
def _compiled_run(fingerprint, opcode, memory, at, ndata, data_lo, a, b, nargs, wait_states,
                  max_steps):
    # the generated code's one caller, always with these types (int64, ``memory`` the
    # table's words, compiled.words_at): numba compiles that code once, for this function,
    # and caches it with it
    return compiled.run(fingerprint, opcode, memory, at, ndata, data_lo, a, b, nargs,
                        wait_states, max_steps)


# compiled_routine, routine and cycles are written into their callers (numba's inlining):
# a call passing the table down would count its references (atomic operations) each time
@njit(cache=True, inline="always")
def compiled_routine(table, opcode, a, b, max_steps):
    """:func:`replay_routine`'s numbers from the routine's compiled code (:mod:`.compiled`),
    or clocks :data:`.compiled.ESCAPE` for a run that code does not follow (a table of
    another image, an unknown return or jump address)."""
    if table[table[_H_ENTRY] + opcode] < 0:
        return np.int64(0), np.int64(-1), np.int64(0), np.int64(0)
    # the run's memory is the table's scratch (no allocation per call; jitted code holds
    # the GIL, so no two runs use it at once).  A run reads only stack it has written (the
    # tests hold it to the interpreter's zeroed stack after other runs); the data is
    # reloaded only after a run that changed it (lb1sf68's exception paths), which marks it.
    n, o, s = table[_H_NDATA], table[_H_DATA], table[SCRATCH]
    if table[s] != 0:
        for k in range(n):
            table[s + 1 + replay.STACK_BYTES + k] = table[o + k]
        table[s] = 0
    return _compiled_run(np.int64(table[FINGERPRINT]), np.int64(opcode),
                         compiled.words_at(table.ctypes.data),
                         np.int64(s + 1), np.int64(n), np.int64(table[_H_WRITABLE]),
                         np.int64(a), np.int64(b),
                         np.int64(_nargs(opcode)), np.int64(table[_H_WAIT]),
                         np.int64(max_steps))


@njit(cache=True, inline="always")
def routine(table, opcode, a, b):
    """(D0, clocks, bus reads, bus writes) of ``opcode``'s lb1sf68 routine on ``a``, ``b``
    (clocks -1 if it has none), the table's wait states included in the clocks.

    The routine's compiled code runs (:func:`compiled_routine`); a run it does not follow
    is replayed (:func:`replay_routine`): the same numbers.
    """
    op, x, y, steps = np.int64(opcode), np.int64(a), np.int64(b), np.int64(_MAX_STEPS)
    out = compiled_routine(table, op, x, y, steps)
    if out[1] == compiled.ESCAPE:
        return replay_routine(table, op, x, y, steps)
    return out


@njit(cache=True)
def routines(table, opcode, a, b):
    """:func:`routine` on every pair of the arrays ``a``, ``b``: an (n, 4) int64 array of
    (D0, clocks, bus reads, bus writes), clocks 0 for an opcode without a routine (NEG, ABS)."""
    out = np.zeros((a.shape[0], 4), np.int64)
    for i in range(a.shape[0]):
        d0, c, r, w = routine(table, opcode, a[i], b[i])
        if c >= 0:
            out[i, 0], out[i, 1], out[i, 2], out[i, 3] = d0, c, r, w
    return out


@njit(cache=True, inline="always")
def cycles(table, opcode, a, b):
    """Clocks of REAL ``opcode`` on binary32 words ``a``, ``b`` (-1 for an opcode without a
    routine: a program holding one is refused before it runs, so no run asks)."""
    m = table[_H_META] + opcode * _N_META
    if opcode < 0 or opcode >= ops.N_OPCODES or table[m + SUPPORTED] == 0:
        return np.int64(-1)
    wrapper = table[m + WRAPPER]
    if table[table[_H_ENTRY] + opcode] < 0:          # NEG, ABS: inline
        return np.int64(wrapper)
    c = routine(table, opcode, a, b)[1]
    if c < 0:
        return np.int64(-1)
    return np.int64(wrapper + c)


@njit(cache=True)
def wcet(table, opcode):
    """Worst-case clocks of REAL ``opcode`` (-1 if unsupported)."""
    if opcode < 0 or opcode >= ops.N_OPCODES:
        return np.int64(-1)
    m = table[_H_META] + opcode * _N_META
    if table[m + SUPPORTED] == 0:
        return np.int64(-1)
    return np.int64(table[m + WCET])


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
