"""Implicit path enumeration: a function's worst path as an integer linear program.

One integer variable per edge (and one entering the function, one leaving each block that
returns) counts how often control takes it.  Control entering a block leaves it (flow
conservation), the function is entered once, and each loop's back edges are taken at
most a given number of times per entry into the loop.  The objective, maximised, is each
edge's clocks (a branch's taken or fall-through price) plus those of the block it enters;
scipy's ``milp`` (HiGHS) solves it exactly.
"""
from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import LinearConstraint, milp

from .errors import WcetError

__all__ = ["Solution", "solve"]


@dataclasses.dataclass(frozen=True)
class Solution:
    """``clocks`` of the worst path, ``block_counts`` (block -> times on it) and
    ``edge_counts`` (index into the edges -> times)."""

    clocks: int
    block_counts: dict
    edge_counts: dict


def solve(name, blocks, edges, exits, entry, loops) -> Solution:
    """The worst path of one function.

    ``blocks``: block -> clocks; ``edges``: ``(src, dst, clocks)``; ``exits``: the blocks
    that return; ``entry``: the entry block; ``loops``: ``(back edge indices, entry edge
    indices, back edges per entry)`` each, the index ``len(edges)`` standing for the way
    into the function (``name`` for messages).
    """
    order = sorted(blocks)
    row = {b: k for k, b in enumerate(order)}
    n_edges = len(edges)
    n = n_edges + 1 + len(exits)            # the edges, the way in, the ways out
    gain = np.zeros(n)
    flow = np.zeros((len(order), n))
    for k, (src, dst, clocks) in enumerate(edges):
        gain[k] = clocks + blocks[dst]
        flow[row[src], k] -= 1
        flow[row[dst], k] += 1
    start = n_edges
    gain[start] = blocks[entry]
    flow[row[entry], start] += 1
    for j, b in enumerate(exits):
        flow[row[b], start + 1 + j] -= 1
    rows = [flow]
    lower, upper = [np.zeros(len(order))], [np.zeros(len(order))]
    once = np.zeros((1, n))
    once[0, start] = 1
    rows.append(once)
    lower.append(np.ones(1))
    upper.append(np.ones(1))
    for back, entries, per_entry in loops:
        r = np.zeros((1, n))
        r[0, list(back)] = 1
        r[0, list(entries)] -= per_entry
        rows.append(r)
        lower.append(np.full(1, -np.inf))
        upper.append(np.zeros(1))
    a = np.vstack(rows)
    res = milp(-gain, constraints=LinearConstraint(a, np.concatenate(lower), np.concatenate(upper)),
               integrality=np.ones(n))
    if res.status != 0 or res.x is None:
        raise WcetError(f"{name}: the path problem has no solution ({res.message})")
    x = np.rint(res.x).astype(np.int64)
    counts = {b: 0 for b in order}
    for k, (_, dst, _) in enumerate(edges):
        counts[dst] += int(x[k])
    counts[entry] += int(x[start])
    return Solution(int(round(float(gain @ x))), counts,
                    {k: int(x[k]) for k in range(n_edges) if x[k]})
