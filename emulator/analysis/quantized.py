"""float64 with chosen values quantized: what one value's word and rounding cost, alone.

:class:`Quantized` computes every operation in float64, as the reference does, and then
rounds the results written into the chosen real slots to their fixed-point word: the
value times ``2^f``, rounded by the value's mode (``floor``, ``zero``, ``nearest``,
``even``), held to the word's integers (``±(2^(w-1))``, saturated), times ``2^-f``.  A
chosen constant starts quantized.  Copies (``RMOV``, ``RSEL``, ``RLOAD``) move words as
they are, so a value written only by copies is quantized where its sources are: choose
a copy group whole (emulator.formats.fixed.scaling.copy_groups).

Every other value stays float64, so the run isolates the chosen value's share of a
fixed-point run's error (a one-at-a-time sensitivity, as Fixed-Point Designer's
"precision loss" diagnostics take one).  The format has no 68000 time of its own: a run
takes the fixed run's computation delay with ``delay_s``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.formats.float64.unit import Float64
from smc68k.emulator.formats.float64.unit import real_op as float64_op

__all__ = ["Quantized", "quantize", "ROUNDING_CODES"]

#: The rounding modes by name, as the table holds them.
ROUNDING_CODES = {"floor": 0, "zero": 1, "nearest": 2, "even": 3}

# columns of the table: per op row its result's (and SINCOS's cosine's) quantization, per
# real slot its power-up word's
Q_ON, Q_SCALE, Q_TOP, Q_RND, Q2_ON, Q2_SCALE, Q2_TOP, Q2_RND, S_ON, S_SCALE, S_TOP, S_RND = range(12)
N_COLUMNS = 12


@njit(cache=True, inline="always")
def quantize(v, scale, top, rnd):
    """``v`` on the grid ``1 / scale`` by rounding ``rnd``, within ``±top`` grid units
    (saturated: the most negative word, ``-top - 1``, on the negative side)."""
    t = v * scale
    if rnd == 0:
        t = math.floor(t)
    elif rnd == 1:
        t = math.trunc(t)
    elif rnd == 2:
        t = math.floor(t + 0.5)
    else:
        t = np.rint(t)
    if t > top:
        t = top
    elif t < -top - 1.0:
        t = -top - 1.0
    return t / scale


@njit(cache=True, error_model="numpy", inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation in float64, its result quantized where the table says."""
    r, i, r2, f, c = float64_op(table, k, op, x, y, n)
    if table[k, Q_ON] != 0.0 and r == r:
        r = quantize(r, table[k, Q_SCALE], table[k, Q_TOP], table[k, Q_RND])
    if table[k, Q2_ON] != 0.0 and r2 == r2:
        r2 = quantize(r2, table[k, Q2_SCALE], table[k, Q2_TOP], table[k, Q2_RND])
    return r, i, r2, f, c


class Quantized(Float64):
    """float64 with the real slots ``formats`` names quantized to their fixed-point word
    (its words, exceptions and lack of 68000 time are float64's).

    Parameters
    ----------
    formats : dict
        ``{real slot: (word bits, fraction bits, rounding name)}``; the slots of one
        program (the one :meth:`prepare` is given).
    """
    name = "quantized"
    real_op = real_op

    def __init__(self, formats: dict):
        self.formats = {int(s): (int(w), int(f), str(r)) for s, (w, f, r) in formats.items()}
        shown = ", ".join(f"slot {s} Q{w}.{f} {r}" for s, (w, f, r) in sorted(self.formats.items()))
        self.description = f"float64 with {shown or 'no value'} quantized"

    @staticmethod
    def _grid(w, f, r):
        return 1.0, 2.0 ** f, float(2 ** (w - 1) - 1), float(ROUNDING_CODES[r])

    def prepare(self, program=None) -> np.ndarray:
        """The table: per op row whether its results are quantized and how; per real slot
        its power-up value's."""
        if program is None:
            return np.zeros((1, N_COLUMNS))
        n = max(program.n_ops, len(program.real_init), 1)
        table = np.zeros((n, N_COLUMNS))
        for k in range(program.n_ops):
            op, d, _, _, c = program.code[k, :5].tolist()
            spec = O.SPECS[op]
            if spec.writes == O.REAL and d in self.formats:
                table[k, Q_ON:Q_RND + 1] = self._grid(*self.formats[d])
            if spec.second == "c" and c in self.formats:
                table[k, Q2_ON:Q2_RND + 1] = self._grid(*self.formats[c])
        for s, fmt in self.formats.items():
            table[s, S_ON:S_RND + 1] = self._grid(*fmt)
        return table

    def encode_slots(self, table, slots, x):
        """Power-up words: a chosen slot's value quantized."""
        out = np.array(x, dtype=np.float64)
        for j, s in enumerate(np.asarray(slots, np.int64)):
            if s < len(table) and table[s, S_ON] != 0.0:
                out[j] = quantize(out[j], table[s, S_SCALE], table[s, S_TOP], table[s, S_RND])
        return out
