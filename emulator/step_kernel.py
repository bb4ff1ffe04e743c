"""The executor's kernel, compiled once per number format (see :func:`emulator.executor.executor_for`).

This module is a template: ``real_op``, ``value`` and ``ZERO`` (the format's
kernel, its word-to-real kernel and its zero word) and ``LOG_RANGES`` (whether
this copy records the slot ranges: a constant, so the copy that does not pays
nothing for it) are globals that :func:`emulator.jitcache.specialize` sets in a
private copy of it before compiling.  Nothing here knows a format by name.

Slots: ``rw`` holds the words of the real slots (the format's ``word_dtype``),
``iv`` the 68000's integers.  Every operation adds its clocks in one place:
the format's ``real_op`` for RUNTIME opcodes (the call and the code around it),
``inline_cost`` for the rest, at the clocks of the branch path it takes.
"""
import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.costs.profiles import C_FRAME
from smc68k.emulator.costs.statements import inline_path
from smc68k.emulator.peripherals import wrap_diff
from smc68k.emulator.program import C_A, C_B, C_C, C_DST, C_OP

__all__ = ["execute", "execute_ops"]

# the opcode table's facts as bit masks (emulator.ops): one shift per test
_RUNTIME = O.RUNTIME_MASK
_WRITES_INT = O.WRITES_INT_MASK
_READS_X = O.READS_REAL_A_MASK
_READS_Y = O.READS_REAL_B_MASK
_SECOND_C = O.SECOND_C_MASK


@njit(cache=True)
def _wrap32(x):
    return ((x + 0x80000000) & 0xFFFFFFFF) - 0x80000000


@njit(cache=True)
def _integer_op(op, a, b, c):
    """Inline 68000 integer code (the same in every format)."""
    if op == O.IADD:
        return _wrap32(a + b)
    if op == O.ISUB:
        return _wrap32(a - b)
    if op == O.IAND:
        return a & b
    if op == O.IXOR:
        return a ^ b
    if op == O.ICLAMP:
        return min(max(a, b), c)
    if op == O.IMOV:
        return a
    if op == O.ILT:
        return 1 if a < 0 else 0
    return 1 if a == 0 else 0          # IEQ0


@njit(cache=True)
def _log_real(acc, slot, w):
    v = value(w)  # noqa: F821  (bound per format)
    if v < acc.real_lo[slot]:
        acc.real_lo[slot] = v
    if v > acc.real_hi[slot]:
        acc.real_hi[slot] = v


@njit(cache=True)
def _log_int(acc, slot, v):
    if v < acc.int_lo[slot]:
        acc.int_lo[slot] = v
    if v > acc.int_hi[slot]:
        acc.int_hi[slot] = v


@njit(cache=True)
def _count_events(op_flags, k, flags):
    for bit in range(op_flags.shape[1]):
        if (flags >> bit) & 1:
            op_flags[k, bit] += 1


@njit(cache=True, error_model="numpy")
def execute(table, code, rw, iv, inline_cost, acc):
    """Run ``code`` once on the slots; return the step's 68000 clocks.

    ``table``: the format's prepared table; ``acc``: an
    :class:`emulator.executor.Accumulators` (per-operation clocks and exception
    events, and the slot ranges in the copy compiled with ``LOG_RANGES``).
    """
    return _execute(table, code, 0, code.shape[0], rw, iv, inline_cost, acc)


@njit(cache=True, error_model="numpy")
def execute_ops(table, code, k0, k1, rw, iv, inline_cost, acc):
    """Run operations ``k0 .. k1 - 1`` of ``code`` (their indices are the program's, as a
    format's table may hold a row per operation); return their clocks."""
    return _execute(table, code, k0, k1, rw, iv, inline_cost, acc)


@njit(cache=True, error_model="numpy", inline="always")
def _execute(table, code, k0, k1, rw, iv, inline_cost, acc):
    total = 0
    for k in range(k0, k1):
        op = code[k, C_OP]
        d, a, b, c = code[k, C_DST], code[k, C_A], code[k, C_B], code[k, C_C]
        if _RUNTIME >> op & 1:
            x = rw[a] if _READS_X >> op & 1 else ZERO  # noqa: F821
            y = rw[b] if _READS_Y >> op & 1 else ZERO  # noqa: F821
            n = 0 if _READS_X >> op & 1 else iv[a]
            r, ir, second, cy, flags = real_op(table, k, op, x, y, n)  # noqa: F821
            if _WRITES_INT >> op & 1:
                iv[d] = ir
            else:
                rw[d] = r
                if _SECOND_C >> op & 1:
                    rw[c] = second
            if flags != 0:
                _count_events(acc.op_flags, k, flags)
        else:
            if op == O.RSEL:
                rw[d] = rw[b] if iv[a] != 0 else rw[c]
                path = inline_path(op, iv[a], 0, 0)
            elif op == O.RLOAD:
                rw[d] = rw[a + min(max(iv[b], 0), c - 1)]
                path = inline_path(op, 0, iv[b], c)
            elif op == O.RMOV:
                rw[d] = rw[a]
                path = 0
            elif op == O.IDIFF:                 # c: the port width, a constant
                iv[d] = wrap_diff(iv[a], iv[b], c)
                path = inline_path(op, 0, 0, c)
            else:
                path = inline_path(op, iv[a], iv[b], iv[c])
                iv[d] = _integer_op(op, iv[a], iv[b], iv[c])
            cy = inline_cost[op, path]          # the branch path this operation takes
        if code.shape[1] > C_FRAME:             # a code profile's procedure entry / exit clocks
            cy += code[k, C_FRAME]
        if LOG_RANGES:  # noqa: F821  (bound per copy)
            if _WRITES_INT >> op & 1:
                _log_int(acc, d, iv[d])
            else:
                _log_real(acc, d, rw[d])
                if _SECOND_C >> op & 1:
                    _log_real(acc, c, rw[c])
        acc.op_sum[k] += cy
        if cy < acc.op_min[k]:
            acc.op_min[k] = cy
        if cy > acc.op_max[k]:
            acc.op_max[k] = cy
        total += cy
    return total
