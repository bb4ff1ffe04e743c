"""A simple value analysis of the registers: which bits of D0-D7 and A0-A7 are known.

A data register is a pair ``(mask, value)``: the bits set in ``mask`` are known to equal
those of ``value``.  An address register is the set of addresses it may hold (a
frozenset of at most :data:`MAX_TARGETS`), or None when nothing is known.  The few instructions that make bits known are modelled (MOVEQ,
MOVE of an immediate or of another data register, CLR, SWAP, EXG, AND/OR with a
register or an immediate; LEA of an absolute or PC-relative address, MOVEA.L of an
immediate or a register); every other instruction that writes a register makes the part
it writes (byte, word or long) unknown (an address register it post-increments or
pre-decrements too), a call makes every register unknown, and A7 is never known.
This bounds a DBcc loop's count (``MOVEQ #n,Dk`` before it), a shift's count register and
the ones of a MULU/MULS source (``CLR.B`` leaves eight zero bits), and finds where a
``JMP (An)`` goes back to when the code loaded An with ``LEA label,An`` (lb1sf68's
shared rounding code returns that way), which is all the analysis asks.
"""
from __future__ import annotations

from . import instructions as I

__all__ = ["UNKNOWN", "ENTRY", "A0", "M32", "MAX_TARGETS", "State", "transfer", "join",
           "written", "written_address", "changed", "max_value"]

M32 = 0xFFFFFFFF
UNKNOWN = (0, 0)
State = tuple            # D0..D7 as (mask, value), then A0..A7 as address sets or None
ENTRY: State = (UNKNOWN,) * 8 + (None,) * 8
A0 = 8                   # index of A0 in a State
MAX_TARGETS = 16         # more possible addresses than this: unknown
_SIZE_MASK = (0xFF, 0xFFFF, M32)
_MOVE_SIZE = {1: 0, 3: 1, 2: 2}


def join(a: State, b: State) -> State:
    """The bits known, and equal, in both states; the addresses either may hold."""
    out = []
    for (ma, va), (mb, vb) in zip(a[:A0], b[:A0]):
        m = ma & mb & ~(va ^ vb) & M32
        out.append((m, va & m))
    for sa, sb in zip(a[A0:], b[A0:]):
        both = None if sa is None or sb is None else sa | sb
        out.append(both if both is not None and len(both) <= MAX_TARGETS else None)
    return tuple(out)


def _as_address(known):
    """Data-register bits -> an address set (all bits known) or None."""
    m, v = known
    return frozenset((v,)) if m == M32 else None


def _as_data(addresses):
    """An address set -> data-register bits (known if it is one address)."""
    if addresses is not None and len(addresses) == 1:
        return (M32, next(iter(addresses)))
    return UNKNOWN


def max_value(known: tuple, bits: int) -> int:
    """The largest value the low ``bits`` of a register may hold."""
    m, v = known
    lim = (1 << bits) - 1
    return (v | (~m & M32)) & lim



def _set(state, reg, size, mask, value):
    """Write the low part of ``size`` (0 B, 1 W, 2 L) of ``reg`` with known bits."""
    part = _SIZE_MASK[size]
    m0, v0 = state[reg]
    m = (m0 & ~part) | (mask & part)
    v = (v0 & ~part) | (value & mask & part)
    out = list(state)
    out[reg] = (m & M32, v & M32)
    return tuple(out)


def _unknown(state, reg, size):
    return _set(state, reg, size, 0, 0)


def _immediate(read16, insn, size):
    at = insn.addr + 2
    if size == 2:
        return (read16(at) << 16) | read16(at + 2)
    return read16(at) & _SIZE_MASK[size]


def _dests(op: int) -> list:
    """``(reg, size)`` of the data registers the instruction writes (as far as the encoding
    shows; calls are handled by the caller)."""
    top, mode, low = op >> 12, (op >> 3) & 7, op & 7
    high, size = (op >> 9) & 7, (op >> 6) & 3
    opmode = (op >> 6) & 7
    if top == 0:
        if op & 0x0100:
            if mode == 1:                                   # MOVEP
                return [] if op & 0x80 else [(high, 2)]
            return [(low, 2)] if mode == 0 and size else []  # BCHG/BCLR/BSET Dn,Dn
        kind = (op >> 9) & 7
        if kind == 4:
            return [(low, 2)] if mode == 0 and size else []
        return [(low, size)] if mode == 0 and kind != 6 and size < 3 else []
    if top in (1, 2, 3):
        return [(high, _MOVE_SIZE[top])] if (op >> 6) & 7 == 0 else []
    if top == 4:
        sub = (op >> 8) & 0xF
        if op & 0x0100:
            return []                                       # LEA, CHK
        if sub in (0, 2, 4, 6) and size < 3 and mode == 0:
            return [(low, size)]
        if sub == 0 and size == 3 and mode == 0:
            return [(low, 1)]                               # MOVE SR,Dn
        if sub == 8 and mode == 0:
            return [(low, {0: 0, 1: 2, 2: 1, 3: 2}[size])]  # NBCD, SWAP, EXT.W, EXT.L
        return []                           # MOVEM to registers: written() reads its mask
    if top == 5:
        if size == 3:
            return [(low, 1 if mode == 1 else 0)] if mode in (0, 1) else []   # DBcc, Scc
        return [(low, size)] if mode == 0 else []
    if top == 7:
        return [(high, 2)]
    if top in (8, 9, 0xB, 0xC, 0xD):
        if top in (8, 0xC) and opmode in (3, 7):
            return [(high, 2)]                              # MULx, DIVx
        if top in (9, 0xB, 0xD) and opmode in (3, 7):
            return []                                       # SUBA, CMPA, ADDA
        if top == 0xB:
            return [(low, opmode & 3)] if opmode >= 4 and mode == 0 else []   # EOR / CMP
        if top == 0xC and opmode >= 4 and (op >> 3) & 0x3F in (0x28, 0x31):  # EXG
            return [(high, 2)] + ([(low, 2)] if (op >> 3) & 0x3F == 0x28 else [])
        if opmode >= 4:
            # ADDX/SUBX/ABCD/SBCD Dy,Dx write Dx; Dn,<ea> writes memory
            return [(high, opmode & 3 if top in (9, 0xD) else 0)] if (op >> 3) & 7 == 0 else []
        return [(high, opmode & 3)]
    if top == 0xE:
        return [(low, size)] if size < 3 else []
    return []


def written(insn, read16) -> frozenset:
    """The data registers ``insn`` may change (every one for a call)."""
    if insn.kind in (I.CALL, I.INDIRECT_CALL):
        return frozenset(range(8))
    op = insn.op
    if op >> 12 == 4 and (op >> 8) & 0xF == 0xC and (op >> 6) & 3 >= 2:   # MOVEM to regs
        mask = read16(insn.addr + 2)
        return frozenset(r for r in range(8) if mask >> r & 1)
    return frozenset(r for r, _ in _dests(op))


def transfer(insn, state: State, read16, clobbers=None) -> State:
    """The known bits after ``insn`` (``state`` before it); for a call, ``clobbers`` is
    what the callee may change (register indices, D0..D7 then A0..A7), None if unknown."""
    if insn.kind in (I.CALL, I.INDIRECT_CALL) and clobbers is not None:
        out = [UNKNOWN if r in clobbers else s for r, s in enumerate(state[:A0])]
        out += [None if A0 + r in clobbers else s for r, s in enumerate(state[A0:])]
        out[A0 + 7] = None
        return tuple(out)
    out = _data_transfer(insn, state, read16)
    return _address_transfer(insn, out, state, read16)


def changed(insn, read16) -> frozenset:
    """The registers ``insn`` itself may change (D0..D7 = 0..7, A0..A7 = 8..15; a call's
    callee apart)."""
    if insn.kind in (I.CALL, I.INDIRECT_CALL):
        return frozenset((A0 + 7,))
    return written(insn, read16) | frozenset(A0 + r for r in written_address(insn, read16))


def _data_transfer(insn, state: State, read16) -> State:
    op, top = insn.op, insn.op >> 12
    mode, low, high = (op >> 3) & 7, op & 7, (op >> 9) & 7
    if top == 7:                                            # MOVEQ
        return _set(state, high, 2, M32, (op & 0xFF) - ((op & 0x80) << 1))
    if top in (1, 2, 3) and (op >> 6) & 7 == 0:             # MOVE <ea>,Dn
        size = _MOVE_SIZE[top]
        if mode == 0:
            m, v = state[low]
            return _set(state, high, size, m, v)
        if op & 0x3F == 0x3C:
            return _set(state, high, size, M32, _immediate(read16, insn, size))
        return _unknown(state, high, size)
    if op & 0xFF00 == 0x4200 and (op >> 6) & 3 < 3 and mode == 0:    # CLR.x Dn
        return _set(state, low, (op >> 6) & 3, M32, 0)
    if op & 0xFFF8 == 0x4840:                               # SWAP
        m, v = state[low]
        return _set(state, low, 2, ((m << 16) | (m >> 16)) & M32, ((v << 16) | (v >> 16)) & M32)
    if top == 0xC and (op >> 3) & 0x3F == 0x28 and op & 0x100:       # EXG Dx,Dy
        out = list(state)
        out[high], out[low] = state[low], state[high]
        return tuple(out)
    logic = _logic(insn, state, read16)
    if logic is not None:
        return logic
    out = state
    for reg in written(insn, read16):
        sizes = [s for r, s in _dests(op) if r == reg] or [2]
        out = _unknown(out, reg, max(sizes))
    return out


def _combine(name, a, b):
    (ma, va), (mb, vb) = a, b
    if name == "AND":
        zero = (ma & ~va) | (mb & ~vb)
        one = ma & va & mb & vb
    else:
        one = (ma & va) | (mb & vb)
        zero = ma & ~va & mb & ~vb
    return (zero | one) & M32, one & M32


def _logic(insn, state, read16):
    """AND/OR of a data register or an immediate into a data register, else None."""
    op, top = insn.op, insn.op >> 12
    mode, low, high = (op >> 3) & 7, op & 7, (op >> 9) & 7
    size = (op >> 6) & 3
    if top in (8, 0xC) and (op >> 6) & 7 < 3 and mode == 0:          # OR/AND Dy,Dx
        name = "AND" if top == 0xC else "OR"
        return _set(state, high, size, *_combine(name, state[high], state[low]))
    if top == 0 and not op & 0x100 and (op >> 9) & 7 in (0, 1) and size < 3 and mode == 0:
        # ORI/ANDI #,Dn
        name = "AND" if (op >> 9) & 7 == 1 else "OR"
        imm = _immediate(read16, insn, size)
        return _set(state, low, size, *_combine(name, state[low], (M32, imm)))
    return None


def _signed16(w: int) -> int:
    return w - ((w & 0x8000) << 1)


def _lea_address(insn, read16) -> int | None:
    """The address a LEA/MOVEA source names when the encoding fixes it."""
    op = insn.op
    mode, reg = (op >> 3) & 7, op & 7
    if mode != 7:
        return None
    if reg == 0:
        return _signed16(read16(insn.addr + 2)) & M32
    if reg == 1:
        return (read16(insn.addr + 2) << 16) | read16(insn.addr + 4)
    if reg == 2:
        return (insn.addr + 2 + _signed16(read16(insn.addr + 2))) & M32
    return None


def written_address(insn, read16) -> frozenset:
    """The address registers (0..7) ``insn`` may change (every one for a call)."""
    if insn.kind in (I.CALL, I.INDIRECT_CALL):
        return frozenset(range(8))
    op, top = insn.op, insn.op >> 12
    mode, low, high = (op >> 3) & 7, op & 7, (op >> 9) & 7
    out = {7}
    if mode in (3, 4) and top != 6 and top != 7:
        out.add(low)                                        # (An)+, -(An)
    if top in (1, 2, 3) and (op >> 6) & 7 in (1, 3, 4):
        out.add(high)                                       # MOVEA, MOVE to (An)+/-(An)
    if top == 4 and op & 0x1C0 == 0x1C0:
        out.add(high)                                       # LEA
    if top in (9, 0xD) and (op >> 6) & 3 == 3:
        out.add(high)                                       # ADDA, SUBA
    if top == 5 and (op >> 6) & 3 < 3 and mode == 1:
        out.add(low)                                        # ADDQ/SUBQ #,An
    if top in (8, 9, 0xB, 0xC, 0xD) and (op >> 6) & 7 >= 4 and mode == 1:
        out.update((low, high))                             # CMPM, ADDX/SUBX/ABCD/SBCD -(An)
    if top == 0xC and (op >> 3) & 0x3F in (0x29, 0x31):
        out.update((low, high) if (op >> 3) & 0x3F == 0x29 else (low,))   # EXG with An
    if 0x4E50 <= op <= 0x4E5F or 0x4E68 <= op <= 0x4E6F:
        out.add(low)                                        # LINK, UNLK, MOVE USP,An
    if top == 4 and (op >> 8) & 0xF == 0xC and (op >> 6) & 3 >= 2:
        mask = read16(insn.addr + 2)
        out.update(r for r in range(8) if mask >> (8 + r) & 1)      # MOVEM to registers
    return frozenset(out)


def _address_transfer(insn, out: State, before: State, read16) -> State:
    """``out`` (the data registers done) with the address registers after ``insn``."""
    op, top = insn.op, insn.op >> 12
    mode, low, high = (op >> 3) & 7, op & 7, (op >> 9) & 7
    regs = list(out)
    known = {}
    if top == 4 and op & 0x1C0 == 0x1C0:                   # LEA
        addr = _lea_address(insn, read16)
        known[high] = None if addr is None else frozenset((addr,))
    elif top == 2 and (op >> 6) & 7 == 1:                  # MOVEA.L
        if mode == 0:
            known[high] = _as_address(before[low])
        elif mode == 1:
            known[high] = before[A0 + low]
        elif op & 0x3F == 0x3C:
            known[high] = frozenset((_immediate(read16, insn, 2),))
    elif top == 0xC and (op >> 3) & 0x3F == 0x31:          # EXG Dx,Ay
        regs[high], known[low] = _as_data(before[A0 + low]), _as_address(before[high])
    elif top == 0xC and (op >> 3) & 0x3F == 0x29:          # EXG Ax,Ay
        known[high], known[low] = before[A0 + low], before[A0 + high]
    for r in written_address(insn, read16):
        regs[A0 + r] = known.get(r)
    regs[A0 + 7] = None
    return tuple(regs)
