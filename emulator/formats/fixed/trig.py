"""sin/cos from a ROM table with linear interpolation, as 68000 code of 1990 would do it.

Angle: the argument is in radians, a fixed-point word of any format
(``spec_x``), because that is what the firmware's angles are; it is turned
into a 32-bit binary angle (one turn = 2^32, so the reduction modulo 2pi is the
word's natural wrap) by one multiply by ``TURN_K = round(2^31 / pi)`` and a
right shift by ``frac_bits`` (a 32 x 30-bit product: four ``MULU.W``).

Table: ``2^index_bits`` intervals over a quarter wave (entries sin(k·pi/2/N),
k = 0..N, the other quadrants by symmetry) or over a full wave (k = 0..N, the
last entry repeating the first so that no index wraps), signed entries of
``entry_bits`` (16 or 32) with ``entry_bits - 2`` fraction bits so that ±1 is
exact.  Interpolation: ``T[i] + (T[i+1] - T[i]) · u`` with ``u`` the next
``INTERP_BITS`` (16) bits of the phase (one ``MULU.W``/``MULS.W`` for 16-bit
entries), rounded once into ``spec_out``, which must hold ±1 (signed, fraction
length at most ``word_bits - 2``); so no result overflows.

Error bound (:meth:`SineTable.error_bound`), against the exact sin/cos of the
argument's value θ: interpolation h²/8 · max|sin''| = h²/8 (h the table step
in radians); table rounding 2^-(entry_bits-1) (round to nearest, plus 2^-50 for
the float64 sine it is made from); the angle: the dropped phase bits (below one
kept unit, 2pi · 2^(sh-16) / 2^32 with sh phase bits per interval) and the
conversion (|TURN_K - 2^31/pi| <= 1/2 and the floor: (|θ|/2 + 1) · 2pi/2^32),
each times max|sin'| = 1; result rounding: one lsb of ``spec_out`` (floor, zero)
or half of it (nearest, even).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit

from smc68k.emulator.errors import require

from .rounding import round_fit
from .specialize import INTERP_BITS, NEAREST, EVEN

__all__ = ["SineTable", "TURN_K", "phase_of", "interpolate", "sin_phase", "sincos", "rom_bytes"]

M32 = 0xFFFFFFFF
QUARTER = 1 << 30
#: 2^32 / (2 pi), the binary angle of one radian, as a 30-bit integer.
TURN_K = round(2 ** 31 / math.pi)
ENTRY_BITS = (16, 32)
INDEX_BITS = (2, 14)


@dataclass(frozen=True)
class SineTable:
    """The ROM sine table.

    Parameters
    ----------
    index_bits : int
        ``2^index_bits`` intervals over the span, 2 .. 14.
    quarter : bool
        Span a quarter wave (default; symmetry gives the rest) or a full wave.
    entry_bits : int
        16 or 32: bits of one ROM entry (fraction ``entry_bits - 2``).
    """

    index_bits: int = 8
    quarter: bool = True
    entry_bits: int = 16

    def __post_init__(self):
        lo, hi = INDEX_BITS
        require(isinstance(self.index_bits, int) and lo <= self.index_bits <= hi, "index_bits",
                f"an integer {lo} .. {hi}", self.index_bits)
        require(isinstance(self.quarter, bool), "quarter", "True or False", self.quarter)
        require(self.entry_bits in ENTRY_BITS, "entry_bits", "16 or 32", self.entry_bits)

    @property
    def intervals(self) -> int:
        return 1 << self.index_bits

    @property
    def frac_bits(self) -> int:
        return self.entry_bits - 2

    @property
    def step_rad(self) -> float:
        """h, the angle between two entries."""
        return (math.pi / 2 if self.quarter else 2 * math.pi) / self.intervals

    @cached_property
    def entries(self) -> np.ndarray:
        """The N + 1 ROM words (int64), round(sin(k h) · 2^frac_bits)."""
        h = self.step_rad
        return np.array([round(math.sin(k * h) * 2 ** self.frac_bits)
                         for k in range(self.intervals + 1)], dtype=np.int64)

    @property
    def rom_bytes(self) -> int:
        return (self.intervals + 1) * self.entry_bits // 8

    def kernel_args(self) -> tuple:
        """``(table, index_bits, quarter, table_frac)`` as :func:`sincos` takes them."""
        return self.entries, self.index_bits, int(self.quarter), self.frac_bits

    def error_bound(self, spec_out, max_abs_angle: float) -> float:
        """Bound on |result - sin θ| (and cos) for |θ| <= ``max_abs_angle`` (see the module)."""
        h = self.step_rad
        span_bits = 30 if self.quarter else 32
        dropped = max(span_bits - self.index_bits - INTERP_BITS, 0)
        unit = 2 * math.pi / 2 ** 32
        angle = (2 ** dropped + max_abs_angle / 2 + 1) * unit
        table = 2.0 ** -(self.frac_bits + 1) + 2.0 ** -50
        result = spec_out.lsb / 2 if spec_out.rounding_code in (NEAREST, EVEN) else spec_out.lsb
        return h * h / 8 + table + angle + result


def rom_bytes(table: SineTable) -> int:
    """ROM bytes the table occupies: (2^index_bits + 1) entries of entry_bits / 8 bytes."""
    return table.rom_bytes


@njit(cache=True)
def phase_of(x, fx):
    """The 32-bit binary angle floor(x · 2^-fx / (2 pi) · 2^32) mod 2^32, via TURN_K.

    ``|x| <= 2^32`` so the product is below 2^62.
    """
    p = x * TURN_K
    if fx >= 63:
        p = -1 if p < 0 else 0
    elif fx >= 0:
        p >>= fx
    else:
        p = 0 if fx <= -32 else (p & M32) << -fx
    return p & M32


@njit(cache=True)
def interpolate(p, table, index_bits, quarter):
    """``(neg, num, ubits, u)``: sin of binary angle ``p`` as ``±num · 2^-(tf + ubits)``, read
    from the table and interpolated by the ``ubits`` phase bits ``u`` below the index."""
    neg = False
    if quarter:
        quad = p >> 30
        r = p & (QUARTER - 1)
        if quad & 1:
            r = QUARTER - r                 # sin(pi - t) = sin t: the table read backwards
        neg = quad >= 2                     # sin(t + pi) = -sin t
        sh = 30 - index_bits
    else:
        r = p
        sh = 32 - index_bits
    i = r >> sh
    rest = r & ((1 << sh) - 1)
    ubits = min(sh, INTERP_BITS)
    u = rest >> (sh - ubits)
    t0 = table[i]
    num = t0 << ubits
    if u != 0:
        num += (table[i + 1] - t0) * u
    return neg, num, ubits, u


@njit(cache=True)
def sin_phase(p, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf):
    """sin of binary angle ``p`` (0 .. 2^32 - 1) from the table, as a word of the output format."""
    neg, num, ubits, _ = interpolate(p, table, index_bits, quarter)
    return round_fit(neg != (num < 0), abs(num), fo - tf - ubits, False, False, wo, so, rnd, ovf)[0]


@njit(cache=True)
def sincos(x, fx, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf):
    """``(sin, cos)`` words of the angle ``x · 2^-fx`` radians (cos: a quarter turn on)."""
    p = phase_of(x, fx)
    s = sin_phase(p, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf)
    c = sin_phase((p + QUARTER) & M32, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf)
    return s, c
