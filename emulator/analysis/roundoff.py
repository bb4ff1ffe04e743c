"""A bound on how far a format's step lands from float64's, on the same port readings.

For every value ``x`` of one step, ``E_x`` bounds ``|x_format - x_float64|`` when both
formats read the same ports (open loop).  The bound is carried forward through the
straight-line program next to the proved intervals (:mod:`.static_ranges`), which
hold the float64 values:

- a constant starts with its own quantization error, an input with none;
- each operation adds what the operands' errors can do to its exact result, plus the
  format's own local error there (:class:`LocalErrors`: its rounding, a dropped
  partial product, a divisor used by its high word, ...) and float64's (one rounding,
  ``2^-52`` of the result's magnitude): for ``a · b``, ``|a| E_b + |b| E_a + E_a E_b``;
  for ``a / b``, ``(E_a + |a / b| E_b) / (|b|min - E_b)`` (``|b|min > E_b``, or no bound;
  ``|a / b|`` from the quotient's proved range); for Eq. 36's ``g φ / (|φ| + δ)``, whose
  divisor moves with φ, ``g E_φ / δ`` (the function's largest slope) plus what the format
  adds to numerator and divisor on its own φ, at most ``|ψ|``'s two bounds (so φ's error
  may exceed δ); sin and cos, 1 times the angle's error; truncation to an integer,
  ``floor(E) + 1`` units; a comparison whose operands lie within their errors of each
  other may come out otherwise, and a select on it may take the other value
  (``|b - c|`` more);
- a value that depends on the tick alone (the trajectory: the only input it reads is
  the sample count) is not propagated but measured: both formats run the step at
  every tick of the declared range, which enumerates its whole domain;
- a state's error is iterated over steps until it stops growing (else no bound).

The bound assumes that no value overflows its word: a format's range check (for the
fixed format, the proved ranges plus their errors within each word) says whether it
can.  The D/A codes' bound is the integer error at the outputs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.executor import machine

from .static_ranges import MAX_PIECES, InputBounds, entry_pass

__all__ = ["LocalErrors", "RoundoffBound", "roundoff_bound", "EPS64"]

#: float64's rounding of one result, as a share of its magnitude (twice the unit roundoff).
EPS64 = 2.0 ** -52
ROUNDS = 12          # steps a state's error is iterated over


@dataclass(frozen=True)
class LocalErrors:
    """A format's own error per operation of a program (absolute, in the value's units).

    Parameters
    ----------
    out : ndarray
        Per row: the error the row's own computation adds to its result (its rounding,
        partial products it drops, a table's accuracy).
    second : ndarray
        Per row: the same for a second result (SINCOS's cosine).
    operand_a, operand_b : ndarray
        Per row: error the row adds to an operand before it uses it (an operand
        floor-shifted to a common fraction, a long divisor taken by its high word, an
        angle's long taken by its high word and turned into a binary angle).
    const : ndarray
        Per real slot: a constant's quantization error (0 elsewhere).
    """
    out: np.ndarray
    second: np.ndarray
    operand_a: np.ndarray
    operand_b: np.ndarray
    const: np.ndarray


@dataclass(frozen=True)
class RoundoffBound:
    """Per real and integer slot the bound over the step (inf: none), and the outputs'."""
    real: np.ndarray
    ints: np.ndarray
    outputs: dict                 # output name -> bound on its code difference (int or inf)
    reason: tuple                 # per real slot, why it has no bound ("" where it has)
    measured: np.ndarray          # per real slot: True where measured over every tick

    @property
    def dac_codes(self) -> float:
        """The largest bound over the outputs (D/A codes)."""
        return max(self.outputs.values(), default=0)


def _mag(x):
    return np.maximum(np.abs(x[0]), np.abs(x[1]))


def _depends_on_tick_only(program):
    """Per real slot: True where its value depends on no input but the tick (and no state
    but the tick's own latch)."""
    tick = program.inputs.get("tick")
    free_r = np.ones(len(program.real_init), bool)
    free_i = np.ones(len(program.int_init), bool)
    for name, slot in program.inputs.items():
        free_i[slot] = slot == tick
    for s in range(len(program.real_init)):
        if program.real_kind[s] == "state":
            free_r[s] = False
    for s in range(len(program.int_init)):
        if program.int_kind[s] == "state":        # a count of earlier samples: not the tick's
            free_i[s] = False
    for k, (op, d, a, b, c) in enumerate(program.code[:, :5].tolist()):
        spec = O.SPECS[op]
        ok = True
        for field_kind, slot in zip(spec.operands, (a, b, c)):
            if field_kind == O.REAL:
                ok &= bool(free_r[slot])
            elif field_kind == O.INT:
                ok &= bool(free_i[slot])
        if spec.second == "c":
            free_r[c] = ok
        (free_i if spec.writes == O.INT else free_r)[d] = ok
    return free_r, free_i


def _measured(program, unit, tick_lo, tick_hi, pieces_lo, pieces_hi, slots):
    """Per piece and slot the largest |unit - float64| over the piece's ticks."""
    ms = [machine(program, u) for u in ("float64", unit)]
    ticks = np.arange(int(tick_lo), int(tick_hi) + 1)
    diff = np.zeros((len(ticks), len(slots)))
    for j, t in enumerate(ticks):
        vals = []
        for m in ms:
            for name, slot in program.inputs.items():
                m.iv[slot] = int(t) if name == "tick" else 0
            if j == 0:
                program.power_up(m.iv)
            m.step()
            vals.append(m.reals(slots))
        diff[j] = np.abs(vals[1] - vals[0])
    out = np.zeros((len(pieces_lo), len(slots)))
    for p, (a, b) in enumerate(zip(pieces_lo, pieces_hi)):
        out[p] = diff[int(a - tick_lo):int(b - tick_lo) + 1].max(axis=0)
    return out


class _Propagation:
    def __init__(self, program, local, ivals, measured, tick_only):
        self.p, self.L, self.iv = program, local, ivals
        P = ivals.pieces
        self.er = np.zeros((len(program.real_init), P))
        self.er[:] = np.asarray(local.const, float)[:, None]
        self.ei = np.zeros((len(program.int_init), P))
        self.seen_r = self.er.copy()
        self.seen_i = self.ei.copy()
        self.measured, self.tick_only = measured, tick_only
        self.reason = {}

    def _set_r(self, d, e, why=""):
        e = np.where(np.isnan(e), np.inf, e)
        if d in self.measured:
            e = self.measured[d]
        self.er[d] = e
        self.seen_r[d] = np.maximum(self.seen_r[d], e)
        if np.isinf(e).any() and d not in self.reason:
            self.reason[d] = why or "from an operand without a bound"

    def _set_i(self, d, e):
        self.ei[d] = e
        self.seen_i[d] = np.maximum(self.seen_i[d], e)

    def _switching(self, k, sw):
        """The error of Eq. 36's ``ψ = g φ / (|φ| + δ)`` (row ``k``) from φ's error ``E_φ``
        and the errors the format adds to the numerator (``e_n``) and to the divisor
        (``e_d``) on its own φ': ``g E_φ / δ`` (the slope of ``φ / (|φ| + δ)`` is at most
        ``1 / δ``) plus ``(e_n + g e_d) / (δ - e_d)``; at most, both quotients' magnitudes
        (``|ψ| <= g``).  The general quotient rule would need ``E_φ < δ``.  Returns the
        bound (inf where ``e_d >= δ``) and ``e_d``."""
        p, L, R = self.p, self.L, self.iv.real
        e_phi = self.er[sw.phi]
        m_phi = _mag(R(sw.phi)) + e_phi                   # |φ'|
        g = abs(sw.gain)
        e_n = L.operand_a[k] + 0.0 * e_phi
        if sw.product_row is not None:
            ka = sw.product_row
            phi_first = int(p.code[ka, 2]) == sw.phi
            lop_phi = L.operand_a[ka] if phi_first else L.operand_b[ka]
            e_g = self.er[sw.gain_slot] + (L.operand_b[ka] if phi_first else L.operand_a[ka])
            e_n = e_n + m_phi * e_g + g * lop_phi + e_g * lop_phi + L.out[ka] + EPS64 * g * m_phi
        km, kb = sw.abs_row, sw.sum_row
        e_d = (L.operand_a[km] + L.out[km] + self.er[sw.delta_slot] + L.operand_a[kb]
               + L.operand_b[kb] + L.out[kb] + EPS64 * (m_phi + sw.delta) + L.operand_b[k])
        room = sw.delta - e_d
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = g * e_phi / sw.delta + (e_n + g * e_d) / room
            largest = np.maximum(g, e_n / room)           # |ψ'| over every φ' >= 0
        own = L.out[k] + 3 * EPS64 * g                    # both quotients' roundings
        e = np.minimum(slope, g + largest) + own
        return np.where(room > 0, e, np.inf), e_d

    def step(self, k):
        p, L, iv = self.p, self.L, self.iv
        op, d, a, b, c = p.code[k, :5].tolist()
        R, N = iv.real, iv.int_
        here = f"op {k} ({O.NAMES[op]}, {p.where(p.code[k, 6])})"
        ea = (self.er[a] if O.SPECS[op].operands[0] == O.REAL else self.ei[a]) + L.operand_a[k]
        eb = (self.er[b] if O.SPECS[op].operands[1] == O.REAL else self.ei[b]) + L.operand_b[k]
        if O.is_runtime(op):
            out = L.out[k]
        sw = iv.switching(a, b) if op == O.DIV else None
        if op == O.DIV and sw is None:    # its result's range bounds |a / b|
            saved = [x[d].copy() for x in iv.r]
            iv.step(k)
            quotient = tuple(x.copy() for x in iv.real(d))
            iv.r[0][d], iv.r[1][d] = saved
        if op in (O.ADD, O.SUB):
            self._set_r(d, ea + eb + out + EPS64 * (_mag(R(a)) + _mag(R(b))))
        elif op == O.MUL:
            ma, mb = _mag(R(a)), _mag(R(b))
            self._set_r(d, ma * eb + mb * ea + ea * eb + out + EPS64 * ma * mb)
        elif sw is not None:
            e, e_d = self._switching(k, sw)
            why = ("" if np.isfinite(e).all() else
                   f"{here}: the divisor |φ| + δ is within its round-off ({np.max(e_d):.3g}) "
                   f"of 0, δ = {sw.delta:g}")
            self._set_r(d, e, why)
        elif op == O.DIV:
            blo, bhi = R(b)
            least = np.where(blo > 0, blo, np.where(bhi < 0, -bhi, 0.0))
            ok = least > eb
            mq = _mag(quotient)
            with np.errstate(divide="ignore", invalid="ignore"):
                e = (ea + mq * eb) / (least - eb) + out + EPS64 * mq
            why = "" if ok.all() else f"{here}: the divisor is within its round-off of 0"
            self._set_r(d, np.where(ok, e, np.inf), why)
        elif op in (O.NEG, O.ABS, O.RMOV):
            self._set_r(d, ea + (out if op != O.RMOV else 0.0))
        elif op == O.I2F:
            self._set_r(d, ea + out)
        elif op == O.F2I:
            self._set_i(d, np.floor(ea + EPS64 * _mag(R(a))) + 1)
        elif op == O.CMP:
            (alo, ahi), (blo, bhi) = R(a), R(b)
            slack = ea + eb + EPS64 * (_mag(R(a)) + _mag(R(b)))
            near = (alo - bhi <= slack) & (ahi - blo >= -slack)
            self._set_i(d, np.where(near, 2.0, 0.0))
        elif op == O.SINCOS:
            self._set_r(d, ea + out + EPS64)
            self._set_r(c, ea + L.second[k] + EPS64)
        elif op == O.RSEL:
            lo, hi = N(a)
            (blo, bhi), (clo, chi) = R(b), R(c)
            e = np.maximum(self.er[b], self.er[c])
            flips = (self.ei[a] > 0) & (lo <= 0) & (hi >= 0) & ~((lo == 0) & (hi == 0))
            jump = np.maximum(bhi - clo, chi - blo)
            e = np.where(flips, e + jump, e)
            only_b, only_c = (lo > 0) | (hi < 0), (lo == 0) & (hi == 0)
            e = np.where(only_b & ~flips, self.er[b], np.where(only_c & ~flips, self.er[c], e))
            self._set_r(d, e)
        elif op == O.RLOAD:
            lo_i, hi_i = (np.clip(x, 0, c - 1).astype(np.int64) for x in N(b))
            errs = np.asarray(L.const[a:a + c], float)
            e = np.array([errs[i:j + 1].max() for i, j in zip(lo_i, hi_i)])
            if (self.ei[b] > 0).any():      # another entry: as far as the table moves
                vals = np.asarray(p.real_init[a:a + c], float)
                e = e + np.where(self.ei[b] > 0, np.ptp(vals) + errs.max(), 0.0)
            self._set_r(d, e)
        elif op in (O.IADD, O.ISUB):
            self._set_i(d, self.ei[a] + self.ei[b])
        elif op == O.IDIFF:
            self._set_i(d, np.where((self.ei[a] > 0) | (self.ei[b] > 0), np.inf, 0.0))
        elif op in (O.IAND, O.IXOR):
            self._set_i(d, np.where((self.ei[a] > 0) | (self.ei[b] > 0), np.inf, 0.0))
        elif op == O.ICLAMP:
            self._set_i(d, np.maximum.reduce([self.ei[a], self.ei[b], self.ei[c]]))
        elif op == O.IMOV:
            self._set_i(d, self.ei[a])
        elif op in (O.ILT, O.IEQ0):
            lo, hi = N(a)
            decided = (hi < 0) | (lo > 0) if op == O.IEQ0 else (hi < 0) | (lo >= 0)
            self._set_i(d, np.where((self.ei[a] > 0) & ~decided, 1.0, 0.0))
        else:
            raise ValueError(f"{here}: no round-off rule for this opcode")
        iv.step(k)


def roundoff_bound(program, unit, local: LocalErrors, bounds: InputBounds,
                   max_pieces: int = MAX_PIECES) -> RoundoffBound:
    """The bound of ``unit``'s step against float64's over the declared inputs.

    Parameters
    ----------
    program : emulator.program.Program
    unit : NumberFormat
        The format (with its scaling) whose step is bounded; it runs the tick-only
        values at every tick.
    local : LocalErrors
        ``unit``'s own error per operation (``unit.local_errors(program)``).
    bounds : InputBounds
        The declared inputs (hostsim.input_bounds).
    max_pieces : int
        Pieces of the tick's range, as for the ranges.

    Returns
    -------
    RoundoffBound
    """
    free_r, _ = _depends_on_tick_only(program)
    free_r &= ~np.asarray(program.real_is_const, bool)
    tick_lo, tick_hi = bounds.inputs.get("tick", (0, 0))
    probe = entry_pass(program, bounds, max_pieces)
    plo = probe.int_(program.inputs["tick"])[0] if "tick" in program.inputs else np.zeros(1)
    phi = probe.int_(program.inputs["tick"])[1] if "tick" in program.inputs else np.zeros(1)
    slots = np.nonzero(free_r)[0]
    measured = {}
    if len(slots) and "tick" in program.inputs:
        per = _measured(program, unit, tick_lo, tick_hi, plo, phi, slots)
        measured = {int(s): per[:, j] for j, s in enumerate(slots)}
    states = [s for s in range(len(program.real_init)) if program.real_kind[s] == "state"]
    entry = {s: np.zeros(probe.pieces) for s in states}
    for _ in range(ROUNDS):
        run = _Propagation(program, local, entry_pass(program, bounds, max_pieces), measured,
                           free_r)
        for s, e in entry.items():
            run.er[s] = e
        for k in range(program.n_ops):
            run.step(k)
        grown = {s: np.full(probe.pieces, max(entry[s].max(), run.er[s].max())) for s in states}
        if all(np.array_equal(grown[s], entry[s]) for s in states):
            break
        entry = grown
    else:
        for s in states:
            run.reason.setdefault(s, "a state whose round-off grows with every step")
            run.seen_r[s] = np.inf
    real = run.seen_r.max(axis=1)
    ints = run.seen_i.max(axis=1)
    outputs = {}
    for name, slot in program.outputs.items():
        v = float(ints[slot])
        outputs[name] = int(v) if math.isfinite(v) else math.inf
    why = tuple("" if math.isfinite(real[s]) else run.reason.get(s, "unbounded")
                for s in range(len(real)))
    return RoundoffBound(real, ints, outputs, why, free_r)
