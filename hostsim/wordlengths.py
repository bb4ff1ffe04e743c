"""Word lengths chosen under a tolerance: the fewest worst-case cycles whose tracking holds.

:func:`search` chooses 16 or 32 bits for each value of the program (a copy group of
real slots shares one word) and takes each value's fraction length from its magnitude
for that word (:meth:`FixedFormat.propose` with ``words``).  The cost is the step's
static worst case (the sum of the operations' worst-case clocks, ``unit.op_wcet``); the
constraint, on every scenario (the experiment with and without the load, and any given):
the fixed run's largest tracking error at most ``tolerance`` above float64's with the
same computation delay (float64 run with the fixed run's own step times,
``delay_of``), and no overflow.

The search starts from every value in 32 bits (which must hold the tolerance) and tries
each value in 16 bits in the order of the cycles that saves, largest first, keeping a
change when the constraint still holds (a greedy descent, one pair of closed-loop runs
per scenario and value).  Every scaling it runs is a point of :attr:`Search.points`;
:attr:`Search.front` is their Pareto front (no other point has fewer cycles and less
error).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from smc68k.emulator.formats.fixed.scaling import copy_groups
from smc68k.hostsim.ranges import scenario_configs
from smc68k.hostsim.simulate import simulate

__all__ = ["Point", "Search", "evaluate", "search"]


@dataclass(frozen=True)
class Point:
    """One scaling tried: its values in 32 bits, its static worst case (cycles), the
    excess of its largest |e| over float64's (rad, the worst scenario), its overflows
    and whether the search kept it."""
    words32: int
    cycles: int
    excess_rad: float
    overflows: int
    kept: bool

    def to_json(self) -> dict:
        return {"words32": self.words32, "cycles": self.cycles, "excess_rad": self.excess_rad,
                "overflows": self.overflows, "kept": self.kept}


@dataclass(frozen=True)
class Search:
    """The search's result: the chosen ``scaling`` and its point, the all-32-bit point it
    started from, every point tried, and the tolerance."""
    scaling: object
    chosen: Point
    start: Point
    points: tuple
    tolerance: float

    @property
    def front(self) -> list:
        """The Pareto front of the points (fewer cycles and less excess error), by cycles."""
        ok = sorted((p for p in self.points if p.overflows == 0),
                    key=lambda p: (p.cycles, p.excess_rad))
        front, best = [], np.inf
        for p in ok:
            if p.excess_rad < best:
                front.append(p)
                best = p.excess_rad
        return front

    def to_json(self) -> dict:
        return {"tolerance_rad": self.tolerance, "chosen": self.chosen.to_json(),
                "all_32_bit": self.start.to_json(),
                "front": [p.to_json() for p in self.front],
                "points": [p.to_json() for p in self.points]}


def evaluate(cfgs, base, program, magnitude, proved, words):
    """``(scaling, cycles, excess, overflows)`` of ``base`` with word lengths ``words``."""
    scaling = base.propose(program, magnitude, proved=proved, words=words)
    unit = base.with_scaling(scaling)
    cycles = int(unit.op_wcet(program).sum())
    excess, overflows = -np.inf, 0
    for c in cfgs:
        run = simulate(replace(c, scenario=replace(c.scenario, arith=unit)))
        ref = simulate(replace(c, scenario=replace(c.scenario, arith="float64")), delay_of=unit)
        excess = max(excess, float(np.abs(run.error).max() - np.abs(ref.error).max()))
        overflows += int(run.summary()["overflows"])
    return scaling, cycles, excess, overflows


def search(cfg, base, program, magnitude, tolerance: float, proved=False, extra=(),
           progress=None) -> Search:
    """The word lengths of least static worst case within ``tolerance`` (see the module).

    Parameters
    ----------
    cfg : hostsim.config.Config
    base : FixedFormat
        A fixed format of mixed words (``word_bits`` None): its rounding, overflow, margin.
    program : Program
    magnitude : ndarray
        Each real slot's largest magnitude (logged, or proved plus round-off).
    tolerance : float
        The largest excess of the fixed run's max |e| over float64's (rad).
    proved : bool or array of bool
        Which magnitudes are proved (no margin, no saturation check).
    extra : sequence of dict
        More scenarios (Scenario overrides).
    progress : callable, optional
        Called with (values tried, values) after each.

    Raises
    ------
    ValueError
        When every value in 32 bits misses the tolerance already (nothing to choose).
    """
    cfgs = scenario_configs(cfg, extra)
    groups = copy_groups(program)
    members = {}
    for s, g in enumerate(groups):
        members.setdefault(g, []).append(s)
    n = len(program.real_init)
    words = [32] * n
    scaling, cycles, excess, ovf = evaluate(cfgs, base, program, magnitude, proved, words)
    start = Point(n, cycles, excess, ovf, True)
    if excess > tolerance or ovf:
        raise ValueError(f"every value in 32 bits already misses the tolerance: max |e| "
                         f"{excess:+.3g} rad from float64's, {ovf} overflows")

    def flipped(g):
        w = list(words)
        for s in members[g]:
            w[s] = 16
        return w

    saving = {}
    for g in members:
        unit = base.with_scaling(base.propose(program, magnitude, proved=proved,
                                              words=flipped(g)))
        saving[g] = cycles - int(unit.op_wcet(program).sum())
    order = sorted(members, key=lambda g: (-saving[g], g))
    points, best = [start], (scaling, start)
    for i, g in enumerate(order):
        trial = flipped(g)
        sc, cyc, exc, ov = evaluate(cfgs, base, program, magnitude, proved, trial)
        kept = exc <= tolerance and ov == 0 and cyc <= best[1].cycles
        point = Point(trial.count(32), cyc, exc, ov, kept)
        points.append(point)
        if kept:
            words, best = trial, (sc, point)
        if progress is not None:
            progress(i + 1, len(order))
    return Search(best[0], best[1], start, tuple(points), float(tolerance))
