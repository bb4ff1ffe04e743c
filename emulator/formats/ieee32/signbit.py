"""Sign operations (IEEE 754-2008 §5.5.1): neg(a), abs_(a).

Both are bit operations, quiet, and leave NaNs NaN; they are what GCC emits
inline for ``-x`` (``add.l #$80000000``) and ``fabsf`` (``bclr #31``) on a
soft-float 68000.  (libgcc's out-of-line ``__negsf2`` differs: it returns +0
for both zeros and DEFAULT_NAN for NaNs; GCC does not call it.)
"""
from numba import njit

from .fields import MAG_MASK, SIGN_BIT

__all__ = ["neg", "abs_"]


@njit(cache=True)
def neg(a):
    """-a: the sign bit flipped (-(+0) = -0)."""
    return a ^ SIGN_BIT


@njit(cache=True)
def abs_(a):
    """|a|: the sign bit cleared."""
    return a & MAG_MASK
