"""The checked Python API shared by the 32-bit soft formats.

A format's kernels are scalar numba functions on words held in int64.  Its
public functions take a scalar (giving an ``int``) or an array (giving an int64
array, binary operations broadcasting); the element-wise versions are numba
ufuncs built from the same kernels on first use (they compile when built, so
runs that never call an array function never pay for them).
"""
from __future__ import annotations

import numpy as np
from numba import vectorize

from smc68k.emulator.errors import require

__all__ = ["WORD_MAX", "INT32", "INT32_WHAT", "checked", "WordAPI"]

WORD_MAX = (1 << 32) - 1
INT32 = (-(1 << 31), (1 << 31) - 1)
INT32_WHAT = "int32 values: integers -2**31 .. 2**31 - 1"


def checked(x, name, lo, hi, what):
    """``x`` as int64 (scalar or array), or a ConfigError naming ``name`` and the range."""
    arr = np.asarray(x)
    require(arr.dtype.kind in "iu", name, what, x if arr.ndim == 0 else f"array of {arr.dtype}")
    if arr.size:
        lo_got, hi_got = arr.min(), arr.max()
        require(lo <= lo_got and hi_got <= hi, name, what,
                x if arr.ndim == 0 else f"array with min {lo_got}, max {hi_got}")
    return arr.astype(np.int64)


class WordAPI:
    """Scalar/array dispatch over one format's ``kernels`` module."""

    def __init__(self, kernels, words_what: str):
        self.kernels = kernels
        self.what = words_what
        self._ufuncs = {}

    def words(self, x, name):
        return checked(x, name, 0, WORD_MAX, self.what)

    def ufunc(self, name, arity):
        """The element-wise version of ``kernels.<name>`` (built once, on first use)."""
        if name not in self._ufuncs:
            sig = "int64(" + ", ".join(["int64"] * arity) + ")"
            self._ufuncs[name] = vectorize([sig], cache=True)(getattr(self.kernels, name).py_func)
        return self._ufuncs[name]

    def unary(self, name, a, arg="a"):
        wa = self.words(a, arg)
        if wa.ndim == 0:
            return int(getattr(self.kernels, name)(int(wa)))
        return self.ufunc(name, 1)(wa)

    def binary(self, name, a, b):
        wa, wb = self.words(a, "a"), self.words(b, "b")
        if wa.ndim == 0 and wb.ndim == 0:
            return int(getattr(self.kernels, name)(int(wa), int(wb)))
        return self.ufunc(name, 2)(wa, wb)

    def from_int(self, i):
        wi = checked(i, "i", INT32[0], INT32[1], INT32_WHAT)
        if wi.ndim == 0:
            return int(self.kernels.from_int(int(wi)))
        return self.ufunc("from_int", 1)(wi)
