"""The loops of a control-flow graph: dominators, retreating edges, the loops they close.

A depth-first walk from the entry finds the retreating edges (to a block still on the
walk's path); removing them leaves no cycle, so bounding how often each is taken bounds
every path.  Retreating edges to one block make one loop, its ``head``.  When the head
dominates the edges' sources (a reducible loop, what structured code makes) the body is
the natural loop: the head and every block that reaches a source without passing it, and
control enters only at the head.  Otherwise (a cycle entered at several blocks, as gcc's
loop rotation can leave it) the body is the head's strongly connected component and its
entries are every edge into it; a loop bound then counts passes of the head per entry
into the component.
"""
from __future__ import annotations

import dataclasses

__all__ = ["Loop", "find_loops"]


@dataclasses.dataclass(frozen=True)
class Loop:
    """``head`` (block address), ``body`` (block addresses, the head included), the
    indices into the function's edges of its ``back`` (retreating) edges and of its
    ``entries``; ``reducible``: control enters only at the head."""

    head: int
    body: frozenset
    back: tuple
    entries: tuple
    reducible: bool


def _dominators(function) -> dict:
    order = sorted(function.blocks)
    preds = {b: [e.src for e in function.edges if e.dst == b] for b in order}
    dom = {b: set(order) for b in order}
    dom[function.entry] = {function.entry}
    changed = True
    while changed:
        changed = False
        for b in order:
            if b == function.entry:
                continue
            ps = [dom[p] for p in preds[b]]
            new = set.intersection(*ps) | {b} if ps else {b}
            if new != dom[b]:
                dom[b], changed = new, True
    return dom


def _retreating(function) -> set:
    """Indices of the edges a depth-first walk from the entry meets going back up its path."""
    out_edges = {b: [] for b in function.blocks}
    for k, e in enumerate(function.edges):
        out_edges[e.src].append(k)
    on_path, done, found = set(), set(), set()
    stack = [(function.entry, iter(out_edges[function.entry]))]
    on_path.add(function.entry)
    while stack:
        node, it = stack[-1]
        k = next(it, None)
        if k is None:
            stack.pop()
            on_path.discard(node)
            done.add(node)
            continue
        dst = function.edges[k].dst
        if dst in on_path:
            found.add(k)
        elif dst not in done:
            on_path.add(dst)
            stack.append((dst, iter(out_edges[dst])))
    return found


def _reach(start, step) -> set:
    seen, todo = {start}, [start]
    while todo:
        for n in step(todo.pop()):
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


def find_loops(function) -> list:
    """The loops of ``function`` (a :class:`~smc68k.emulator.wcet.cfg.Function`),
    innermost first."""
    dom = _dominators(function)
    edges = function.edges
    succ, pred = {b: [] for b in function.blocks}, {b: [] for b in function.blocks}
    for e in edges:
        succ[e.src].append(e.dst)
        pred[e.dst].append(e.src)
    back = _retreating(function)
    loops = []
    for head in sorted({edges[k].dst for k in back}):
        mine = tuple(k for k in sorted(back) if edges[k].dst == head)
        reducible = all(head in dom[edges[k].src] for k in mine)
        if reducible:
            body, todo = {head}, [edges[k].src for k in mine]
            while todo:
                b = todo.pop()
                if b not in body:
                    body.add(b)
                    todo.extend(pred[b])
        else:
            body = _reach(head, succ.__getitem__) & _reach(head, pred.__getitem__)
        entries = tuple(k for k, e in enumerate(edges) if e.dst in body and e.src not in body)
        loops.append(Loop(head, frozenset(body), mine, entries, reducible))
    return sorted(loops, key=lambda loop: len(loop.body))
