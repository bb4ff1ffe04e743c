"""Operands aimed at the FFP runtime's rare paths, and the one path no operand reaches.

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

``UNREACHABLE`` names the block no FFP word can reach, with the proof:
``ffp_sincos`` ``.Ln32`` normalises a reduced argument whose top long is zero,
|u| < 2^-32 after the reduction x·2/π mod 1.  :func:`least_reduced_top_long` runs
that reduction as the routine does (Q = Mw·W / 2^32, shifted by s) for every
mantissa and every exponent that reaches it (64..127, the sign does not matter):
the top long is never below 5, while the truncation of the routine's partial
products moves Q by less than 3 units, at most 1 in the top long.  The block is
kept as the routine's guard (it costs nothing on the paths that run) and
reported as proved unreachable.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["directed", "UNREACHABLE", "least_reduced_top_long", "SINCOS_SOURCE"]

SINCOS_SOURCE = Path(__file__).resolve().parents[1] / "firmware" / "runtime" / "ffp" / "sincos.s"

# routine -> ((first label, label after the block, why), ...)
UNREACHABLE = {
    "sincos": ((".Ln32", ".Ln16",
                "|u| < 2^-32 after the reduction: no FFP word gets there "
                "(tools.ffp_paths.least_reduced_top_long: the top long is >= 5)"),),
}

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


def least_reduced_top_long(source: Path = SINCOS_SOURCE) -> tuple[int, int, int]:
    """(least top long of |u|, its exponent, its mantissa) over every reduced FFP argument.

    The reduction of ``ffp_sincos`` steps 2-3: Q = floor(Mw·W / 2^32) mod 2^64 with
    Mw = m·2^8, shifted left by s (e − 64 for e ≤ 72, else 26); the fraction's top
    long, complemented when its bit 31 is set (|u| = 1 − frac).  Exhaustive over
    2^23 mantissas × 64 exponents, in uint64 arithmetic (Mw·W_low fits 64 bits; the
    high part wraps as the routine's 64-bit Q does).
    """
    w0, table = _windows(source)
    best = (1 << 32, 0, 0)
    chunk = 1 << 21
    for e in range(_EXP, 128):
        w = w0 if e <= 72 else table[e - 73]
        s = np.uint64(e - _EXP if e <= 72 else 26)
        wh, wl = np.uint64(w >> 32), np.uint64(w & 0xFFFFFFFF)
        for lo in range(0, len(_MANTISSAS), chunk):
            mw = _MANTISSAS[lo:lo + chunk] << np.uint64(8)
            q = mw * wh + ((mw * wl) >> np.uint64(32))
            top = (q << s) >> np.uint64(32)
            top = np.where(top >> np.uint64(31) == 1, ~top & np.uint64(0xFFFFFFFF), top)
            i = int(np.argmin(top))
            if int(top[i]) < best[0]:
                best = (int(top[i]), e, int(_MANTISSAS[lo + i]))
    return best
