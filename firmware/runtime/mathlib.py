"""sin and cos as the runtime computes them.

Where the REAL runtime has its own sine/cosine routine (Motorola's FFP does),
one ``SINCOS`` call.  Otherwise they are built here from the format's primitive
operations, so their cost is the cost of what they execute:

1. quadrant ``k = nearest(x · 2/π)`` (one multiply, a compare and select for the
   rounding direction, one REAL→integer conversion);
2. Cody–Waite reduction ``r = x − k·P1 − k·P2 − k·P3`` with π/2 = P1 + P2 + P3,
   P1 and P2 short enough that ``k·P1`` and ``k·P2`` are exact for |k| < 2^8;
3. Taylor polynomials on |r| ≤ π/4: sin to r^9, cos to r^10 (truncation error
   below 2e-9, far under binary32's half ulp of 3e-8 near 1);
4. quadrant fix-up by selects and negations.

Accuracy in binary32 over |x| ≤ 8 rad: see tests/test_mathlib.py (a few ulps).
"""
from __future__ import annotations

import math

__all__ = ["TWO_OVER_PI", "P1", "P2", "P3", "S", "C", "sincos", "sin", "cos"]

TWO_OVER_PI = 2.0 / math.pi
P1 = 1.5703125                      # 8 significant bits
P2 = 4.8351287841796875e-04         # next 12 bits of π/2
P3 = math.pi / 2 - P1 - P2          # the rest
S = tuple((-1) ** n / math.factorial(2 * n + 1) for n in range(1, 5))   # -1/3!, 1/5!, -1/7!, 1/9!
C = tuple((-1) ** n / math.factorial(2 * n) for n in range(1, 6))       # -1/2!, 1/4!, ..., -1/10!


def _horner(z, coeffs):
    acc = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        acc = acc * z + c
    return acc


def sincos(fw, x):
    """(sin x, cos x) of the REAL ``x``."""
    with fw.block("runtime"):
        if "sincos" in fw.capabilities:
            return fw.sincos(x)
        kx = x * TWO_OVER_PI
        k = fw.to_int(kx + fw.select(fw.lt(kx, 0.0), -0.5, 0.5))
        kf = fw.to_real(k)
        r = ((x - kf * P1) - kf * P2) - kf * P3
        z = r * r
        sin_r = r + (r * z) * _horner(z, S)
        cos_r = 1.0 + z * _horner(z, C)
        quadrant = k & 3
        odd = quadrant & 1                       # quadrants 1, 3: sin and cos swap
        s = fw.select(odd, cos_r, sin_r)
        c = fw.select(odd, sin_r, cos_r)
        s = fw.select(quadrant & 2, -s, s)       # quadrants 2, 3: sin negative
        c = fw.select((quadrant + 1) & 2, -c, c)  # quadrants 1, 2: cos negative
        return s, c


def sin(fw, x):
    """sin x alone: one runtime call (it computes both, as the routine does)."""
    return sincos(fw, x)[0]


def cos(fw, x):
    """cos x alone: one runtime call."""
    return sincos(fw, x)[1]
