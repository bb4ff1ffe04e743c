"""Seeded operand samples for calibrating and checking the runtime cost models.

The distribution is what a control loop feeds its arithmetic, plus a share of
arbitrary bit patterns so that every path of a routine is visited:

- ``control_share`` of the words: random sign, biased exponent uniform within
  ``±exp_span`` of 1.0's (127), uniform 23-bit fraction;
- the rest: uniform 32-bit patterns (NaNs, infinities, subnormals and extreme
  exponents included, in their natural proportions).

Integer operands (I2F) are random-signed with a log-uniform magnitude below
2^31.  :func:`directed` gives the boundary cases (signed zeros, infinities,
NaNs, subnormals, extreme normals, ties) that are always measured as well.
"""
from __future__ import annotations

import numpy as np

from smc68k.emulator import ops

__all__ = ["operands", "directed", "BINARY", "UNARY"]

BINARY = (ops.ADD, ops.SUB, ops.MUL, ops.DIV, ops.CMP)
UNARY = (ops.NEG, ops.ABS, ops.I2F, ops.F2I)


def _floats(rng: np.random.Generator, n: int, control_share: float, exp_span: int) -> np.ndarray:
    sign = rng.integers(0, 2, n, dtype=np.int64)
    exp = rng.integers(127 - exp_span, 127 + exp_span + 1, n, dtype=np.int64)
    frac = rng.integers(0, 1 << 23, n, dtype=np.int64)
    words = (sign << 31) | (exp << 23) | frac
    uniform = rng.integers(0, 1 << 32, n, dtype=np.int64)
    pick = rng.random(n) < control_share
    return np.where(pick, words, uniform)


def _ints(rng: np.random.Generator, n: int) -> np.ndarray:
    bits = rng.integers(0, 32, n)
    mag = np.floor(2.0 ** (bits + rng.random(n))).astype(np.int64)
    mag = np.minimum(mag, (1 << 31) - 1)
    sign = rng.integers(0, 2, n).astype(bool)
    vals = np.where(sign, -mag, mag)
    vals[rng.random(n) < 0.02] = 0
    return vals & 0xFFFFFFFF


def operands(opcode: int, n: int, seed: int, control_share: float = 0.8,
             exp_span: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """``n`` operand pairs (a, b) as int64 words for ``opcode`` (b is 0 for unary ops).

    I2F's ``a`` is an int32 in two's complement (0 .. 2^32 - 1).  The stream depends
    only on (opcode, n, seed).
    """
    rng = np.random.default_rng([int(seed), int(opcode)])
    if opcode == ops.I2F:
        return _ints(rng, n), np.zeros(n, np.int64)
    a = _floats(rng, n, control_share, exp_span)
    b = _floats(rng, n, control_share, exp_span) if opcode in BINARY else np.zeros(n, np.int64)
    return a, b


_SPECIAL = (0x00000000, 0x80000000, 0x7F800000, 0xFF800000, 0x7FC00000, 0xFFFFFFFF, 0x7F800001,
            0x00000001, 0x80000001, 0x007FFFFF, 0x807FFFFF, 0x00400000, 0x00800000, 0x80800000,
            0x7F7FFFFF, 0xFF7FFFFF, 0x3F800000, 0xBF800000, 0x3F800001, 0x3FFFFFFF, 0x3F7FFFFF,
            0x4B000000, 0x4B000001, 0x4EFFFFFF, 0x4F000000, 0xCF000000, 0xCF000001, 0x3F000000,
            0x34000000, 0x0C800000, 0x33800000, 0x3FAAAAAB, 0x40490FDB)


def directed(opcode: int) -> tuple[np.ndarray, np.ndarray]:
    """Boundary operands for ``opcode``: every pair of the special words (binary ops)."""
    s = np.array(_SPECIAL, np.int64)
    if opcode == ops.I2F:
        ints = [0, 1, -1, 2, 3, 7, 255, 256, 0x7FFF, 0x8000, 0xFFFF, 0x10000, 0xFFFFFF,
                0x1000000, 0x1000001, 0x1000003, 0x1FFFFFF, 0x2000002, 0x7FFFFF80, 0x7FFFFFC0,
                0x7FFFFFFF, -0x80000000, -0x7FFFFFFF, -0x1000001, -3]
        return np.array(ints, np.int64) & 0xFFFFFFFF, np.zeros(len(ints), np.int64)
    if opcode in BINARY:
        a, b = np.meshgrid(s, s, indexing="ij")
        return a.ravel(), b.ravel()
    return s, np.zeros(len(s), np.int64)
