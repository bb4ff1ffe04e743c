"""The 68000 code around the emulator's operations, as text: what the cost tables measure.

``INLINE``: each inline opcode as m68k-linux-gnu-gcc -m68000 -O2 emits it for 32-bit
variables in memory, with the operand values that take each of its branch paths.
(The statements around each runtime call belong to the number format: FFP's in
``emulator/formats/ffp/costs.py``, lb1sf68's in ``emulator/iss/sfcalls.s``.)
``smc68k calibrate`` runs these texts on the instruction-level 68000 to make the
tables; ``emulator.codegen`` compiles whole programs from them; the executor
charges the clocks of the branch path each operation takes (:func:`inline_path`).
"""
from numba import njit

from emulator import ops

__all__ = ["INLINE", "MAX_PATHS", "inline_path"]

# The inline integer opcodes as m68k-linux-gnu-gcc -m68000 -O2 emits them for
# 32-bit variables in memory (absolute long addresses); operands in_a, in_b, in_c,
# result in_r.  Each entry: (sequence, [(path, a, b, c), ...]).
INLINE = {
    ops.IADD: ("move.l in_a,d0; add.l in_b,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.ISUB: ("move.l in_a,d0; sub.l in_b,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.IDIFF16: ("move.w in_a+2,d0; sub.w in_b+2,d0; ext.l d0; move.l d0,in_r",
                  [("", 0x1FFF0, 0x10, 0)]),
    ops.IAND: ("move.l in_a,d0; and.l in_b,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.IXOR: ("move.l in_a,d0; move.l in_b,d1; eor.l d1,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.ICLAMP: ("move.l in_a,d0; move.l in_b,d1; cmp.l d0,d1; ble.s 1f; move.l d1,d0; "
                 "1: move.l in_c,d1; cmp.l d0,d1; bge.s 2f; move.l d1,d0; 2: move.l d0,in_r",
                 [("b <= a <= c", 5, 1, 9), ("a < b <= c", 1, 5, 9), ("c < a, b <= a", 9, 1, 5),
                  ("a < b, c < b", 1, 9, 5)]),
    ops.IMOV: ("move.l in_a,in_r", [("", 5, 0, 0)]),
    ops.RSEL: ("tst.l in_a; beq.s 1f; move.l in_b,in_r; bra.s 2f; 1: move.l in_c,in_r; 2:",
               [("cond != 0", 1, 5, 7), ("cond == 0", 0, 5, 7)]),
    ops.RMOV: ("move.l in_a,in_r", [("", 5, 0, 0)]),
    ops.ILT: ("move.l in_a,d0; add.l d0,d0; subx.l d0,d0; neg.l d0; move.l d0,in_r",
              [("a < 0", -3 & 0xFFFFFFFF, 0, 0), ("a >= 0", 3, 0, 0)]),
    ops.IEQ0: ("tst.l in_a; seq d0; ext.w d0; ext.l d0; neg.l d0; move.l d0,in_r",
               [("a == 0", 0, 0, 0), ("a != 0", 3, 0, 0)]),
    # ROM table lookup: index in_b clamped to [0, in_c - 1], scaled by 4, MOVE.L (A0,D0.L)
    ops.RLOAD: ("move.l in_b,d0; bpl.s 1f; moveq #0,d0; 1: cmp.l in_c,d0; blt.s 2f; "
                "move.l in_c,d0; subq.l #1,d0; 2: lsl.l #2,d0; lea in_tab,a0; "
                "move.l 0(a0,d0.l),in_r",
                [("0 <= i < n", 0, 1, 4), ("i >= n", 0, 9, 4), ("i < 0", 0, -1 & 0xFFFFFFFF, 4)]),
}


MAX_PATHS = max(len(paths) for _, paths in INLINE.values())


@njit(cache=True)
def inline_path(op, a, b, c):
    """Index into ``INLINE[op]``'s paths of the branch path the sequence takes.

    ``a, b, c``: the operand values the sequence sees (integer slots; RSEL: the
    condition in ``a``; RLOAD: the index in ``b``, the table length in ``c``).
    """
    if op == ops.RSEL:
        return 0 if a != 0 else 1
    if op == ops.ICLAMP:          # BLE taken when b <= a; BGE taken when c >= max(a, b)
        return (1 if a < b else 0) + (2 if c < max(a, b) else 0)
    if op == ops.ILT:
        return 0 if a < 0 else 1
    if op == ops.IEQ0:
        return 0 if a == 0 else 1
    if op == ops.RLOAD:
        if b < 0:
            return 2
        return 1 if b >= c else 0
    return 0
