"""The 68000 code around the emulator's operations, as text: what the cost tables measure.

``INLINE``: each inline opcode as m68k-linux-gnu-gcc -m68000 -O2 emits it for 32-bit
variables in memory, with the operand values that take each of its branch paths.
IDIFF's text depends on its constant operand, the encoder port's width
(:func:`diff_sequence`): its "paths" are the widths, one text each, and ``INLINE`` holds
the text of the paper's 16-bit port; :func:`sequence` gives any operation's text.
(The statements around each runtime call belong to the number format: FFP's in
``emulator/formats/ffp/costs.py``, lb1sf68's in ``emulator/iss/sfcalls.s``.)
``smc68k calibrate`` runs these texts on the instruction-level 68000 to make the
tables; ``emulator.codegen`` compiles whole programs from them; the executor
charges the clocks of the branch path each operation takes (:func:`inline_path`).
"""
from numba import njit

from smc68k.emulator import ops
from smc68k.emulator.peripherals import ENCODER_BITS

__all__ = ["INLINE", "MAX_PATHS", "DIFF_BITS", "inline_path", "diff_sequence", "sequence"]

DIFF_BITS = tuple(range(ENCODER_BITS[0], ENCODER_BITS[1] + 1))    # IDIFF's widths, its paths
_SHIFT_MAX = 8           # LSL/ASR #imm shift by 1 to 8


def _shifts(mnemonic: str, k: int) -> list:
    """``k`` bit shifts of d0 as immediate shifts of at most 8 each."""
    out = []
    while k > 0:
        out.append(f"{mnemonic} #{min(k, _SHIFT_MAX)},d0")
        k -= _SHIFT_MAX
    return out


def diff_sequence(bits: int) -> str:
    """The wrap-safe difference of two ``bits``-wide port readings, sign-extended to 32 bits.

    At 8 and 16 bits the byte or word subtraction wraps at the width and EXT extends it;
    9-15 bits: the word difference shifted up and arithmetically back by 16 - bits; 17-31:
    the same on the long; 32: the long subtraction wraps by itself.  The readings are
    32-bit variables in memory, so the byte is at +3 and the word at +2 (big-endian).
    """
    if bits == 8:
        body = ["move.b in_a+3,d0", "sub.b in_b+3,d0", "ext.w d0", "ext.l d0"]
    elif bits <= 16:
        k = 16 - bits
        body = (["move.w in_a+2,d0", "sub.w in_b+2,d0"] + _shifts("lsl.w", k) +
                _shifts("asr.w", k) + ["ext.l d0"])
    else:
        k = 32 - bits
        body = ["move.l in_a,d0", "sub.l in_b,d0"] + _shifts("lsl.l", k) + _shifts("asr.l", k)
    return "; ".join(body + ["move.l d0,in_r"])

# The inline integer opcodes as m68k-linux-gnu-gcc -m68000 -O2 emits them for
# 32-bit variables in memory (absolute long addresses); operands in_a, in_b, in_c,
# result in_r.  Each entry: (sequence, [(path, a, b, c), ...]).
INLINE = {
    ops.IADD: ("move.l in_a,d0; add.l in_b,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.ISUB: ("move.l in_a,d0; sub.l in_b,d0; move.l d0,in_r", [("", 5, 7, 0)]),
    ops.IDIFF: (diff_sequence(16), [(f"{n} bits", 0x1FFF0, 0x10, n) for n in DIFF_BITS]),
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
_DIFF_FIRST = DIFF_BITS[0]


def sequence(op: int, c: int = 0) -> str:
    """The 68000 text of inline opcode ``op`` whose constant operand is ``c`` (IDIFF: the
    port width; every other opcode has one text)."""
    if op == ops.IDIFF:
        return diff_sequence(int(c))
    return INLINE[op][0]


@njit(cache=True)
def inline_path(op, a, b, c):
    """Index into ``INLINE[op]``'s paths of the branch path the sequence takes.

    ``a, b, c``: the operand values the sequence sees (integer slots; RSEL: the
    condition in ``a``; RLOAD: the index in ``b``, the table length in ``c``; IDIFF: the
    port width in ``c``, one path per width).
    """
    if op == ops.IDIFF:
        return c - _DIFF_FIRST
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
