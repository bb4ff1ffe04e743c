"""The scalar jitted kernels of the FFP format: call these from numba code.

Each REAL operation has its result kernel (``add`` ... ``sincos``, bit-identical to
the routine in firmware/runtime/ffp), ``*_v`` for the routines that can set V, a
cycle kernel ``cycles_<op>`` (exact 68000 clocks of the routine for those operands,
entry through RTS) and ``wcet_<op>()`` (the worst case over all operands, derived
from the block costs and loop bounds).  Words are int64 in 0 .. 2^32 - 1; ``cmp``
gives -1/0/1, ``from_int`` takes and ``to_int`` gives a signed int32 value.
``cycles_op``/``wcet_op`` dispatch on the opcodes of emulator.ops.
"""
from numba import njit

from smc68k.emulator import ops as O

from .addsub import SUB_ENTRY, add_core, add, add_v, cycles_add, cycles_sub, sub, sub_v, wcet_add, wcet_sub
from .compare import cmp_core, abs_, cmp, cycles_abs, cycles_cmp, cycles_neg, neg, wcet_abs, wcet_cmp, \
    wcet_neg
from .convert import from_int_core, to_int_core, cycles_from_int, cycles_to_int, from_int, to_int, to_int_v, \
    wcet_from_int, wcet_to_int
from .divide import div_core, cycles_div, div, div_v, wcet_div
from .multiply import mul_core, cycles_mul, mul, mul_v, wcet_mul
from .trig import sincos_core, cycles_sincos, sincos, wcet_sincos

__all__ = ["add", "sub", "mul", "div", "neg", "abs_", "cmp", "from_int", "to_int", "sincos",
           "add_v", "sub_v", "mul_v", "div_v", "to_int_v",
           "cycles_add", "cycles_sub", "cycles_mul", "cycles_div", "cycles_neg", "cycles_abs",
           "cycles_cmp", "cycles_from_int", "cycles_to_int", "cycles_sincos",
           "wcet_add", "wcet_sub", "wcet_mul", "wcet_div", "wcet_neg", "wcet_abs", "wcet_cmp",
           "wcet_from_int", "wcet_to_int", "wcet_sincos", "cycles_op", "wcet_op"]


@njit(cache=True)
def cycles_op(op, a, b):
    """Clocks of REAL opcode ``op`` on operands a, b (I2F: a is the int32 value)."""
    if op == O.ADD:
        return cycles_add(a, b)
    if op == O.SUB:
        return cycles_sub(a, b)
    if op == O.MUL:
        return cycles_mul(a, b)
    if op == O.DIV:
        return cycles_div(a, b)
    if op == O.NEG:
        return cycles_neg(a)
    if op == O.ABS:
        return cycles_abs(a)
    if op == O.CMP:
        return cycles_cmp(a, b)
    if op == O.I2F:
        return cycles_from_int(a)
    if op == O.F2I:
        return cycles_to_int(a)
    if op == O.SINCOS:
        return cycles_sincos(a)
    return -1


@njit(cache=True)
def wcet_op(op):
    """Worst-case clocks of REAL opcode ``op`` over all operands."""
    if op == O.ADD:
        return wcet_add()
    if op == O.SUB:
        return wcet_sub()
    if op == O.MUL:
        return wcet_mul()
    if op == O.DIV:
        return wcet_div()
    if op == O.NEG:
        return wcet_neg()
    if op == O.ABS:
        return wcet_abs()
    if op == O.CMP:
        return wcet_cmp()
    if op == O.I2F:
        return wcet_from_int()
    if op == O.F2I:
        return wcet_to_int()
    if op == O.SINCOS:
        return wcet_sincos()
    return -1


@njit(cache=True)
def sin_(a):
    """The sine word of ffp_sincos (for the element-wise API)."""
    return sincos(a)[0]


@njit(cache=True)
def cos_(a):
    """The cosine word of ffp_sincos."""
    return sincos(a)[1]
