"""The scalar jitted kernels of the fixed-point format: call these from numba.

Every argument and result is int64 (``quantize`` takes a float64, ``to_float``
returns one); a format is passed as a few integers:

  fa, fb                 fraction lengths of the operands (their words are
                         the integers the words hold; the word length of an
                         operand does not matter to its value)
  wo, fo, so, rnd, ovf   the output format: word bits (8, 16, 32), fraction
                         bits, 1 signed / 0 unsigned, rounding code, overflow
                         code (specialize: FLOOR ZERO NEAREST EVEN, SATURATE WRAP);
                         ``FixedSpec.out_args`` gives them in this order

Signatures (every ``-> (word, overflowed)`` returns an int64 word and a bool):

  add_k(a, fa, b, fb, wo, fo, so, rnd, ovf) -> (word, overflowed)     also sub_k, mul_k, div_k
  neg_k(a, fa, wo, fo, so, rnd, ovf) -> (word, overflowed)            also abs_k
  cmp_k(a, fa, b, fb) -> -1 | 0 | 1
  from_int_k(i, wo, fo, so, rnd, ovf) -> (word, overflowed)           I2F
  to_int_k(a, fa) -> (int32 value, overflowed)                        F2I: toward zero, saturated
  quantize_k(x: float64, wo, fo, so, rnd, ovf) -> (word, overflowed)
  to_float_k(w, f) -> float64
  sincos_k(x, fx, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf) -> (sin, cos)
  binary_k(op, a, fa, b, fb, wo, fo, so, rnd, ovf), unary_k(op, a, fa, wo, fo, so, rnd, ovf)
      the same, dispatched on the REAL opcode ``op`` (emulator.ops: ADD SUB MUL DIV;
      NEG ABS I2F F2I, where I2F ignores ``fa`` and F2I the output format)

The 68000 primitives (MULS.W, DIVS.W, ASR, ...) are in :mod:`.m68k`.
"""
import numpy as np
from numba import njit

from smc68k.emulator import ops as _O

from .addsub import add as add_k, cmp as cmp_k, sub as sub_k
from .convert import (abs_ as abs_k, from_int as from_int_k, neg as neg_k, quantize as quantize_k,
                      to_float as to_float_k, to_int as to_int_k)
from .divide import div as div_k
from .multiply import mul as mul_k
from .trig import sincos as sincos_k

__all__ = ["add_k", "sub_k", "mul_k", "div_k", "neg_k", "abs_k", "cmp_k", "from_int_k", "to_int_k",
           "quantize_k", "to_float_k", "sincos_k", "binary_k", "unary_k",
           "binary_array", "unary_array", "quantize_array", "to_float_array", "cmp_array",
           "sincos_array"]


@njit(cache=True)
def binary_k(op, a, fa, b, fb, wo, fo, so, rnd, ovf):
    """ADD, SUB, MUL or DIV by opcode."""
    if op == _O.ADD:
        return add_k(a, fa, b, fb, wo, fo, so, rnd, ovf)
    if op == _O.SUB:
        return sub_k(a, fa, b, fb, wo, fo, so, rnd, ovf)
    if op == _O.MUL:
        return mul_k(a, fa, b, fb, wo, fo, so, rnd, ovf)
    return div_k(a, fa, b, fb, wo, fo, so, rnd, ovf)


@njit(cache=True)
def unary_k(op, a, fa, wo, fo, so, rnd, ovf):
    """NEG, ABS, I2F or F2I by opcode."""
    if op == _O.NEG:
        return neg_k(a, fa, wo, fo, so, rnd, ovf)
    if op == _O.ABS:
        return abs_k(a, fa, wo, fo, so, rnd, ovf)
    if op == _O.I2F:
        return from_int_k(a, wo, fo, so, rnd, ovf)
    return to_int_k(a, fa)


# ---- element-wise loops over flat arrays (the public API broadcasts and reshapes)

@njit(cache=True)
def binary_array(op, a, fa, b, fb, wo, fo, so, rnd, ovf):
    words = np.empty(a.size, np.int64)
    flags = np.empty(a.size, np.bool_)
    for j in range(a.size):
        words[j], flags[j] = binary_k(op, a[j], fa, b[j], fb, wo, fo, so, rnd, ovf)
    return words, flags


@njit(cache=True)
def unary_array(op, a, fa, wo, fo, so, rnd, ovf):
    words = np.empty(a.size, np.int64)
    flags = np.empty(a.size, np.bool_)
    for j in range(a.size):
        words[j], flags[j] = unary_k(op, a[j], fa, wo, fo, so, rnd, ovf)
    return words, flags


@njit(cache=True)
def cmp_array(a, fa, b, fb):
    out = np.empty(a.size, np.int64)
    for j in range(a.size):
        out[j] = cmp_k(a[j], fa, b[j], fb)
    return out


@njit(cache=True)
def quantize_array(x, wo, fo, so, rnd, ovf):
    words = np.empty(x.size, np.int64)
    flags = np.empty(x.size, np.bool_)
    for j in range(x.size):
        words[j], flags[j] = quantize_k(x[j], wo, fo, so, rnd, ovf)
    return words, flags


@njit(cache=True)
def to_float_array(w, f):
    out = np.empty(w.size, np.float64)
    for j in range(w.size):
        out[j] = to_float_k(w[j], f)
    return out


@njit(cache=True)
def sincos_array(x, fx, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf):
    s = np.empty(x.size, np.int64)
    c = np.empty(x.size, np.int64)
    for j in range(x.size):
        s[j], c[j] = sincos_k(x[j], fx, table, index_bits, quarter, tf, wo, fo, so, rnd, ovf)
    return s, c
