"""Operands aimed at the FFP runtime's rare paths, and the proof that sincos needs no 32-bit step.

Random operands leave some blocks of ``firmware/runtime/ffp`` unexecuted, so
``smc68k verify-ffp`` would not check them against the model.  Each generator below
works out, from the routine's own arithmetic (the method comments of its source),
operands that take such a block:

- ``ffp_mul`` ``.Lrcarry``: the rounding carry.  R = floor(P / 2^16) of the
  48-bit product P = ma·mb is normalised to bit 31 and rounded with +0x80; it
  carries out of 32 bits exactly when P ∈ [2^47 − 2^22, 2^47) (the branch without
  normalisation would need P ≥ 2^48 − 2^23, above (2^24 − 1)^2).
- ``ffp_div`` ``.Lq0ovf``: the second quotient digit's ``DIVU`` overflows when the
  first remainder R1 = A·2^16 mod V is at least vh·2^16 (V = mb·2^8 = [vh : vl],
  A = ma·2^7, or ma·2^6 when ma ≥ mb); a window of width vl below V, about one
  case in 2^16 at random.  The digit is then 0xFFFF, or 0xFFFE when
  V < (V − R1)·2^16: both outcomes are generated.

``ffp_sincos`` normalises |u| = [D1 : D2] at ``.Lnorm`` with a 16-bit step and a
bit loop, and no 32-bit step for a zero top long D1 (the loop would not end on
|u| = 0): :func:`least_reduced_top_long` shows, for every mantissa and every
exponent that reaches ``.Lnorm`` (53..127, the sign does not matter), that D1 is
never below 5.  It runs the routine's steps 2-3 as the routine does: Q =
Mw·W / 2^32, for e >= 64 shifted left by s and complemented when the fraction is
1/2 or more, for e < 64 (``.Lsmall``) Q itself, above 2^62; the truncation of
the routine's partial products moves Q by less than 3 units, at most 1 in D1.
The block that once handled a zero D1 was never run by any FFP word and is gone,
so ``verify-ffp`` runs every instruction of every routine.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["directed", "least_reduced_top_long", "SINCOS_SOURCE", "NORM_EXPONENTS"]

SINCOS_SOURCE = Path(__file__).resolve().parents[2] / "firmware" / "runtime" / "ffp" / "sincos.s"

# the exponents whose sincos reaches .Lnorm: e <= 52 returns x and 1 at once
NORM_EXPONENTS = range(53, 128)

_MANTISSAS = np.arange(1 << 23, 1 << 24, dtype=np.uint64)
_EXP = 64          # FFP exponent bias: x = m * 2^(e - 64 - 24)


def _word(m: int, e: int, negative: bool = False) -> int:
    return (m << 8) | (0x80 if negative else 0) | e


def _mul_rounding_carries(count: int = 6) -> list[tuple[int, int]]:
    """Pairs whose product's mantissa rounds up to 2^24 (``.Lrcarry``)."""
    low, high = (1 << 47) - (1 << 22), 1 << 47
    out = []
    for ma in range(0xB504F3, 1 << 24, 104729):  # mantissas from about sqrt(2) * 2^23 up
        mb = -(-low // ma)                       # ceil: the least mb with ma*mb >= low
        if (1 << 23) <= mb < (1 << 24) and ma * mb < high:
            out += [(_word(ma, 64), _word(mb, 65)), (_word(mb, 70, True), _word(ma, 60))]
        if len(out) >= count:
            break
    return out


def _div_second_digit_overflows(per_outcome: int = 3) -> list[tuple[int, int]]:
    """Pairs whose second quotient digit overflows DIVU, each outcome (0xFFFF, 0xFFFE)."""
    out = []
    for mb in (0x8000FF, 0xC3A5F7, 0xFFFFFF):
        v = np.uint64(mb << 8)
        vh = int(v) >> 16
        ma = _MANTISSAS
        a = np.where(ma < mb, ma << np.uint64(7), ma << np.uint64(6))
        r1 = (a << np.uint64(16)) % v
        hit = r1 >= np.uint64(vh << 16)
        ffff = hit & (v >= ((v - r1) << np.uint64(16)))
        for digit in (ffff, hit & ~ffff):
            for i in np.nonzero(digit)[0][:per_outcome]:
                out.append((_word(int(ma[i]), 66), _word(mb, 63, negative=bool(i & 1))))
    return out


def directed(routine: str) -> list[tuple[int, int]]:
    """Operand pairs (b = 0 for one-operand routines) that reach ``routine``'s rare blocks."""
    if routine == "mul":
        return _mul_rounding_carries()
    if routine == "div":
        return _div_second_digit_overflows()
    return []


def _windows(source: Path) -> tuple[int, list[int]]:
    """(W for e <= 72, [W for e = 73 .. 127]) read from the routine's ``.word`` tables."""
    def longs(line):
        w = [int(x, 16) for x in re.findall(r"0x[0-9a-fA-F]+", line.split("|")[0])]
        return (w[0] << 48) | (w[1] << 32) | (w[2] << 16) | w[3]

    w0, table, in_table = None, [], False
    for line in source.read_text().splitlines():
        if line.startswith(".LW0:"):
            w0 = longs(line)
        elif line.startswith(".Ltab:"):
            in_table = True
        elif in_table and ".word" in line:
            table.append(longs(line))
    if w0 is None or len(table) != 127 - 72:
        raise ValueError(f"{source}: expected .LW0 and 55 table windows (e = 73..127)")
    return w0, table


def least_reduced_top_long(source: Path = SINCOS_SOURCE,
                           exponents=NORM_EXPONENTS) -> tuple[int, int, int]:
    """(least top long of |u|, its exponent, its mantissa) over every FFP argument.

    Parameters
    ----------
    source : Path
        The routine, whose ``.LW0`` and ``.Ltab`` words are the 2/π windows W.
    exponents : iterable of int
        FFP exponents to run (53..127 by default: every one that reaches ``.Lnorm``).

    Notes
    -----
    ``ffp_sincos`` steps 2-3: Q = floor(Mw·W / 2^32) mod 2^64 with Mw = m·2^8; for
    e >= 64 shifted left by s (e − 64 for e <= 72, else 26), the fraction's top long,
    complemented when its bit 31 is set (|u| = 1 − frac); for e < 64 Q's top long
    (|u| = t, no reduction).  Exhaustive over 2^23 mantissas per exponent, in uint64
    arithmetic (Mw·W_low fits 64 bits; the high part wraps as the routine's 64-bit Q
    does).
    """
    w0, table = _windows(source)
    best = (1 << 32, 0, 0)
    chunk = 1 << 21
    for e in exponents:
        w = w0 if e <= 72 else table[e - 73]
        s = np.uint64(max(0, e - _EXP) if e <= 72 else 26)
        wh, wl = np.uint64(w >> 32), np.uint64(w & 0xFFFFFFFF)
        for lo in range(0, len(_MANTISSAS), chunk):
            mw = _MANTISSAS[lo:lo + chunk] << np.uint64(8)
            q = mw * wh + ((mw * wl) >> np.uint64(32))
            top = (q << s) >> np.uint64(32)
            if e >= _EXP:
                top = np.where(top >> np.uint64(31) == 1, ~top & np.uint64(0xFFFFFFFF), top)
            i = int(np.argmin(top))
            if int(top[i]) < best[0]:
                best = (int(top[i]), e, int(_MANTISSAS[lo + i]))
    return best
