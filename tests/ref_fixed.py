"""Slow reference for the fixed-point format, in fractions.Fraction and Python integers.

Written from the definitions only (value = word · 2^-frac; the exact result,
rounded per mode, then saturated or reduced modulo 2^w), sharing no code with
emulator.formats.fixed.
"""
import math
from fractions import Fraction


def value(word, frac):
    return Fraction(word) / Fraction(2) ** frac


def word_range(bits, signed):
    return (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)


def round_to_int(q: Fraction, mode: str) -> int:
    """The integer ``q`` rounds to."""
    fl = math.floor(q)
    rest = q - fl
    if mode == "floor":
        return fl
    if mode == "zero":
        return fl if q >= 0 else math.ceil(q)
    if rest != Fraction(1, 2):
        return fl + 1 if rest > Fraction(1, 2) else fl
    if mode == "nearest":   # ties away from zero
        return fl + 1 if q > 0 else fl
    return fl if fl % 2 == 0 else fl + 1   # even


def fit(n: int, bits, signed, overflow):
    """(word, overflowed) of the integer n in a bits-wide word."""
    lo, hi = word_range(bits, signed)
    if lo <= n <= hi:
        return n, False
    if overflow == "saturate":
        return (lo if n < lo else hi), True
    u = n % (1 << bits)
    if signed and u > hi:
        u -= 1 << bits
    return u, True


def put(q: Fraction, spec):
    """The exact rational q into spec: (word, overflowed)."""
    n = round_to_int(q * Fraction(2) ** spec.frac_bits, spec.rounding)
    return fit(n, spec.word_bits, spec.signed, spec.overflow)


def binary(op, a, sa, b, sb, so):
    x, y = value(a, sa.frac_bits), value(b, sb.frac_bits)
    if op == "div":
        if y == 0:
            lo, hi = word_range(so.word_bits, so.signed)
            return (0 if x == 0 else lo if x < 0 else hi), True
        return put(x / y, so)
    return put({"add": x + y, "sub": x - y, "mul": x * y}[op], so)
