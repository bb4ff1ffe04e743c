"""The fixed format's own error per operation: what each statement's code can lose.

The local error model of :mod:`emulator.analysis.roundoff` for a prepared fixed-point
program, read from each row's formats and, for the native code, from the statement's
parameters (:mod:`.native`), so that the model follows the code the board runs.
``R`` is the rounding's share of the result's lsb ``u``: 1/2 for ``nearest`` and
``even``, 1 for ``floor`` and ``zero`` (a bare shift or truncation loses less than one).

Native statements (:mod:`.native`'s docstring says what each does):

- a sum of one format in its word: exact; otherwise an operand floor-shifted to the
  common fraction ``g`` loses below ``2^-g``, and a right shift into the result rounds
  (``R u``); a left shift is exact;
- negation, abs, a conversion from an integer, a 16 x 16 product: ``R u`` where a right
  shift rounds, else exact;
- a product of magnitudes with a long operand: its ``MULU.W`` partial products floored
  at ``2^-(fa+fb-16)`` (32 x 16), or short of the floor at ``2^-(fa+fb-32)`` by at most
  one more unit with the low x low product dropped (32 x 32), then the rounding shift;
- a quotient: the dividend pre-shifted or the integer quotient floored (one unit of the
  result) and the quotient rounded or its fraction cut at 16 bits
  (``2^max(k-16, 0)`` units), and a long divisor used by its high word
  (``2^(16-fb)`` more on the divisor);
- sin/cos: the angle's long by its high word (``2^(16-fa)``), the binary angle
  ``SIN_K`` makes (its relative error times the largest angle the word holds) floored
  twice at most (2 units of 2π/2^16); then the table (entries rounded to nearest,
  ``2^-(tf+1)``), the linear interpolation (``h²/8``) and its floor-shifted product
  (``2^-tf``), then the rounding into the result.

The exact code rounds each exact result once (``R u``, 0 where the result's fraction
holds it exactly), its sine as :meth:`.trig.SineTable.error_bound` says.
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.analysis.roundoff import LocalErrors

from . import native as N
from .layout import COLUMNS, MODE, NATIVE, NP
from .spec import FixedSpec
from .specialize import EVEN, NEAREST, ROUNDING

__all__ = ["local_errors"]

_NAMES = {code: name for name, code in ROUNDING.items()}


def _share(rnd) -> float:
    return 0.5 if int(rnd) in (NEAREST, EVEN) else 1.0


def _u(f) -> float:
    return 2.0 ** -int(f)


def _native_row(row, par, table0, cols):
    """``(out, second, operand_a, operand_b)`` of one native statement."""
    op, fa, fb, fo, fc = (int(row[cols[n]]) for n in ("op", "fa", "fb", "fo", "fc"))
    wa, wb, wc = (int(row[cols[n]]) for n in ("wa", "wb", "wc"))
    R = _share(row[cols["rnd"]])
    kind = int(par[N.P_KIND])
    s = int(par[N.P_S])
    out = second = ea = eb = 0.0
    if kind in (N.K_SUM, N.K_CMP):
        ka, kb = int(par[N.P_KA]), int(par[N.P_KB])
        if int(par[N.P_SWAP]):                  # the statement took b first
            ka, kb = kb, ka
        g = fa + ka
        ea, eb = (_u(g) if ka < 0 else 0.0), (_u(g) if kb < 0 else 0.0)
        if kind == N.K_SUM:
            need = g - fo
            out = (R * _u(fo) if need > 0 else 0.0) + (_u(g - 31) if need > 31 else 0.0)
    elif kind in (N.K_NEGABS, N.K_I2F, N.K_MUL16):
        out = R * _u(fo) if s > 0 else 0.0
    elif kind == N.K_MULM:
        k = int(par[N.P_K])
        floor = _u(fa + fb - 16) if k == 16 else 2 * _u(fa + fb - 32)
        out = floor + (R * _u(fo) if s > 0 else 0.0)
    elif kind == N.K_DIV:
        jb, k = int(par[N.P_JB]), int(par[N.P_K])
        if abs(fo - fa + fb - jb) > 31:          # the scaling is beyond the code's shifts
            out = math.inf
        else:
            out = _u(fo) * (2.0 if k <= 16 else 2.0 ** (k - 16) + 1)
        eb = _u(fb - 16) if jb else 0.0
    elif kind == N.K_SINCOS:
        index_bits, tf = int(table0[cols["index_bits"]]), int(table0[cols["table_frac"]])
        turn = 2 * math.pi / 2 ** 16
        largest = 2.0 ** (wa - 1 - fa)
        k_rel = abs(N.SIN_K * 2 * math.pi / 2 ** 17 - 1)
        ea = (_u(fa - 16) if wa == 32 else 0.0) + k_rel * largest + 2 * turn
        h = (math.pi / 2) / 2 ** index_bits
        table = 2.0 ** -(tf + 1) + h * h / 8 + 2.0 ** -tf
        out = table + (R * _u(fo) if fo < tf else 0.0)
        second = table + (R * _u(fc) if fc < tf else 0.0)
    return out, second, ea, eb


def _exact_row(row, cols, sine):
    """``(out, second, 0, 0)`` of one exact statement."""
    op, fa, fb, fo, fc = (int(row[cols[n]]) for n in ("op", "fa", "fb", "fo", "fc"))
    wa, wo, wc = (int(row[cols[n]]) for n in ("wa", "wo", "wc"))
    rnd = int(row[cols["rnd"]])
    R = _share(rnd)
    exact = {O.ADD: fo >= max(fa, fb), O.SUB: fo >= max(fa, fb), O.MUL: fo >= fa + fb,
             O.NEG: fo >= fa, O.ABS: fo >= fa, O.I2F: fo >= 0}
    if op == O.SINCOS:
        largest = 2.0 ** (wa - 1 - fa)
        return (sine.error_bound(FixedSpec(wo, fo, rounding=_NAMES[rnd]), largest),
                sine.error_bound(FixedSpec(wc, fc, rounding=_NAMES[rnd]), largest), 0.0, 0.0)
    if op in (O.CMP, O.F2I):
        return 0.0, 0.0, 0.0, 0.0
    return (0.0 if exact.get(op, False) else R * _u(fo)), 0.0, 0.0, 0.0


def local_errors(unit, program, table) -> LocalErrors:
    """Each operation's own error in ``unit`` (a FixedFormat with its scaling; ``table``
    its prepared table of ``program``), and each constant's quantization error."""
    cols = {name: i for i, name in enumerate(COLUMNS)}
    n = program.n_ops
    out, second, ea, eb = (np.zeros(n) for _ in range(4))
    for k in range(n):
        if not O.IS_RUNTIME[int(program.code[k, 0])]:
            continue
        row = table[k]
        if int(row[MODE]) == NATIVE:
            e = _native_row(row, row[NP:NP + N.N_PARAMS], table[0], cols)
        else:
            e = _exact_row(row, cols, unit.sine)
        out[k], second[k], ea[k], eb[k] = e
    consts = np.nonzero(program.real_is_const)[0]
    const = np.zeros(len(program.real_init))
    if len(consts):
        values = np.asarray(program.real_init, float)[consts]
        words = unit.encode_slots(table, consts, values)
        const[consts] = np.abs(unit.decode_slots(table, consts, words) - values)
    return LocalErrors(out, second, ea, eb, const)
