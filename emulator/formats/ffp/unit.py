"""The FFP format as a unit: the project's 68000 runtime, its exact cycle model, its V flag.

Exception events: **overflow** where the routine sets V (a result beyond the
largest magnitude, saturated; F2I beyond int32, saturated); **divzero** for a / 0
(the routine gives the largest magnitude of a's sign and sets V);
**underflow** where a non-zero exact result comes out as +0 (the runtime gives no
indication on the 68000: the emulator sees it, the firmware cannot).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.costs import profiles
from smc68k.emulator.formats.unit import DIVZERO, OVERFLOW, UNDERFLOW, Calibration, WordFormat

from . import codec, costs
from .addsub import SUB_ENTRY, add_core
from .bus import BUS_SHIFT, CLOCK_MASK
from .compare import abs_, cmp_core, cost_abs, cost_neg, neg
from .convert import from_int_core, to_int_core
from .divide import div_core
from .multiply import mul_core
from .trig import sincos_core

__all__ = ["FFP", "UNIT", "real_op", "value", "RUNTIME_DIR"]

WAIT_STATES = O.N_OPCODES      # the table's last entry: the board's wait states
RUNTIME_DIR = Path(__file__).resolve().parents[3] / "firmware" / "runtime" / "ffp"
_SIGN = 0x80
_MEASURED = "smc68k.emulator.calibration.ffp"       # above the formats: named, not imported


@njit(cache=True)
def _underflow(op, x, y, r):
    """A +0 result where the exact result is not zero."""
    if r != 0 or x == 0:
        return False
    if op == O.MUL or op == O.DIV:
        return y != 0
    if op == O.ADD:
        return y != 0 and x != (y ^ _SIGN)
    if op == O.SUB:
        return x != y
    return False


@njit(cache=True, inline="always")
def _price(c, ws):
    """A packed path total (ffp/bus.py) -> clocks with ``ws`` wait states per bus cycle."""
    return (c & CLOCK_MASK) + ws * (c >> BUS_SHIFT)


@njit(cache=True, inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation: the routine's result and V, the call statement plus routine clocks.

    Each routine's ``*_core`` is called directly (one level: numba inlines it into the
    executor; a dispatching layer between them doubled the cost of a step).
    """
    z = np.int64(0)
    t = np.int64(table[op])                     # the call statement (wait states included)
    ws = np.int64(table[WAIT_STATES])
    if op == O.ADD:
        r, v, c = add_core(x, y, 0)
    elif op == O.SUB:
        r, v, c = add_core(x, y ^ _SIGN, SUB_ENTRY)
    elif op == O.MUL:
        r, v, c = mul_core(x, y)
    elif op == O.DIV:
        r, v, c = div_core(x, y)
    elif op == O.CMP:
        r, c = cmp_core(x, y)
        return z, np.int64(r), z, t + _price(c, ws), z
    elif op == O.I2F:
        r, c = from_int_core(n)
        return np.int64(r), z, z, t + _price(c, ws), z
    elif op == O.F2I:
        r, v, c = to_int_core(x)
        return z, np.int64(r), z, t + _price(c, ws), np.int64(OVERFLOW if v else 0)
    elif op == O.SINCOS:
        s, co, c = sincos_core(x)
        return np.int64(s), z, np.int64(co), t + _price(c, ws), z
    elif op == O.NEG:
        return np.int64(neg(x)), z, z, t + _price(cost_neg(x), ws), z
    else:
        return np.int64(abs_(x)), z, z, t + _price(cost_abs(x), ws), z
    if v == 0 and r != 0:                       # the common case: one test
        return np.int64(r), z, z, t + _price(c, ws), z
    flags = 0
    if v:
        flags = DIVZERO if (op == O.DIV and y == 0) else OVERFLOW
    elif _underflow(op, x, y, r):
        flags = UNDERFLOW
    return np.int64(r), z, z, t + _price(c, ws), np.int64(flags)


@njit(cache=True)
def value(w):
    m = w >> 8
    if m == 0:
        return 0.0
    v = float(m) * 2.0 ** ((w & 0x7F) - 88)
    return -v if w & _SIGN else v


class FFP(WordFormat):
    name = "ffp"
    display = "FFP"
    description = ("Motorola Fast Floating Point, the board's REAL: the project's 68000 runtime "
                   "(firmware/runtime/ffp), bit- and cycle-exact")
    capabilities = frozenset({"sincos"})
    exceptions = ("overflow", "underflow", "divzero")
    real_op = real_op
    value = value
    codec = codec
    costs = costs
    bus_model = ("wait states: the statements' and routines' bus cycles measured per block "
                 "(exact per run); the static worst case prices each routine's worst path with "
                 "its own bus cycles, the path chosen again for the wait states (ffp/worst.py: "
                 "attained by an operand for cmp, neg, abs, f2i; for the others the models' "
                 "bound over alternatives no single operand takes together)")

    def prepare(self, program=None):
        """The call statements' clocks per opcode in ``program``'s code profile, then the
        board's wait states (0)."""
        return np.append(super().prepare(program), 0.0)

    def with_wait_states(self, table, wait_states, program=None):
        """``table`` for a board whose memory adds ``wait_states`` clocks to each bus cycle:
        each statement's clocks (in ``program``'s code profile; none: gcc) plus its bus
        cycles times ``wait_states`` (emulator/costs/bus_counts.json), and the routines
        priced the same way (ffp/bus.py)."""
        from smc68k.emulator.costs import bus_counts, profiles
        profile = profiles.of_program(program) if program is not None else None
        out = np.array(table, dtype=float)
        out[:WAIT_STATES] += wait_states * bus_counts.ffp_call_bus(profile)
        out[WAIT_STATES] = wait_states
        return out

    def wcet(self, table, op):
        """The statement's and the routine's worst case: with wait states the routine's
        worst path at that many wait states, priced with its bus cycles (ffp/worst.py)."""
        from . import worst
        ws = int(table[WAIT_STATES])
        return int(np.int64(table[op])) + worst.wcet(op, ws)

    def call_statements(self, profile=None):
        return {op: seq for op, (_, seq) in costs.calls(profile).items()}

    def runtime_sources(self):
        return sorted(RUNTIME_DIR.glob("*.s"))

    def calibrations(self) -> tuple:
        """``ffp_calls.json`` and ``ffp_calls.pascal.json``: the statement around each
        routine in the gcc and the pascal code profile (emulator.calibration.ffp)."""
        pascal = profiles.get("pascal", True)
        return (Calibration(costs.TABLE_PATH, profiles.DEFAULT, f"{_MEASURED}:calls_table"),
                Calibration(costs.table_path(pascal), pascal.name, f"{_MEASURED}:calls_table",
                            {"profile": pascal}))

    def bus_calibrations(self, profile) -> dict:
        """``ffp_calls``: the bus cycles of the statements around the routines in
        ``profile`` (:meth:`with_wait_states` prices them; the routines' own: ffp/bus.py)."""
        return {"ffp_calls": f"{_MEASURED}:call_bus"}


UNIT = FFP()
