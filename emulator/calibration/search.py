"""The worst-case search of the ieee32 routines, run on their replayed code.

lb1sf68's clocks per operand pair come from its own code (emulator.formats.ieee32.replay),
exact and a few microseconds a pair, so the search for each operation's slowest pair can
look far wider than the instruction-level 68000 allows: :func:`slowest` takes the slowest
of a wide seeded sample (:func:`emulator.calibration.sampling.operands`) and the
calibration's own measured cases, then climbs from them by flipping one to three random
bits of an operand at a time (:func:`climb`), keeping a pool of the slowest pairs found.
The result is the slowest pair found, not a bound; ``smc68k calibrate`` confirms its clocks
on the ISS before it stores them.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from smc68k.emulator import ops
from smc68k.emulator.formats.ieee32 import costs

from . import sampling

__all__ = ["climb", "slowest", "POOL"]

POOL = 8            # pairs the climb keeps and starts from


@njit(cache=True)
def _totals(table, opcode, a, b):
    out = np.empty(a.shape[0], np.int64)
    for i in range(a.shape[0]):
        out[i] = costs.cycles(table, opcode, a[i], b[i])
    return out


@njit(cache=True)
def climb(table, opcode, pool_t, pool_a, pool_b, steps, seed, binary):
    """``steps`` bit-flip moves from the pool (totals ``pool_t``, words ``pool_a``,
    ``pool_b``, changed in place): each flips 1-3 random bits of a random pool pair (of
    either word if ``binary``) and replaces the pool's fastest pair if it is slower."""
    np.random.seed(seed)
    n = pool_t.shape[0]
    for _ in range(steps):
        k = np.random.randint(n)
        x, y = pool_a[k], pool_b[k]
        for _j in range(np.random.randint(1, 4)):
            bit = np.int64(1) << np.random.randint(32)
            if binary and np.random.random() < 0.5:
                y ^= bit
            else:
                x ^= bit
        t = costs.cycles(table, opcode, x, y)
        low = 0
        for j in range(1, n):
            if pool_t[j] < pool_t[low]:
                low = j
        if t > pool_t[low]:
            pool_t[low], pool_a[low], pool_b[low] = t, x, y


def slowest(table, opcode: int, a, b, steps: int, seed: int, wide: int = 200_000):
    """(total, a, b) of the slowest pair found for ``opcode``: the pool starts from the
    slowest of ``a``, ``b`` (the measured cases) and of ``wide`` seeded pairs, then
    :func:`climb` runs ``steps`` moves."""
    wa, wb = sampling.operands(opcode, wide, int(seed) * 1000 + 11)
    ca = np.concatenate([np.asarray(a, np.int64), wa])
    cb = np.concatenate([np.asarray(b, np.int64), wb])
    totals = _totals(table, opcode, ca, cb)
    order = np.argsort(-totals, kind="stable")[:POOL]
    pool_t, pool_a, pool_b = totals[order].copy(), ca[order].copy(), cb[order].copy()
    binary = opcode in (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.CMP)
    climb(table, opcode, pool_t, pool_a, pool_b, steps, (int(seed) * 64 + opcode) % 2**32,
          binary)
    k = int(np.argmax(pool_t))
    return int(pool_t[k]), int(pool_a[k]), int(pool_b[k])
