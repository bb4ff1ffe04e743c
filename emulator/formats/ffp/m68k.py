"""The data-dependent MC68000 clock rules the FFP cycle models need.

The same rules as the project's instruction timing model (emulator.iss.timing),
written as small jitted kernels: Motorola's user manual, section 8, for MULU.W
(38 + 2n, n = ones in the source word) and the register-count shifts
(8 + 2n for a long, n = count mod 64); Jorge Cwik's analysis of the divider for
DIVU.W (10 clocks on overflow, else 76..136).  Every other instruction the FFP
routines use has a fixed time, written next to its block in each model.
"""
from numba import njit

__all__ = ["M32", "ones16", "mulu", "divu", "MULU_MAX", "DIVU_MAX", "DB_TRUE", "DB_LOOP",
           "DB_EXPIRED", "BCC_S_TAKEN", "BCC_S_NOT", "MOVEQ"]

M32 = 0xFFFFFFFF

# fixed times the models use between their blocks (Table 8-9: DBcc cc true / loop /
# expired; Bcc.S taken / not taken; Table 8-4 MOVEQ)
DB_TRUE, DB_LOOP, DB_EXPIRED = 12, 10, 14
BCC_S_TAKEN, BCC_S_NOT = 10, 8
MOVEQ = 4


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
def mulu(src):
    """MULU.W with a data-register source: 38 + 2 * ones(source word)."""
    return 38 + 2 * ones16(src)


@njit(cache=True)
def divu(dividend, divisor):
    """DIVU.W Dn,Dn clocks (Cwik): 10 on overflow, else 2 * (38 + per-step microcycles).

    15 shift-and-subtract steps: 0 extra microcycles when the shift carries out,
    1 when the trial subtraction succeeds, 2 when it fails.  ``divisor`` != 0.
    """
    dividend &= M32
    divisor &= 0xFFFF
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


MULU_MAX = 70    # 38 + 2 * 16
DIVU_MAX = 136   # 2 * (38 + 15 * 2)
