"""Interval arithmetic on arrays of intervals, rounded outward.

An interval is a pair of float64 arrays ``(lo, hi)``, one entry per piece of a
subdivided input domain; it holds the values the float64 firmware computes.  A
result of operands that are all points (``lo == hi``) is the point float64 computes;
any other result bound is moved one ulp outward (``nextafter``), so the interval
holds both the exact real result and the float64 result of any operands inside the
operand intervals (float64 rounds each result to nearest, within one ulp of the
exact one).  An
unbounded side is ``±inf``; a product ``0 · inf`` counts as 0 (a zero factor stays
zero however large the other one may be).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["outward", "add", "sub", "mul", "div", "neg", "abs_", "hull", "sin_cos",
           "quotient_by_magnitude_plus"]


def outward(lo, hi):
    """``(lo, hi)`` widened by one ulp each way (an infinite bound stays)."""
    return np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)


def _rounded(lo, hi, *operands):
    """``(lo, hi)`` widened where any operand is not a point."""
    points = np.logical_and.reduce([x[0] == x[1] for x in operands])
    wide = outward(lo, hi)
    return np.where(points, lo, wide[0]), np.where(points, hi, wide[1])


def add(a, b):
    return _rounded(a[0] + b[0], a[1] + b[1], a, b)


def sub(a, b):
    return _rounded(a[0] - b[1], a[1] - b[0], a, b)


def _times(x, y):
    with np.errstate(invalid="ignore"):
        p = x * y
    return np.where((x == 0) | (y == 0), 0.0, p)


def mul(a, b):
    ps = [_times(x, y) for x in a for y in b]
    return _rounded(np.minimum.reduce(ps), np.maximum.reduce(ps), a, b)


def div(a, b):
    """``a / b``; where ``b`` holds 0 the result is unbounded (the caller says why)."""
    straddles = (b[0] <= 0) & (b[1] >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        qs = [np.where(straddles, 0.0, x / y) for x in a for y in b]
    lo, hi = _rounded(np.minimum.reduce(qs), np.maximum.reduce(qs), a, b)
    return (np.where(straddles, -np.inf, lo), np.where(straddles, np.inf, hi)), straddles


def neg(a):
    return -a[1], -a[0]


def abs_(a):
    lo = np.where(a[0] >= 0, a[0], np.where(a[1] <= 0, -a[1], 0.0))
    return lo, np.maximum(np.abs(a[0]), np.abs(a[1]))


def hull(a, b):
    return np.minimum(a[0], b[0]), np.maximum(a[1], b[1])


def quotient_by_magnitude_plus(v, delta):
    """``v / (|v| + δ)`` for ``v`` in ``(lo, hi)`` and a constant ``δ > 0``.

    The function is increasing in ``v`` (its derivative is ``δ / (|v| + δ)^2``) and
    below 1 in magnitude, so its range is its values at the ends: Eq. 36's
    boundary-layer switching, bounded by ``β̂`` where interval division alone
    would give ``β̂ · max|v| / δ``.
    """
    with np.errstate(invalid="ignore"):
        lo = np.where(np.isinf(v[0]), np.sign(v[0]), v[0] / (np.abs(v[0]) + delta))
        hi = np.where(np.isinf(v[1]), np.sign(v[1]), v[1] / (np.abs(v[1]) + delta))
    return outward(lo, hi)


def _sin_range(lo, hi):
    """The range of sin over ``[lo, hi]`` (scalars)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi - lo >= 2 * math.pi:
        return -1.0, 1.0
    values = [math.sin(lo), math.sin(hi)]
    k = math.ceil((lo - math.pi / 2) / math.pi)       # extrema at π/2 + kπ inside
    while math.pi / 2 + k * math.pi <= hi:
        values.append(1.0 if k % 2 == 0 else -1.0)
        k += 1
    return min(values), max(values)


def sin_cos(a):
    """``(sin a, cos a)`` as intervals (each within [-1, 1])."""
    out = []
    for shift in (0.0, math.pi / 2):
        r = [_sin_range(lo + shift, hi + shift) for lo, hi in zip(a[0].tolist(), a[1].tolist())]
        lo = np.array([x for x, _ in r]) if r else np.zeros(0)
        hi = np.array([y for _, y in r]) if r else np.zeros(0)
        lo, hi = outward(lo, hi)
        out.append((np.maximum(lo, -1.0), np.minimum(hi, 1.0)))
    return out[0], out[1]
