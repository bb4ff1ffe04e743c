"""The scalar jitted kernels, one name per REAL opcode (see emulator.ops).

Call these from numba code; each takes and returns int64 words (0 .. 2^32-1),
except ``cmp`` (-1, 0, 1, or 2 for unordered), ``from_int`` (takes an int32 in
the low 32 bits) and ``to_int`` (returns a signed int32 value).
"""
from .addsub import add, sub
from .compare import cmp
from .convert import from_int, to_int
from .divide import div
from .multiply import mul
from .signbit import abs_, neg

__all__ = ["add", "sub", "mul", "div", "neg", "abs_", "cmp", "from_int", "to_int", "run_op"]


from numba import njit  # noqa: E402

from smc68k.emulator import ops as _O  # noqa: E402


@njit(cache=True)
def run_op(op, a, b):
    """(result, 0, 0) of REAL opcode ``op``: the executor's entry (same shape as ffp's).

    The result is a word, or an integer for CMP and F2I (for I2F ``a`` is the
    integer).  The clocks come from the cost model of lb1sf68, not from here;
    lb1sf68 has no sine/cosine, so no ieee32 program holds SINCOS.
    """
    if op == _O.ADD:
        r = add(a, b)
    elif op == _O.SUB:
        r = sub(a, b)
    elif op == _O.MUL:
        r = mul(a, b)
    elif op == _O.DIV:
        r = div(a, b)
    elif op == _O.NEG:
        r = neg(a)
    elif op == _O.ABS:
        r = abs_(a)
    elif op == _O.CMP:
        r = cmp(a, b)
    elif op == _O.I2F:
        r = from_int(a)
    else:
        r = to_int(a)
    return r, 0, 0
