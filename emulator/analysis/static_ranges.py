"""Static range analysis: a proved interval for every value of a traced program.

The program is straight-line (emulator.program), so one pass of interval arithmetic
(:mod:`.intervals`) over its rows, from declared bounds of what it reads
(:class:`InputBounds`), bounds every value of one step.  What the proof rests on:

- each input reads within its declared range (an encoder port: any reading of its
  width; the tick: the run's samples);
- the count a latched state keeps from home (the joint angle's counter) stays within
  the joint's travel plus a margin, and two readings one sample apart differ by at
  most the arm's speed limit times the period (the port's wrap-safe difference is
  clamped there): properties of the arm, not of the firmware, so declared;
- every other state is bounded by iterating the step from its power-up value until
  its interval stops growing; one that keeps growing is unbounded, with that reason.

Plain intervals lose the correlation of a value with itself (the dependency
problem).  Two remedies, instead of affine arithmetic: the tick's range is cut into
pieces (one per sample where there are at most ``max_pieces`` samples), so the
trajectory's polynomials and the choice of their segment are evaluated at each
sample; and Eq. 36's ``β̂ φ / (|φ| + δ)`` is recognised and bounded as the
increasing function of φ it is (:func:`.intervals.quotient_by_magnitude_plus`).
A value has no proved interval only with a reason: a division whose divisor's range
holds 0, a state that grows each step, or an operand that has none.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.errors import require

from . import intervals as I

__all__ = ["InputBounds", "ProvedRanges", "IntervalPass", "Switching", "entry_pass", "prove_ranges", "STATE_ITERATIONS", "MAX_PIECES"]

INT32 = (-(2.0 ** 31), 2.0 ** 31 - 1)
#: Passes of the step over the state intervals before a growing state counts as unbounded.
STATE_ITERATIONS = 12
#: Pieces of the tick's range, at most.
MAX_PIECES = 4096


@dataclass(frozen=True)
class InputBounds:
    """What a proof of the program's ranges assumes about its inputs.

    Parameters
    ----------
    inputs : dict
        ``{input name: (lo, hi)}``: the integer each input reads (a 16-bit port
        ``0 .. 65535``, the tick ``0 .. samples``).  An input not named reads any
        int32.
    counters : dict
        ``{input name: (lo, hi)}``: the count a state latched from that input
        (sign-extended: counted from home) keeps, in counts; numbers, or arrays with one
        entry per tick from the tick's lowest (a tracking envelope about the trajectory).
    steps : dict
        ``{input name: n}``: the largest |difference| of two readings one sample
        apart, in counts (the port's wrap-safe difference of that input); or
        ``{input name: (lo, hi)}`` with arrays of one entry per tick (a speed envelope
        about the trajectory's).
    notes : tuple of str
        What the bounds stand for, in words (the report prints them).
    """
    inputs: dict
    counters: dict = field(default_factory=dict)
    steps: dict = field(default_factory=dict)
    notes: tuple = ()

    def __post_init__(self):
        for name, (lo, hi) in {**self.inputs, **self.counters}.items():
            lo, hi = np.asarray(lo, float), np.asarray(hi, float)
            require(bool(np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))
                         and np.all(lo <= hi)), f"bounds of {name}", "finite lo <= hi",
                    (np.min(lo), np.max(hi)))
        for name, n in self.steps.items():
            if np.ndim(n) == 0:
                require(n >= 0, f"step bound of {name}", "counts >= 0", n)


@dataclass(frozen=True)
class ProvedRanges:
    """Per real and integer slot the proved ``(lo, hi)`` over one step (``±inf``: none).

    ``reason[s]`` says why real slot ``s`` has no proved interval ("" where it has one).
    """
    real_lo: np.ndarray
    real_hi: np.ndarray
    int_lo: np.ndarray
    int_hi: np.ndarray
    reason: tuple
    bounds: InputBounds
    pieces: int

    def proved(self) -> np.ndarray:
        """Which real slots have a finite proved interval."""
        return np.isfinite(self.real_lo) & np.isfinite(self.real_hi)

    def max_abs(self) -> np.ndarray:
        """Each real slot's proved largest magnitude (inf where unproved)."""
        return np.maximum(np.abs(self.real_lo), np.abs(self.real_hi))

    def holds(self, lo, hi) -> np.ndarray:
        """Which real slots have ``[lo, hi]`` (e.g. a logged range) inside their proved one."""
        return (self.real_lo <= np.asarray(lo)) & (np.asarray(hi) <= self.real_hi)


def _pieces(lo, hi, max_pieces):
    """The integer range ``lo .. hi`` cut into at most ``max_pieces`` contiguous pieces."""
    n = int(hi - lo) + 1
    if n <= max_pieces:
        v = np.arange(lo, hi + 1, dtype=float)
        return v, v.copy()
    edges = np.floor(np.linspace(lo, hi + 1, max_pieces + 1))
    return edges[:-1], edges[1:] - 1


class Switching(NamedTuple):
    """An Eq. 36 quotient ``g φ / (|φ| + δ)`` found in the program.

    ``gain`` (g, 1 without a product), ``phi`` (φ's real slot), ``delta`` (δ); the slots of
    the constants g (None without a product) and δ; the rows of the product g·φ (None),
    of |φ| and of |φ| + δ.
    """
    gain: float
    phi: int
    delta: float
    gain_slot: int | None
    delta_slot: int
    product_row: int | None
    abs_row: int
    sum_row: int


class IntervalPass:
    """One pass of interval arithmetic over the program, for every piece at once."""

    def __init__(self, program, real, ints, reason, counters=None, steps=None):
        self.p, self.r, self.i, self.reason = program, real, ints, reason
        # the count stored into a declared counter is within its bound (the arm's travel
        # or envelope): {slot stored: (lo, hi) per piece}
        self.counted = {}
        for op, d, a in program.code[:, :3].tolist():
            if op == O.IMOV and counters and d in counters:
                self.counted[a] = counters[d]
        self.defined = {}            # real slot -> the row that last wrote it
        self.seen_r = [np.array(x, copy=True) for x in real]
        self.seen_i = [np.array(x, copy=True) for x in ints]
        self.steps = steps or {}         # {input slot: (lo, hi) per piece}
        self.pieces = real[0].shape[1] if real[0].ndim == 2 else ints[0].shape[1]

    def _why(self, k, *slots):
        for s in slots:
            if self.reason.get(s):
                return self.reason[s]
        return ""

    def _write_real(self, d, lo, hi, k, why=""):
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        bad = ~(np.isfinite(lo) & np.isfinite(hi))
        if bad.any():
            self.reason[d] = why or f"from an unbounded operand ({self.p.where(self.p.code[k, 6])})"
        else:
            self.reason.pop(d, None)
        self.r[0][d], self.r[1][d] = lo, hi
        self.seen_r[0][d] = np.fmin(self.seen_r[0][d], lo)
        self.seen_r[1][d] = np.fmax(self.seen_r[1][d], hi)
        self.defined[d] = k

    def _write_int(self, d, lo, hi):
        lo = np.clip(np.asarray(lo, float), *INT32)
        hi = np.clip(np.asarray(hi, float), *INT32)
        if d in self.counted:
            clo, chi = self.counted[d]
            lo, hi = np.maximum(lo, clo), np.minimum(hi, chi)
            empty = lo > hi                 # no arm does this: any interval holds
            lo, hi = np.where(empty, clo, lo), np.where(empty, chi, hi)
        self.i[0][d], self.i[1][d] = lo, hi
        self.seen_i[0][d] = np.fmin(self.seen_i[0][d], lo)
        self.seen_i[1][d] = np.fmax(self.seen_i[1][d], hi)

    def real(self, s):
        """Real slot ``s``'s interval now, ``(lo, hi)`` per piece."""
        return self.r[0][s], self.r[1][s]

    def int_(self, s):
        """Integer slot ``s``'s interval now."""
        return self.i[0][s], self.i[1][s]

    R, N = real, int_

    def switching(self, a, b):
        """The Eq. 36 quotient ``a / b = [g ·] φ / (|φ| + δ)`` (g and δ > 0 constants), as a
        :class:`Switching`, or None for any other quotient."""
        p, const = self.p, self.p.real_is_const
        kb = self.defined.get(b)
        if kb is None or p.code[kb, 0] != O.ADD:
            return None
        x, y = int(p.code[kb, 2]), int(p.code[kb, 3])
        for m, d in ((x, y), (y, x)):
            km = self.defined.get(m)
            if (const[d] and p.real_init[d] > 0 and km is not None and p.code[km, 0] == O.ABS):
                phi = int(p.code[km, 2])
                if a == phi:
                    return Switching(1.0, phi, float(p.real_init[d]), None, d, None, km, kb)
                ka = self.defined.get(a)
                if ka is not None and p.code[ka, 0] == O.MUL:
                    u, v = int(p.code[ka, 2]), int(p.code[ka, 3])
                    for g, f in ((u, v), (v, u)):
                        if f == phi and const[g]:
                            return Switching(float(p.real_init[g]), phi, float(p.real_init[d]),
                                             g, d, ka, km, kb)
        return None

    def run(self):
        """Every row, in order."""
        for k in range(self.p.n_ops):
            self.step(k)

    def step(self, k):
        """Row ``k``: its result's interval from its operands' (``real``/``int_`` read them)."""
        p = self.p
        op, d, a, b, c = p.code[k, :5].tolist()
        here = f"op {k} ({O.NAMES[op]}, {p.where(p.code[k, 6])})"
        if op in (O.ADD, O.SUB, O.MUL):
            f = {O.ADD: I.add, O.SUB: I.sub, O.MUL: I.mul}[op]
            self._write_real(d, *f(self.R(a), self.R(b)), k, self._why(k, a, b))
        elif op == O.DIV:
            pattern = self.switching(a, b)
            if pattern is not None:
                gain, phi, delta = pattern.gain, pattern.phi, pattern.delta
                q = I.quotient_by_magnitude_plus(self.R(phi), delta)
                self._write_real(d, *I.mul((np.full_like(q[0], gain),) * 2, q), k,
                                 self._why(k, phi))
                return
            out, straddles = I.div(self.R(a), self.R(b))
            why = self._why(k, a, b)
            if straddles.any() and not why:
                lo, hi = np.min(self.R(b)[0]), np.max(self.R(b)[1])
                why = f"{here}: the divisor's range [{lo:.4g}, {hi:.4g}] holds 0"
            self._write_real(d, *out, k, why)
        elif op == O.NEG:
            self._write_real(d, *I.neg(self.R(a)), k, self._why(k, a))
        elif op == O.ABS:
            self._write_real(d, *I.abs_(self.R(a)), k, self._why(k, a))
        elif op == O.CMP:
            (alo, ahi), (blo, bhi) = self.R(a), self.R(b)
            lo = np.where(alo > bhi, 1.0, np.where(alo >= bhi, 0.0, -1.0))
            hi = np.where(ahi < blo, -1.0, np.where(ahi <= blo, 0.0, 1.0))
            self._write_int(d, lo, hi)
        elif op == O.I2F:
            self._write_real(d, *self.N(a), k)
        elif op == O.F2I:
            lo, hi = self.R(a)
            self._write_int(d, np.trunc(np.nan_to_num(lo, nan=INT32[0], neginf=INT32[0])),
                            np.trunc(np.nan_to_num(hi, nan=INT32[1], posinf=INT32[1])))
        elif op == O.SINCOS:
            s, co = I.sin_cos(self.R(a))
            self._write_real(d, *s, k)           # within ±1 whatever the angle
            self._write_real(c, *co, k)
        elif op in (O.IADD, O.ISUB):
            (alo, ahi), (blo, bhi) = self.N(a), self.N(b)
            lo, hi = (alo + blo, ahi + bhi) if op == O.IADD else (alo - bhi, ahi - blo)
            wraps = (lo < INT32[0]) | (hi > INT32[1])
            self._write_int(d, np.where(wraps, INT32[0], lo), np.where(wraps, INT32[1], hi))
        elif op == O.IDIFF:
            half = 2.0 ** (c - 1)
            (alo, ahi), (blo, bhi) = self.N(a), self.N(b)
            lo, hi = alo - bhi, ahi - blo
            wraps = (lo < -half) | (hi > half - 1)
            lo, hi = np.where(wraps, -half, lo), np.where(wraps, half - 1, hi)
            if a in self.steps:          # the arm moves at most so far in a sample
                slo, shi = self.steps[a]
                lo, hi = np.maximum(lo, slo), np.minimum(hi, shi)
                lo, hi = np.where(lo > hi, slo, lo), np.where(lo > hi, shi, hi)
            self._write_int(d, lo, hi)
        elif op in (O.IAND, O.IXOR):
            (alo, ahi), (blo, bhi) = self.N(a), self.N(b)
            both = (alo >= 0) & (blo >= 0)
            top = np.maximum(ahi, bhi)
            bits = np.ceil(np.log2(np.maximum(top, 0) + 1))
            hi = np.minimum(ahi, bhi) if op == O.IAND else 2.0 ** bits - 1
            self._write_int(d, np.where(both, 0.0, INT32[0]), np.where(both, hi, INT32[1]))
        elif op == O.ICLAMP:
            (alo, ahi), (blo, bhi), (clo, chi) = self.N(a), self.N(b), self.N(c)
            self._write_int(d, np.minimum(np.maximum(alo, blo), clo),
                            np.minimum(np.maximum(ahi, bhi), chi))
        elif op == O.IMOV:
            self._write_int(d, *self.N(a))
        elif op == O.RMOV:
            self._write_real(d, *self.R(a), k, self._why(k, a))
        elif op == O.RSEL:
            lo, hi = self.N(a)
            (blo, bhi), (clo, chi) = self.R(b), self.R(c)
            only_b, only_c = (lo > 0) | (hi < 0), (lo == 0) & (hi == 0)
            out = (np.where(only_b, blo, np.where(only_c, clo, np.minimum(blo, clo))),
                   np.where(only_b, bhi, np.where(only_c, chi, np.maximum(bhi, chi))))
            self._write_real(d, *out, k, self._why(k, b, c))
        elif op in (O.ILT, O.IEQ0):
            lo, hi = self.N(a)
            if op == O.ILT:
                yes, no = hi < 0, lo >= 0
            else:
                yes, no = (lo == 0) & (hi == 0), (lo > 0) | (hi < 0)
            self._write_int(d, np.where(yes, 1.0, 0.0), np.where(no, 0.0, 1.0))
        elif op == O.RLOAD:
            self._write_real(d, *self._table(a, b, c), k)
        else:
            raise ValueError(f"{here}: no interval rule for this opcode")

    def _table(self, base, index, n):
        values = np.asarray(self.p.real_init[base:base + n], float)
        lo_i, hi_i = (np.clip(x, 0, n - 1).astype(np.int64) for x in self.N(index))
        lo = np.array([values[i:j + 1].min() for i, j in zip(lo_i, hi_i)])
        hi = np.array([values[i:j + 1].max() for i, j in zip(lo_i, hi_i)])
        return lo, hi


def _per_piece(x, pieces_lo, pieces_hi, first, pick):
    """A bound given once (a number) or per tick (an array from tick ``first``), per piece."""
    x = np.asarray(x, float)
    if x.ndim == 0:
        return np.full(len(pieces_lo), float(x))
    return np.array([pick(x[int(a - first):int(b - first) + 1])
                     for a, b in zip(pieces_lo, pieces_hi)])


def _entry(program, bounds, pieces_lo, pieces_hi, tick_slot):
    """The interval of every slot at the start of a step (before the fixpoint), and the
    counters the bounds declare: ``{state slot: (lo, hi) per piece}``."""
    P = len(pieces_lo)
    nr, ni = len(program.real_init), len(program.int_init)
    r = [np.full((nr, P), np.nan), np.full((nr, P), np.nan)]
    for s in range(nr):
        if program.real_is_const[s] or program.real_kind[s] == "state":
            r[0][s] = r[1][s] = float(program.real_init[s])
    i = [np.full((ni, P), INT32[0]), np.full((ni, P), INT32[1])]
    for s in range(ni):
        if program.int_kind[s] in ("const", "state"):
            i[0][s] = i[1][s] = float(program.int_init[s])
    for name, slot in program.inputs.items():
        if slot == tick_slot:
            i[0][slot], i[1][slot] = pieces_lo, pieces_hi
        elif name in bounds.inputs:
            i[0][slot], i[1][slot] = bounds.inputs[name]
    assumed = {}
    for dst, (src, bits) in program.latches.items():
        name = next(n for n, s in program.inputs.items() if s == src)
        if bits and name in bounds.counters:
            lo, hi = (_per_piece(x, pieces_lo, pieces_hi, pieces_lo[0], pick)
                      for x, pick in zip(bounds.counters[name], (np.min, np.max)))
            assumed[dst] = (lo, hi)
            # on entry the count of the sample before: the bound of this piece or the last
            i[0][dst] = np.minimum(lo, np.concatenate([lo[:1], lo[:-1]]))
            i[1][dst] = np.maximum(hi, np.concatenate([hi[:1], hi[:-1]]))
        else:                               # a copy of the reading (sign-extended)
            lo, hi = i[0][src].min(), i[1][src].max()
            if bits:
                lo, hi = max(lo, -2.0 ** (bits - 1)), min(hi, 2.0 ** (bits - 1) - 1)
                lo, hi = (lo, hi) if lo <= hi else (-2.0 ** (bits - 1), 2.0 ** (bits - 1) - 1)
            i[0][dst], i[1][dst] = lo, hi
    steps = {}
    for name, n in bounds.steps.items():
        if name in program.inputs:
            lo, hi = (-n, n) if np.ndim(n) == 0 else n
            steps[program.inputs[name]] = tuple(
                _per_piece(x, pieces_lo, pieces_hi, pieces_lo[0], pick)
                for x, pick in zip((lo, hi), (np.min, np.max)))
    return r, i, assumed, steps


def entry_pass(program, bounds: InputBounds, max_pieces: int = MAX_PIECES) -> IntervalPass:
    """An :class:`IntervalPass` set at the start of a step, its states at their fixpoint.

    A state's entry interval is the hull of its power-up value and every value a step
    stores into it (any piece may follow any other), iterated until it stops growing;
    after :data:`STATE_ITERATIONS` passes a growing state is unbounded, with that reason.
    """
    tick = program.inputs.get("tick")
    lo, hi = bounds.inputs.get("tick", (0, 0)) if tick is not None else (0, 0)
    plo, phi = _pieces(lo, hi, max_pieces)
    r, i, assumed, steps = _entry(program, bounds, plo, phi, tick)
    states = ([(True, s) for s in range(len(program.real_init))
               if program.real_kind[s] == "state"]
              + [(False, s) for s in range(len(program.int_init))
                 if program.int_kind[s] == "state" and s not in assumed])
    reason = {}
    for it in range(STATE_ITERATIONS):
        run = IntervalPass(program, [x.copy() for x in r], [x.copy() for x in i],
                           dict(reason), assumed, steps)
        run.run()
        changed = False
        for is_real, s in states:
            cur, now = (r, run.r) if is_real else (i, run.i)
            lo_s = min(np.nanmin(cur[0][s]), np.nanmin(now[0][s]))
            hi_s = max(np.nanmax(cur[1][s]), np.nanmax(now[1][s]))
            if lo_s < np.nanmin(cur[0][s]) or hi_s > np.nanmax(cur[1][s]):
                changed = True
                if it == STATE_ITERATIONS - 1:
                    lo_s, hi_s = (-np.inf, np.inf) if is_real else INT32
                    if is_real:
                        reason[s] = ("a state whose interval grows with every step (interval "
                                     "arithmetic cannot bound it)")
            cur[0][s], cur[1][s] = lo_s, hi_s
        if not changed:
            break
    return IntervalPass(program, r, i, reason, assumed, steps)


def prove_ranges(program, bounds: InputBounds, max_pieces: int = MAX_PIECES) -> ProvedRanges:
    """Every slot's proved interval over one step of ``program`` under ``bounds``.

    Parameters
    ----------
    program : emulator.program.Program
    bounds : InputBounds
        The declared bounds (hostsim.input_bounds makes them for a configuration).
    max_pieces : int
        The tick's range is cut into at most this many pieces.

    Returns
    -------
    ProvedRanges
    """
    final = entry_pass(program, bounds, max_pieces)
    final.run()
    rlo, rhi = np.nanmin(final.seen_r[0], axis=1), np.nanmax(final.seen_r[1], axis=1)
    never = np.isnan(rlo)
    rlo[never] = rhi[never] = np.asarray(program.real_init, float)[never]
    ilo, ihi = np.nanmin(final.seen_i[0], axis=1), np.nanmax(final.seen_i[1], axis=1)
    why = tuple("" if (np.isfinite(rlo[s]) and np.isfinite(rhi[s]))
                else final.reason.get(s, "unbounded") for s in range(len(rlo)))
    return ProvedRanges(rlo, rhi, ilo, ihi, why, bounds, final.pieces)
