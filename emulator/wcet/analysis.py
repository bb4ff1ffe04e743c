"""The worst-case execution time of an image's routine and of everything it calls.

For each function reached from the entry (callees first; recursion is refused): its
control-flow graph (emulator.wcet.cfg), the known bits of the data registers at every
instruction (emulator.wcet.values, a fixpoint over the graph), its loops and their bounds
(a DBcc whose count the known bits bound, else a ``bound`` fact; neither is an error),
every instruction priced (emulator.wcet.price, a call as the callee's bound) and the worst
path solved (emulator.wcet.ipet).  The bound of a function holds for every call of it, so
a callee is solved once.
"""
from __future__ import annotations

import dataclasses

from smc68k.emulator.rom import memory_map as M

from . import cfg as C
from . import instructions as I
from . import ipet, loops, price
from . import values as V
from .errors import WcetError

__all__ = ["FunctionBound", "Result", "analyse", "timer_handler"]

_MAX_REBUILDS = 32       # graph rebuilds while indirect targets are being found


@dataclasses.dataclass(frozen=True)
class FunctionBound:
    """One function's bound: ``clocks`` from its first instruction through its return;
    ``blocks`` on the worst path, each ``{start, end, at, clocks, count}`` (``clocks`` per
    pass, its branch's edges apart); ``calls`` callee entry -> times on the worst path;
    ``loops`` ``{head, at, bound, by}`` each."""

    entry: int
    name: str
    clocks: int
    blocks: tuple
    calls: dict
    loops: tuple


@dataclasses.dataclass(frozen=True)
class Result:
    """The bound of ``entry`` (``name``) with ``wait_states``: ``clocks``; every function
    reached, by entry address; ``heaviest`` ``(name, times, inclusive, exclusive)`` on the
    entry's worst path, most exclusive clocks first; ``notes`` (facts not used)."""

    entry: int
    name: str
    clocks: int
    wait_states: int
    functions: dict
    heaviest: tuple
    notes: tuple


def timer_handler(binary) -> int:
    """The address in the image's vector table for the board's timer (vector 64)."""
    try:
        return binary.read32(4 * M.TIMER_VECTOR)
    except ValueError:
        raise WcetError(f"no vector table at address 0 (vector {M.TIMER_VECTOR}, the timer's, "
                        f"is outside the image): name the routine with --entry") from None


def _call_clobbers(fn, clobbers) -> dict:
    """Per call instruction of ``fn``: the registers its callees may change (None while
    one of them is not analysed yet)."""
    out = {}
    for at, targets in fn.callees.items():
        sets = [clobbers.get(t) for t in targets]
        out[at] = None if any(c is None for c in sets) else frozenset().union(*sets)
    return out


def _transfer(insn, state, read16, calls):
    return V.transfer(insn, state, read16, calls.get(insn.addr))


def _states(fn, read16, clobbers=None) -> dict:
    """Known bits at each block's start (a fixpoint; the entry knows nothing); a call
    changes what its callee may (``clobbers``: callee entry -> registers), else all."""
    calls = _call_clobbers(fn, clobbers or {})
    into = {fn.entry: V.ENTRY}
    todo = [fn.entry]
    succ = {}
    for e in fn.edges:
        succ.setdefault(e.src, []).append(e.dst)
    while todo:
        b = todo.pop()
        state = into[b]
        for insn in fn.blocks[b].insns:
            state = _transfer(insn, state, read16, calls)
        for dst in succ.get(b, ()):
            new = state if dst not in into else V.join(into[dst], state)
            if into.get(dst) != new:
                into[dst] = new
                todo.append(dst)
    return into


def _after(fn, block, state, read16, clobbers, stop=None):
    """The known bits after ``block`` (before the instruction at ``stop``, if given)."""
    calls = _call_clobbers(fn, clobbers)
    for insn in block.insns:
        if insn.addr == stop:
            break
        state = _transfer(insn, state, read16, calls)
    return state


def _build(binary, entry, facts, clobbers) -> tuple:
    """``(graph, unknown)``: the function's graph with its JMP (An)/JSR (An) followed where
    the value analysis knows An (rebuilt until the addresses found are those of the graph
    they complete), and the message for the first one it does not know (or None)."""
    resolved = {}
    for _ in range(_MAX_REBUILDS):
        fn = C.build(binary, entry, facts, resolved)
        into = _states(fn, binary.read16, clobbers)
        found, unknown = {}, None
        for at in (*fn.pending, *resolved):
            block = next(b for b in fn.blocks.values() if b.start <= at < b.end)
            reg = V.A0 + (binary.read16(at) & 7)
            addresses = _after(fn, block, into.get(block.start, V.ENTRY), binary.read16,
                               clobbers, at)[reg]
            if addresses is None:
                unknown = unknown or (
                    f"indirect jump or call at {at:#x} ({binary.name_at(at)}) in {fn.name}: "
                    f"the addresses A{reg - V.A0} may hold there are not known; name its "
                    f"targets with '| @calls SYMBOL' or a 'calls' fact")
                continue
            found[at] = tuple(sorted(a & 0xFFFFFF for a in addresses))
        if found == resolved:
            return fn, unknown
        resolved = found
    raise WcetError(f"{binary.function_name(entry)}: its indirect jumps' targets do not settle "
                    f"in {_MAX_REBUILDS} passes; name them with 'calls' facts")


def _clobbers(fn, clobbers, read16) -> frozenset:
    """The registers a call of ``fn`` may change: its instructions' and its callees'."""
    own = frozenset().union(*(V.changed(i, read16) for b in fn.blocks.values()
                              for i in b.insns))
    return own.union(*(clobbers[t] for targets in fn.callees.values() for t in targets))


def _loop_bound(fn, loop, into, facts, binary, clobbers) -> tuple:
    """``(bound, how)`` of a loop: the head's passes per entry into it (an irreducible
    one's: the passes around it per entry)."""
    found = []
    # a reducible loop's fact is on its branch back; an irreducible one's on any branch in
    # it back to where control enters it (which edge a walk meets going back is the walk's
    # choice), not on an inner loop's
    doors = {loop.head} | {fn.edges[k].dst for k in loop.entries}
    sources = ({fn.edges[k].src for k in loop.back} if loop.reducible else
               {e.src for e in fn.edges if e.src in loop.body and e.dst in doors})
    for src in sorted(sources):
        last = fn.blocks[src].last
        here = facts.get(last.addr, {})
        for key, scope in (("bound", ""), (("bound", fn.entry), f" for {fn.name}")):
            if key in here:
                found.append((here[key], f"fact at {binary.name_at(last.addr)}{scope}"))
    if len(loop.back) == 1:
        edge = fn.edges[loop.back[0]]
        last = fn.blocks[edge.src].last
        reg = last.op & 7
        body = [i for b in loop.body for i in fn.blocks[b].insns if i is not last]
        if (loop.reducible and last.kind == I.DBCC and edge.how == C.TAKEN
                and not any(reg in V.written(i, binary.read16) for i in body)):
            starts = [_after(fn, fn.blocks[fn.edges[k].src], into[fn.edges[k].src],
                             binary.read16, clobbers) for k in loop.entries]
            if loop.head == fn.entry:
                starts.append(V.ENTRY)
            count = max(V.max_value(s[reg], 16) for s in starts)
            found.append((count + 1, f"{last.timed.name} D{reg} <= {count} on entry"))
    if not found:
        branch = max((fn.blocks[fn.edges[k].src].last.addr for k in loop.back))
        shape = ("" if loop.reducible else
                 f" (a cycle entered at more than one block: N counts passes of "
                 f"{binary.name_at(loop.head)} per entry into it)")
        raise WcetError(f"unbounded loop at {branch:#x} ({binary.name_at(branch)}) in "
                        f"{fn.name}: no DBcc count bounds it; annotate the branch "
                        f"'| @bound N' or give a 'bound' fact{shape}")
    return min(found)


def _solve_function(fn, facts, binary, wait_states, bounds, clobbers) -> FunctionBound:
    read16 = binary.read16
    into = _states(fn, read16, clobbers)
    calls = _call_clobbers(fn, clobbers)
    block_clocks = {}
    for start, block in fn.blocks.items():
        state, total = into.get(start, V.ENTRY), 0
        for insn in block.insns:
            if insn.kind not in (I.BRANCH, I.DBCC):
                total += price.instruction(insn, state, facts, wait_states)
            if insn.addr in fn.callees:
                total += max(bounds[t].clocks for t in fn.callees[insn.addr])
            state = _transfer(insn, state, read16, calls)
        block_clocks[start] = total
    edges = []
    for e in fn.edges:
        last = fn.blocks[e.src].last
        on_edge = (price.edge(last, e.how == C.TAKEN, wait_states)
                   if last.kind in (I.BRANCH, I.DBCC) else 0)
        edges.append((e.src, e.dst, on_edge))
    found, problem = [], []
    for loop in loops.find_loops(fn):
        bound, how = _loop_bound(fn, loop, into, facts, binary, clobbers)
        entries = loop.entries + ((len(edges),) if fn.entry in loop.body else ())
        # back edges per entry: one fewer than the passes, unless control may enter the
        # cycle past its head (then the first pass may end on a back edge too)
        problem.append((loop.back, entries, bound - 1 if loop.reducible else bound))
        found.append({"head": loop.head, "at": binary.name_at(loop.head), "bound": bound,
                      "by": how})
    sol = ipet.solve(fn.name, block_clocks, edges, fn.exits, fn.entry, problem)
    calls = {}
    for addr, targets in fn.callees.items():
        block = max(b for b in fn.blocks if b <= addr)
        worst = max(targets, key=lambda t: bounds[t].clocks)
        if sol.block_counts[block]:
            calls[worst] = calls.get(worst, 0) + sol.block_counts[block]
    blocks = tuple({"start": b, "end": fn.blocks[b].end, "at": binary.name_at(b),
                    "clocks": block_clocks[b], "count": sol.block_counts[b]}
                   for b in sorted(fn.blocks))
    return FunctionBound(fn.entry, fn.name, sol.clocks, blocks, calls, tuple(found))


def _heaviest(entry, bounds) -> tuple:
    """(name, times, inclusive, exclusive) per function on the entry's worst path."""
    order, seen = [], set()

    def visit(f):                      # callers before callees
        if f in seen:
            return
        seen.add(f)
        for g in bounds[f].calls:
            visit(g)
        order.append(f)
    visit(entry)
    times = dict.fromkeys(order, 0)
    times[entry] = 1
    for f in reversed(order):
        for g, n in bounds[f].calls.items():
            times[g] += times[f] * n
    rows = []
    for f in order:
        b = bounds[f]
        own = b.clocks - sum(n * bounds[g].clocks for g, n in b.calls.items())
        rows.append((b.name, times[f], times[f] * b.clocks, times[f] * own))
    return tuple(sorted(rows, key=lambda r: -r[3]))


def analyse(binary, entry: int | None = None, facts: dict | None = None,
            wait_states: int = 0, notes=()) -> Result:
    """Bound the routine at ``entry`` (default the timer handler) in ``binary``
    (emulator.wcet.elf.Binary) with ``facts`` (address -> {kind: value}, see
    emulator.wcet.facts.resolve) and ``wait_states`` per bus cycle."""
    if wait_states < 0:
        raise ValueError(f"wait_states: must be >= 0 (got {wait_states})")
    facts = facts or {}
    if entry is None:
        entry = timer_handler(binary)
    bounds, active, clobbers = {}, [], {}

    def bound(addr):
        if addr in bounds:
            return
        if addr in active:
            chain = " -> ".join(binary.function_name(a) for a in active + [addr])
            raise WcetError(f"recursion at {addr:#x}: {chain} (no bound without a depth)")
        active.append(addr)
        while True:        # callees first: what they change decides what is known after them
            fn, unknown = _build(binary, addr, facts, clobbers)
            new = {t for targets in fn.callees.values() for t in targets if t not in bounds}
            for t in sorted(new):
                bound(t)
            if not new:
                break
        if unknown:
            raise WcetError(unknown)
        bounds[addr] = _solve_function(fn, facts, binary, wait_states, bounds, clobbers)
        clobbers[addr] = _clobbers(fn, clobbers, binary.read16)
        active.pop()

    bound(entry)
    top = bounds[entry]
    return Result(entry, top.name, top.clocks, wait_states, dict(bounds),
                  _heaviest(entry, bounds), tuple(notes))
