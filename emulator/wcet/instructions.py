"""One 68000 instruction of an image: its timing (emulator.iss.timing) and where control goes.

The timing model decodes the instruction (its length and ``n(r/w)``, the slowest for a
data-dependent one, or :class:`~smc68k.emulator.iss.timing.UnknownInstruction`); this
module adds the control flow the analysis needs: the kind (:data:`KINDS`) and, for a
branch, jump or call whose target the encoding fixes, the target address.  ``TRAP #n``
is a call of the handler in vector 32 + n (an indirect call if the image has no vector
table); ``STOP`` with the interrupt mask at 7 halts
(the path ends there, as at a return).
"""
from __future__ import annotations

import dataclasses

from smc68k.emulator.iss import timing

__all__ = ["Insn", "decode", "KINDS", "NEXT", "BRANCH", "DBCC", "JUMP", "CALL", "RETURN",
           "HALT", "INDIRECT_JUMP", "INDIRECT_CALL"]

NEXT, BRANCH, DBCC, JUMP, CALL, RETURN, HALT, INDIRECT_JUMP, INDIRECT_CALL = (
    "next", "branch", "dbcc", "jump", "call", "return", "halt", "indirect jump",
    "indirect call")
KINDS = (NEXT, BRANCH, DBCC, JUMP, CALL, RETURN, HALT, INDIRECT_JUMP, INDIRECT_CALL)
_STOP, _MASK_ALL = 0x4E72, 0x0700

_RETURNS = frozenset((0x4E73, 0x4E75, 0x4E77))      # RTE, RTS, RTR


@dataclasses.dataclass(frozen=True)
class Insn:
    """An instruction at ``addr``: its word ``op``, ``timed`` (the timing model's entry),
    control ``kind`` and ``target`` (None unless the encoding fixes one)."""

    addr: int
    op: int
    timed: timing.Timed
    kind: str
    target: int | None = None

    @property
    def end(self) -> int:
        """The address after the instruction."""
        return self.addr + self.timed.length

    @property
    def short_branch(self) -> bool:
        """A ``Bcc.S`` (8-bit displacement): its not-taken case is one bus read shorter."""
        return self.op & 0xFF != 0


def _signed16(w: int) -> int:
    return w - ((w & 0x8000) << 1)


def _control_target(read16, addr: int, op: int) -> int | None:
    """The target of a JMP/JSR whose EA fixes it (abs.W, abs.L, d16(PC)), else None."""
    mode, reg = (op >> 3) & 7, op & 7
    if mode != 7:
        return None
    if reg == 0:
        return _signed16(read16(addr + 2)) & 0xFFFFFF
    if reg == 1:
        return ((read16(addr + 2) << 16) | read16(addr + 4)) & 0xFFFFFF
    if reg == 2:
        return (addr + 2 + _signed16(read16(addr + 2))) & 0xFFFFFF
    return None


def _pops_and_returns(read16, addr: int, op: int) -> bool:
    """``JMP (An)`` right after ``MOVEA.L (A7),An`` and ``LEA d16(A7),A7`` (or ``ADDQ.L
    #n,A7``): a return that also pops the caller's arguments, as code for the 68000 (which
    has no ``RTD``) writes a callee-pops convention (Free Pascal's default)."""
    n = op & 7
    try:
        if read16(addr - 4) == 0x4FEF:              # LEA d16(A7),A7
            load = read16(addr - 6)
        elif read16(addr - 2) & 0xF1FF == 0x508F:   # ADDQ.L #n,A7
            load = read16(addr - 4)
        else:
            return False
    except ValueError:                              # before the image's first word
        return False
    return load == 0x2057 | (n << 9)                # MOVEA.L (A7),An


def decode(read16, addr: int) -> Insn:
    """The instruction at ``addr`` (``read16(a)`` gives the image's words)."""
    timed = timing.decode(read16, addr)
    op = read16(addr)
    top = op >> 12
    if op in _RETURNS or (op & 0xFFF8 == 0x4ED0 and _pops_and_returns(read16, addr, op)):
        return Insn(addr, op, timed, RETURN)
    if op == _STOP and read16(addr + 2) & _MASK_ALL == _MASK_ALL:
        return Insn(addr, op, timed, HALT)    # no interrupt below level 7 resumes it
    if top == 6:
        disp = op & 0xFF
        offset = _signed16(read16(addr + 2)) if disp == 0 else disp - ((disp & 0x80) << 1)
        target = addr + 2 + offset
        cc = (op >> 8) & 15
        kind = JUMP if cc == 0 else CALL if cc == 1 else BRANCH
        return Insn(addr, op, timed, kind, target & 0xFFFFFF)
    if top == 5 and (op >> 6) & 3 == 3 and (op >> 3) & 7 == 1:
        return Insn(addr, op, timed, DBCC, (addr + 2 + _signed16(read16(addr + 2))) & 0xFFFFFF)
    if 0x4E40 <= op <= 0x4E4F:          # TRAP #n: its handler through vector 32 + n
        vector = 4 * (32 + (op & 15))
        try:
            handler = ((read16(vector) << 16) | read16(vector + 2)) & 0xFFFFFF
        except ValueError:              # no vector table in the image: a fact must say
            return Insn(addr, op, timed, INDIRECT_CALL)
        return Insn(addr, op, timed, CALL, handler)
    if op & 0xFF80 == 0x4E80:           # JSR (bit 6 clear) / JMP (bit 6 set)
        target = _control_target(read16, addr, op)
        call = not op & 0x40
        if target is None:
            return Insn(addr, op, timed, INDIRECT_CALL if call else INDIRECT_JUMP)
        return Insn(addr, op, timed, CALL if call else JUMP, target)
    return Insn(addr, op, timed, NEXT)
