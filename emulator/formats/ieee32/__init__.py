"""IEEE 754 binary32 as GCC's 68000 soft-float runtime (libgcc's lb1sf68) computes it, bit for bit.

Words are 32-bit patterns held in int64 (0 .. 2^32 - 1).  All operations use
integer arithmetic only: round to nearest, ties to even; subnormals (no
flush to zero); signed zeros; infinities; one NaN, DEFAULT_NAN = 0xFFFFFFFF,
which is what lb1sf68 returns for every invalid operation and NaN operand.
The other implementation-defined choices, and the five corners where lb1sf68
departs from IEEE 754 (followed here: the sign of x - x, sums that overflow,
products and quotients below 2^-152, x / inf, and some exact ties of div and
mul), are in :mod:`.specialize`.

Layers, bottom up (SoftFloat's shape):
  primitives  sticky right shift, bit length
  fields      field access, unpack, the one round_pack funnel
  addsub, multiply, divide, signbit, compare, convert   one small function per operation
  kernels     the scalar @njit kernels, one per REAL opcode: call these from numba
  (the element-wise API: numba ufuncs of the kernels, emulator.formats.words)
This module is the checked Python API: scalars give ints, arrays (broadcast
for binary operations) give int64 arrays.
"""
from smc68k.emulator.formats.words import WordAPI
from . import codec as _codec
from . import kernels
from .specialize import DEFAULT_NAN


NAME = "ieee32"
WORD_BITS = 32

__all__ = ["NAME", "WORD_BITS", "DEFAULT_NAN", "kernels", "encode", "decode",
           "add", "sub", "mul", "div", "neg", "abs_", "cmp", "from_int", "to_int", "cycles"]

_api = WordAPI(kernels, "binary32 words: integers 0 .. 2**32 - 1")

def add(a, b):
    """a + b (round to nearest even; lb1sf68's corners, see specialize)."""
    return _api.binary("add", a, b)


def sub(a, b):
    """a - b."""
    return _api.binary("sub", a, b)


def mul(a, b):
    """a · b."""
    return _api.binary("mul", a, b)


def div(a, b):
    """a / b (x / 0 = ±inf for x != 0; 0 / 0 = NaN; x / ±inf = +0 for finite x != 0)."""
    return _api.binary("div", a, b)


def cmp(a, b):
    """-1 if a < b, 0 if a == b (+0 == -0), 1 if a > b, 2 if unordered (a NaN)."""
    return _api.binary("cmp", a, b)


def neg(a):
    """-a (sign bit flipped)."""
    return _api.unary("neg", a)


def abs_(a):
    """|a| (sign bit cleared)."""
    return _api.unary("abs_", a)


def to_int(a):
    """a truncated toward zero, saturated to int32; NaN saturates by its sign bit (libgcc)."""
    return _api.unary("to_int", a)


def from_int(i):
    """int32 ``i`` (-2^31 .. 2^31 - 1) to the nearest binary32, ties to even."""
    return _api.from_int(i)


def encode(x):
    """float64 value(s) -> nearest binary32 word(s), as numpy's astype(float32) rounds."""
    return _codec.encode(x)


def decode(words):
    """binary32 word(s) -> float value(s), exactly."""
    return _codec.decode(_api.words(words, "words"))


def cycles(op, a, b=0):
    """68000 clocks of REAL opcode ``op`` (or its name) on words ``a``, ``b``: the call statement
    and the lb1sf68 routine, as the cost model (:mod:`.costs`) charges them."""
    from .costs import py_cycles
    return py_cycles(op, a, b)
