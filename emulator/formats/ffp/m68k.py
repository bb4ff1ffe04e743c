"""The data-dependent MC68000 clock rules the FFP cycle models need.

MULU.W and DIVU.W are :mod:`emulator.formats.clocks68k`'s (the one place those rules
are written); the register-count shifts take 8 + 2n for a long (n = count mod 64).
Every other instruction the FFP routines use has a fixed time, written next to its
block in each model.
"""
from smc68k.emulator.formats.clocks68k import DIVU_MAX, MULU_MAX, divu, mulu, ones16

__all__ = ["M32", "ones16", "mulu", "divu", "MULU_MAX", "DIVU_MAX", "DB_TRUE", "DB_LOOP",
           "DB_EXPIRED", "BCC_S_TAKEN", "BCC_S_NOT", "MOVEQ"]

M32 = 0xFFFFFFFF

# fixed times the models use between their blocks (Table 8-9: DBcc cc true / loop /
# expired; Bcc.S taken / not taken; Table 8-4 MOVEQ)
DB_TRUE, DB_LOOP, DB_EXPIRED = 12, 10, 14
BCC_S_TAKEN, BCC_S_NOT = 10, 8
MOVEQ = 4



