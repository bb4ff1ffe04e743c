"""A fixed-point scaling from proved ranges, and the round-off bound of any scaling.

:func:`static_analysis` proves each value's range over the declared inputs
(:func:`hostsim.input_bounds.input_bounds`, :func:`emulator.analysis.static_ranges.prove_ranges`);
:func:`proved_scaling` takes every proved value's fraction length from its proved
magnitude plus its round-off bound (what the format itself can add to the float64
value), iterated until the scaling stops changing, so that no proved value can
overflow its word and its code needs no saturation check; a value without a proof keeps
the logged magnitude and the margin (and its check).  :func:`dac_bound` is the
round-off bound of a scaled unit's step (:func:`emulator.analysis.roundoff.roundoff_bound`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smc68k.emulator.analysis.roundoff import RoundoffBound, roundoff_bound
from smc68k.emulator.analysis.static_ranges import InputBounds, ProvedRanges, prove_ranges

__all__ = ["StaticAnalysis", "static_analysis", "format_magnitudes", "proved_scaling", "dac_bound", "ROUNDS"]

#: Proposals from proved magnitude plus round-off before the scaling must have settled.
ROUNDS = 8


@dataclass(frozen=True)
class StaticAnalysis:
    """The declared input bounds of a program and the ranges proved from them."""
    bounds: InputBounds
    ranges: ProvedRanges

    @property
    def proved_share(self) -> float:
        """The share of the program's non-constant real values with a proved range."""
        p = self.ranges
        return float(p.proved().mean()) if len(p.real_lo) else 1.0


def static_analysis(program, bounds: InputBounds) -> StaticAnalysis:
    """Each real and integer value's proved range of ``program`` under ``bounds``."""
    return StaticAnalysis(bounds, prove_ranges(program, bounds))


def dac_bound(program, unit, bounds: InputBounds) -> RoundoffBound:
    """The round-off bound of scaled ``unit``'s step against float64's under ``bounds``
    (``unit.local_errors``: None for a format without an error model, and then None)."""
    local = unit.local_errors(program)
    return None if local is None else roundoff_bound(program, unit, local, bounds)


def format_magnitudes(analysis: StaticAnalysis, bound, logged_max_abs):
    """``(magnitudes, safe)``: each real value's largest magnitude in the format, and which
    are bounds (no margin, no saturation check, for ``unit.propose``).

    A proved value with a finite round-off bound (``bound``; None: not yet known) is at
    most its proved magnitude plus that bound, and is safe; a proved value without one
    keeps its proved magnitude and its check (it may still overflow); an unproved value
    takes ``logged_max_abs``.
    """
    proved = analysis.ranges.proved()
    base = np.where(proved, analysis.ranges.max_abs(), np.asarray(logged_max_abs, float))
    if bound is None:
        return base, proved
    safe = proved & np.isfinite(bound.real)
    return np.where(safe, base + bound.real, base), safe


def proved_scaling(program, unit, analysis: StaticAnalysis, logged_max_abs):
    """``(scaling, bound)``: ``unit``'s proposal from the proved magnitudes plus their
    round-off bound, and that scaling's :class:`RoundoffBound`.

    A proved value's magnitude in the format is at most its proved float64 magnitude
    plus its round-off bound; the proposal with those magnitudes (no margin, no
    saturation check) changes the fraction lengths and with them the bound, so the two
    are iterated until the scaling repeats (at most :data:`ROUNDS` times; then the last
    scaling is checked by the closed-loop run's overflow count, as any other).  Values
    without a proof take ``logged_max_abs`` with the unit's margin.
    """
    magnitude, safe = format_magnitudes(analysis, None, logged_max_abs)
    scaling = unit.propose(program, magnitude, proved=safe)
    bound = None
    for _ in range(ROUNDS):
        bound = dac_bound(program, unit.with_scaling(scaling), analysis.bounds)
        if bound is None:
            break
        grown, safe = format_magnitudes(analysis, bound, logged_max_abs)
        again = unit.propose(program, grown, proved=safe)
        if again == scaling:
            break
        scaling = again
    return scaling, bound
