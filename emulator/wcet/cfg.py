"""A function's control-flow graph, rebuilt from the image's code.

A function is the code reached from its entry by branches, jumps and falling through;
calls (JSR/BSR with a target the encoding fixes, TRAP through its vector) leave it and
come back, so they stay inside a block.  An indirect jump or call goes where a ``calls``
fact names, or where ``resolved`` says (the caller's value analysis found the address
register of a ``JMP (An)``/``JSR (An)``); one through ``(An)`` that neither settles is
left ``pending`` for that analysis, any other is an error naming its address.
"""
from __future__ import annotations

import dataclasses

from . import instructions as I
from .errors import WcetError

__all__ = ["Block", "Edge", "Function", "build", "TAKEN", "FALL"]

TAKEN, FALL = "taken", "fall"
_ENDS_BLOCK = frozenset((I.BRANCH, I.DBCC, I.JUMP, I.RETURN, I.HALT, I.INDIRECT_JUMP))


@dataclasses.dataclass(frozen=True)
class Edge:
    """Control from block ``src`` to block ``dst`` (start addresses); ``how`` is
    :data:`TAKEN` (the terminating branch goes) or :data:`FALL` (it falls through)."""

    src: int
    dst: int
    how: str


@dataclasses.dataclass
class Block:
    """Instructions from ``start``; ``insns`` in order; the last one ends the block."""

    start: int
    insns: list

    @property
    def end(self) -> int:
        """The address after the block."""
        return self.insns[-1].end

    @property
    def last(self):
        """The terminating instruction."""
        return self.insns[-1]


@dataclasses.dataclass
class Function:
    """``entry`` and ``name``; ``blocks`` by start address; ``edges``; ``exits`` the blocks
    that return or halt; ``callees`` per call instruction's address, the addresses it may call;
    ``pending`` the indirect jumps and calls through ``(An)`` with no targets yet."""

    entry: int
    name: str
    blocks: dict
    edges: list
    exits: list
    callees: dict
    pending: tuple = ()


def _through_register(insn) -> bool:
    return insn.op & 0x38 == 0x10                 # JMP (An) / JSR (An)


def _targets(insn, facts, binary, fname, resolved) -> tuple | None:
    """The addresses an indirect jump or call reaches (None: pending)."""
    named = facts.get(insn.addr, {}).get("calls", resolved.get(insn.addr))
    if named is None and _through_register(insn):
        return None
    if named is None:
        raise WcetError(f"{insn.kind} at {insn.addr:#x} ({binary.name_at(insn.addr)}) in "
                        f"{fname}: its targets are not in the code; name them with a "
                        f"'| @calls SYMBOL' annotation or a 'calls' fact")
    return named


def _successors(insn, facts, binary, fname, resolved) -> list:
    """(address, how) of the instructions control may reach next within the function."""
    if insn.kind in (I.RETURN, I.HALT):
        return []
    if insn.kind == I.JUMP:
        return [(insn.target, TAKEN)]
    if insn.kind == I.INDIRECT_JUMP:
        return [(t, TAKEN) for t in _targets(insn, facts, binary, fname, resolved) or ()]
    if insn.kind in (I.BRANCH, I.DBCC):
        return [(insn.target, TAKEN), (insn.end, FALL)]
    return [(insn.end, FALL)]


def build(binary, entry: int, facts: dict, resolved=None) -> Function:
    """The control-flow graph of the function entered at ``entry`` (``resolved``: targets
    of indirect jumps and calls by address, found so far)."""
    resolved = resolved or {}
    fname = binary.function_name(entry)
    code, leaders, todo = {}, {entry}, [entry]
    while todo:
        addr = todo.pop()
        if addr in code:
            continue
        if addr % 2:
            raise WcetError(f"odd code address {addr:#x} reached in {fname}")
        try:
            insn = I.decode(binary.read16, addr)
        except ValueError as exc:        # UnknownInstruction, or outside the image
            raise WcetError(f"{fname}: {exc}") from None
        code[addr] = insn
        nexts = _successors(insn, facts, binary, fname, resolved)
        if insn.kind in _ENDS_BLOCK:
            leaders.update(a for a, _ in nexts)
        todo.extend(a for a, _ in nexts)
    blocks, edges, exits, callees, pending = {}, [], [], {}, []
    for start in sorted(leaders):
        insns, addr = [], start
        while True:
            insn = code[addr]
            insns.append(insn)
            if insn.kind == I.CALL:
                callees[insn.addr] = (insn.target,)
            elif insn.kind == I.INDIRECT_CALL:
                found = _targets(insn, facts, binary, fname, resolved)
                if found is None:
                    pending.append(insn.addr)
                else:
                    callees[insn.addr] = found
            if insn.kind in _ENDS_BLOCK or insn.end in leaders:
                break
            addr = insn.end
        blocks[start] = Block(start, insns)
        last = insns[-1]
        if last.kind in (I.RETURN, I.HALT):
            exits.append(start)
        if last.kind == I.INDIRECT_JUMP and _targets(last, facts, binary, fname, resolved) is None:
            pending.append(last.addr)
        edges += [Edge(start, dst, how)
                  for dst, how in _successors(last, facts, binary, fname, resolved)]
    return Function(entry, fname, blocks, edges, exits, callees, tuple(pending))
