"""The data-dependent MC68000 clock rules, as small jitted kernels: written once, used by
the instruction timing model (emulator.iss.timing) and by every format's cost model.

Motorola's user manual, section 8: ``MULU.W`` 38 + 2n (n the ones of the source
word), ``MULS.W`` 38 + 2n (n the 01/10 pairs of the source word with a 0 appended
below bit 0).  Jorge Cwik's analysis of the 68000 divider: ``DIVU.W`` 10 clocks on
overflow, else 2 x (38 + per-step microcycles), 76..136; ``DIVS.W`` 16 or 18 on
overflow, else 120..156.  Register sources; a zero divisor traps (38 clocks of
exception processing).
"""
from numba import njit

__all__ = ["M32", "ones16", "changes16", "mulu", "muls", "divu", "divs", "MULU_MAX", "MULS_MAX",
           "DIVU_MAX", "DIVS_MAX", "ZERO_DIVIDE"]

M32 = 0xFFFFFFFF
MULU_MAX = 70       # 38 + 2 * 16
MULS_MAX = 70
DIVU_MAX = 136      # 2 * (38 + 15 * 2)
DIVS_MAX = 156
ZERO_DIVIDE = 38    # the trap's exception processing


@njit(cache=True)
def ones16(x):
    """Number of one bits in the low 16 bits of ``x``."""
    x &= 0xFFFF
    n = 0
    while x:
        x &= x - 1
        n += 1
    return n


@njit(cache=True)
def changes16(x):
    """Bit changes of the low 16 bits of ``x``, a 0 appended below bit 0 (MULS.W's count)."""
    x &= 0xFFFF
    return ones16(x ^ (x << 1))


@njit(cache=True)
def mulu(src):
    """MULU.W: 38 + 2 * ones(source word)."""
    return 38 + 2 * ones16(src)


@njit(cache=True)
def muls(src):
    """MULS.W: 38 + 2 * bit changes of the source word."""
    return 38 + 2 * changes16(src)


@njit(cache=True)
def divu(dividend, divisor):
    """DIVU.W clocks: 10 on overflow, else 2 * (38 + per-step microcycles).

    15 shift-and-subtract steps after a fixed part of 38 microcycles: 0 extra
    microcycles when the shift carries out (the subtraction is unconditional), 1 when
    the trial subtraction succeeds, 2 when it fails.  A zero divisor: the trap's 38.
    """
    dividend &= M32
    divisor &= 0xFFFF
    if divisor == 0:
        return ZERO_DIVIDE
    if (dividend >> 16) >= divisor:
        return 10
    micro = 38
    rem = dividend
    hdiv = divisor << 16
    for _ in range(15):
        carry = rem & 0x80000000
        rem = (rem << 1) & M32
        if carry:
            rem = (rem - hdiv) & M32
        elif rem >= hdiv:
            rem -= hdiv
            micro += 1
        else:
            micro += 2
    return 2 * micro


@njit(cache=True)
def divs(dividend, divisor):
    """DIVS.W clocks: 6 microcycles, +1 for a negative dividend; an absolute quotient wider
    than 16 bits stops 2 microcycles later; otherwise 55 more, -1 for divisor >= 0 and
    dividend >= 0, +1 for divisor >= 0 and dividend < 0, plus one per zero among the top
    15 bits of the 16-bit absolute quotient.  A zero divisor: the trap's 38."""
    n = dividend & M32
    if n & 0x80000000:
        n -= 1 << 32
    d = divisor & 0xFFFF
    if d & 0x8000:
        d -= 1 << 16
    if d == 0:
        return ZERO_DIVIDE
    micro = 6 + (1 if n < 0 else 0)
    if abs(n) >> 16 >= abs(d):
        return 2 * (micro + 2)
    q = abs(n) // abs(d)
    micro += 55
    if d >= 0:
        micro += -1 if n >= 0 else 1
    for i in range(15):
        if not (q >> (15 - i)) & 1:
            micro += 1
    return 2 * micro
