"""The ieee32 format as a unit: binary32 as libgcc's lb1sf68 computes it, and its exact costs.

Exception events, read from the operands and the result (lb1sf68 keeps no
sticky flags a caller could test, so these are what IEEE 754 would have raised):
**overflow** a result with exponent 255 from finite operands (an infinity, or
the NaN pattern of lb1sf68's add carry, specialize.py item 2); **divzero** a
finite non-zero number divided by zero; **invalid** a NaN from operands that are
not NaNs (inf - inf, 0 · inf, 0 / 0, inf / inf), and F2I of a NaN or of a value
beyond int32 (saturated); **underflow** a product or quotient of finite non-zero
operands that comes out subnormal or zero (IEEE 754's tininess, without its
inexact condition).  lb1sf68 has no sine/cosine routine: the firmware builds them
from the primitives (firmware/runtime/mathlib.py).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.costs import profiles
from smc68k.emulator.formats.unit import (DIVZERO, INVALID, OVERFLOW, UNDERFLOW, Calibration,
                                          WordFormat)

from . import codec, costs, kernels
from .fields import EXP_MAX, FRAC_BITS, FRAC_MASK, MAG_MASK

__all__ = ["IEEE32", "UNIT", "real_op", "value", "events"]

_MEASURED = "smc68k.emulator.calibration.ieee32"     # above the formats: named, not imported


@njit(cache=True)
def events(op, x, y, r):
    """The exception events of ``r = x op y`` (ADD, SUB, MUL, DIV) as a bit set."""
    ex, ey, er = x >> FRAC_BITS & EXP_MAX, y >> FRAC_BITS & EXP_MAX, r >> FRAC_BITS & EXP_MAX
    fin_x, fin_y = ex != EXP_MAX, ey != EXP_MAX
    nan_in = (not fin_x and x & FRAC_MASK != 0) or (not fin_y and y & FRAC_MASK != 0)
    zero_x, zero_y = x & MAG_MASK == 0, y & MAG_MASK == 0
    if op == O.DIV and fin_x and zero_y:
        return INVALID if zero_x else DIVZERO
    if er == EXP_MAX:
        if fin_x and fin_y:
            return OVERFLOW
        if r & FRAC_MASK != 0 and not nan_in:
            return INVALID
        return 0
    if er == 0 and (op == O.MUL or op == O.DIV) and fin_x and fin_y and not (zero_x or zero_y):
        return UNDERFLOW
    return 0


@njit(cache=True, inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation: lb1sf68's result, the clocks of statement and routine."""
    z = np.int64(0)
    flags = z
    word, integer = z, z
    if op == O.I2F:
        word = np.int64(kernels.from_int(n))
        return word, z, z, costs.cycles(table, op, n, y), z
    if op == O.CMP:
        integer = np.int64(kernels.cmp(x, y))
    elif op == O.F2I:
        integer = np.int64(kernels.to_int(x))
        e = x >> FRAC_BITS & EXP_MAX
        if e >= 127 + 31 and not (x == 0xCF000000):        # NaN, inf, |x| >= 2^31 (not -2^31)
            flags = np.int64(INVALID)
    elif op == O.NEG:
        word = np.int64(kernels.neg(x))
    elif op == O.ABS:
        word = np.int64(kernels.abs_(x))
    else:
        if op == O.ADD:
            word = np.int64(kernels.add(x, y))
        elif op == O.SUB:
            word = np.int64(kernels.sub(x, y))
        elif op == O.MUL:
            word = np.int64(kernels.mul(x, y))
        else:
            word = np.int64(kernels.div(x, y))
        er = word >> FRAC_BITS & EXP_MAX
        if er == 0 or er == EXP_MAX:            # only a zero, subnormal, inf or NaN has events
            flags = np.int64(events(op, x, y, word))
    return word, integer, z, costs.cycles(table, op, x, y), flags


@njit(cache=True)
def value(w):
    s = -1.0 if w >> 31 else 1.0
    e = w >> FRAC_BITS & EXP_MAX
    f = w & FRAC_MASK
    if e == EXP_MAX:
        return s * np.inf if f == 0 else np.nan
    if e == 0:
        return s * f * 2.0 ** -149
    return s * (f | (1 << FRAC_BITS)) * 2.0 ** (e - 150)


class IEEE32(WordFormat):
    name = "ieee32"
    display = "lb1sf68 (IEEE)"
    bus_model = ("wait states: the routines' bus cycles counted as their code runs (exact per "
                 "run), the statements' measured (lb1sf68_bus.json); the static worst case "
                 "adds the largest routine bus count measured (a bound)")
    description = ("IEEE 754 binary32 as libgcc's 68000 soft-float (lb1sf68) computes it, "
                   "costs exact: the routines' own code run for its clocks")
    opcodes = frozenset(O.RUNTIME_OPS) - {O.SINCOS}
    exceptions = ("overflow", "underflow", "invalid", "divzero")
    runtime_needs = ("libgcc",)
    real_op = real_op
    value = value
    codec = codec
    costs = costs

    def with_wait_states(self, table, wait_states, program=None):
        """``table`` for a board with ``wait_states`` (costs.with_wait_states: the routines'
        bus cycles counted as they run)."""
        from smc68k.emulator.costs import profiles
        profile = profiles.of_program(program) if program is not None else None
        return costs.with_wait_states(table, wait_states, profile)

    def call_statements(self, profile=None):
        return costs.call_statements(profile=profile)

    def runtime_sources(self):
        from smc68k.emulator.iss import lb1sf68
        rewritten, _ = lb1sf68.sources()
        return [*rewritten, *lb1sf68.our_sources()]

    def calibrations(self) -> tuple:
        """``lb1sf68.json``, the routines and their gcc statements (sampled, checked and
        searched: it takes calibrate's ``samples``, ``seed`` and ``search``), and
        ``lb1sf68.pascal.json``, the pascal statements (emulator.calibration.ieee32)."""
        pascal = profiles.get("pascal", True)
        return (Calibration(costs.TABLE_PATH, profiles.DEFAULT, f"{_MEASURED}:table",
                            options=("samples", "seed", "search")),
                Calibration(costs.table_path(pascal), pascal.name, f"{_MEASURED}:calls_table",
                            {"profile": pascal}))


UNIT = IEEE32()
