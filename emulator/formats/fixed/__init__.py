"""Fixed-point arithmetic on 68000 words: Q formats with a rounding mode and an overflow action.

Two codes compute the format in the emulator (the unit's ``code``, :mod:`.unit`):
``native``, the statements a 68000 programmer writes for each value's word length
(:mod:`.native`, :mod:`.native_ops`, :mod:`.native_costs`), and ``exact``, the
exact rational result rounded once (this module's API and the layers below).

A word is held as the integer value of the word (signed or unsigned) and stands
for ``word · 2^-frac_bits`` (:class:`FixedSpec`).  Every operation computes the
exact rational result of its operands' values and puts it into ``spec_out``
once: rounded per ``spec_out.rounding``, fitted per ``spec_out.overflow``, and
reports whether it overflowed.  The implementation-defined choices (division
by zero, F2I, the fraction-length range, the table's interpolation width) are
in :mod:`.specialize`.

Layers, bottom up (SoftFloat's shape):
  primitives  guarded shifts, sign/magnitude with a sticky remainder
  m68k        the 68000's MULS/MULU.W, DIVS/DIVU.W (V, destination unchanged), ASL/ASR/LSR,
              and the compositions 68000 code uses (32 x 32 -> 64 from four MULU.W, ...)
  rounding    the one round-and-fit funnel
  addsub, multiply, divide, convert, trig    one small module per operation
  kernels     the scalar @njit kernels (signatures at its top) and flat array loops
This module is the checked Python API: scalars give Python ints (and bools),
arrays give int64 (and bool) arrays, binary operations broadcasting.
"""
import numpy as np

from smc68k.emulator import ops as _O
from smc68k.emulator.errors import require

from . import kernels, m68k, specialize
from .spec import WORD_BITS, FixedSpec
from .trig import SineTable, rom_bytes

NAME = "fixed"

__all__ = ["NAME", "WORD_BITS", "FixedSpec", "SineTable", "kernels", "m68k", "specialize",
           "quantize", "to_float", "add", "sub", "mul", "div", "neg", "abs_", "cmp",
           "from_int", "to_int", "sincos", "rom_bytes"]

_INT32 = (-(1 << 31), (1 << 31) - 1)


def _spec(spec, name):
    require(isinstance(spec, FixedSpec), name, "a FixedSpec", type(spec).__name__)
    return spec


def _ints(x, name, lo, hi, what):
    arr = np.asarray(x)
    require(arr.dtype.kind in "iu" or (arr.dtype == object and arr.ndim == 0
                                         and isinstance(x, int) and not isinstance(x, bool)),
            name, what, x if arr.ndim == 0 else f"array of {arr.dtype}")
    if arr.ndim == 0:
        require(lo <= int(x) <= hi, name, what, x)
        return np.int64(int(x))
    if arr.size:
        require(lo <= arr.min() and arr.max() <= hi, name, what,
                f"array with min {arr.min()}, max {arr.max()}")
    return arr.astype(np.int64)


def _words(x, spec, name):
    return _ints(x, name, spec.min_word, spec.max_word, spec.words_what())


def _result(words, flags, shape):
    if shape is None:
        return int(words[0]), bool(flags[0])
    return words.reshape(shape), flags.reshape(shape)


def _binary(op, a, spec_a, b, spec_b, spec_out):
    sa, sb, so = _spec(spec_a, "spec_a"), _spec(spec_b, "spec_b"), _spec(spec_out, "spec_out")
    wa, wb = _words(a, sa, "a"), _words(b, sb, "b")
    scalar = wa.ndim == 0 and wb.ndim == 0
    wa, wb = np.broadcast_arrays(np.atleast_1d(wa), np.atleast_1d(wb))
    words, flags = kernels.binary_array(op, np.ascontiguousarray(wa).ravel(), sa.frac_bits,
                                        np.ascontiguousarray(wb).ravel(), sb.frac_bits, *so.out_args)
    return _result(words, flags, None if scalar else wa.shape)


def _unary(op, a, fa, spec_out):
    scalar = a.ndim == 0
    arr = np.atleast_1d(a)
    words, flags = kernels.unary_array(op, np.ascontiguousarray(arr).ravel(), fa, *spec_out.out_args)
    return _result(words, flags, None if scalar else arr.shape)


def quantize(x, spec):
    """Finite float(s) ``x`` into ``spec``: ``(words, overflowed)`` (exact value, rounded once)."""
    _spec(spec, "spec")
    arr = np.asarray(x, dtype=np.float64) if not isinstance(x, (str, bytes)) else None
    require(arr is not None and bool(np.all(np.isfinite(arr))), "x", "finite numbers", x)
    scalar = arr.ndim == 0
    flat = np.ascontiguousarray(np.atleast_1d(arr)).ravel()
    words, flags = kernels.quantize_array(flat, *spec.out_args)
    return _result(words, flags, None if scalar else arr.shape)


def to_float(words, spec):
    """The value(s) ``words · 2^-frac_bits`` as float(s), exact."""
    w = _words(words, _spec(spec, "spec"), "words")
    if w.ndim == 0:
        return float(kernels.to_float_k(int(w), spec.frac_bits))
    return kernels.to_float_array(np.ascontiguousarray(w).ravel(), spec.frac_bits).reshape(w.shape)


def add(a, spec_a, b, spec_b, spec_out):
    """a + b into ``spec_out``: ``(words, overflowed)``."""
    return _binary(_O.ADD, a, spec_a, b, spec_b, spec_out)


def sub(a, spec_a, b, spec_b, spec_out):
    """a - b into ``spec_out``: ``(words, overflowed)``."""
    return _binary(_O.SUB, a, spec_a, b, spec_b, spec_out)


def mul(a, spec_a, b, spec_b, spec_out):
    """a · b into ``spec_out``: ``(words, overflowed)``."""
    return _binary(_O.MUL, a, spec_a, b, spec_b, spec_out)


def div(a, spec_a, b, spec_b, spec_out):
    """a / b into ``spec_out``: ``(words, overflowed)``.

    ``b == 0``: the extreme word of ``a``'s sign (0 for 0 / 0), flagged, under
    either overflow action (specialize, item 3).
    """
    return _binary(_O.DIV, a, spec_a, b, spec_b, spec_out)


def neg(a, spec_a, spec_out=None):
    """-a into ``spec_out`` (default ``spec_a``; its most negative word overflows there)."""
    sa = _spec(spec_a, "spec_a")
    return _unary(_O.NEG, _words(a, sa, "a"), sa.frac_bits, _spec(spec_out or sa, "spec_out"))


def abs_(a, spec_a, spec_out=None):
    """|a| into ``spec_out`` (default ``spec_a``; its most negative word overflows there)."""
    sa = _spec(spec_a, "spec_a")
    return _unary(_O.ABS, _words(a, sa, "a"), sa.frac_bits, _spec(spec_out or sa, "spec_out"))


def from_int(i, spec):
    """int32 value(s) ``i`` into ``spec`` (I2F): ``(words, overflowed)``."""
    wi = _ints(i, "i", _INT32[0], _INT32[1], "int32 values: integers -2**31 .. 2**31 - 1")
    return _unary(_O.I2F, wi, 0, _spec(spec, "spec"))


def to_int(words, spec):
    """F2I: the value(s) truncated toward zero, saturated to int32: ``(ints, overflowed)``."""
    s = _spec(spec, "spec")
    return _unary(_O.F2I, _words(words, s, "words"), s.frac_bits, s)


def cmp(a, spec_a, b, spec_b):
    """-1, 0, 1 as a's value is below, equal to, above b's (exact, across formats)."""
    sa, sb = _spec(spec_a, "spec_a"), _spec(spec_b, "spec_b")
    wa, wb = _words(a, sa, "a"), _words(b, sb, "b")
    if wa.ndim == 0 and wb.ndim == 0:
        return int(kernels.cmp_k(int(wa), sa.frac_bits, int(wb), sb.frac_bits))
    wa, wb = np.broadcast_arrays(np.atleast_1d(wa), np.atleast_1d(wb))
    out = kernels.cmp_array(np.ascontiguousarray(wa).ravel(), sa.frac_bits,
                            np.ascontiguousarray(wb).ravel(), sb.frac_bits)
    return out.reshape(wa.shape)


def sincos(x, spec_x, spec_out, table=None):
    """``(sin, cos)`` words in ``spec_out`` of the angle(s) ``x`` (radians, words of ``spec_x``).

    ``table`` is a :class:`SineTable` (default: 256 intervals over a quarter wave,
    16-bit entries).  ``spec_out`` must hold ±1: signed, ``frac_bits`` from 0 to
    ``word_bits - 2``; then no result overflows.  Error bound:
    ``table.error_bound(spec_out, max |x|)``.
    """
    sx, so = _spec(spec_x, "spec_x"), _spec(spec_out, "spec_out")
    require(so.signed and 0 <= so.frac_bits <= so.word_bits - 2, "spec_out",
            "a signed format holding ±1 (frac_bits 0 .. word_bits - 2)", str(so))
    table = SineTable() if table is None else table
    require(isinstance(table, SineTable), "table", "a SineTable", type(table).__name__)
    w = _words(x, sx, "x")
    s, c = kernels.sincos_array(np.ascontiguousarray(np.atleast_1d(w)).ravel(), sx.frac_bits,
                                *table.kernel_args(), *so.out_args)
    if w.ndim == 0:
        return int(s[0]), int(c[0])
    return s.reshape(w.shape), c.reshape(w.shape)
