"""The fixed-point format as a unit: a Q format per program value, overflows counted per value.

Every real slot has its own word length (16 or 32 bits) and fraction length, and
may have its own rounding and overflow action (a :class:`~.scaling.Scaling`); the
unit's ``word_bits``/``rounding``/``overflow``, when given, override them for every
slot.  A word is the signed integer value of the 68000 word, standing for
``word · 2^-frac``.

Two codes compute it (``code``): ``native`` (the default) is what a 68000
programmer writes for each value's word length and modes (:mod:`.native`: word
variables, ``MULS.W``, shifts; the kernels of :mod:`.native_ops` compute exactly
what that code computes), ``exact`` the exact rational result rounded once per
mode (:mod:`.code`'s 64-bit sign-magnitude statements, priced as they run).

Where the scaling comes from, in order: the unit's own (``scaling=`` a
Scaling or a file written by ``smc68k scale``); else the ranges the program
carries (``Program.real_range``, from a float64 run with range logging),
proposed with the unit's word length and margin; else a ConfigError telling
the user to run ``smc68k scale``.

Exception events: **overflow** where a result did not fit its word (saturated
or wrapped per the overflow action; F2I beyond int32), **divzero** for a / 0
(the extreme of a's sign, specialize item 3).  The executor counts them per
operation, so per program value (the operation writing it).

``value(w)`` gives the word's integer value (a range log in lsbs: the scale
is per slot and the kernel does not know the slot).
"""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.program import C_LINE, C_OP
from smc68k.emulator.costs import profiles
from smc68k.emulator.errors import ConfigError, require
from smc68k.emulator.formats.unit import DIVZERO, OVERFLOW, Calibration, NumberFormat

from . import code, costs, forms, kernels, native, native_costs, roundoff
from .addsub import cmp as cmp_k, sum_terms
from .code import DIV_SHIFT_MAX
from .divide import div as div_k, quotient_terms
from .multiply import product_terms
from .rounding import fit, round_fit, round_q
from .scaling import Scaling, propose
from .specialize import (FRAC_MAX_WORDS, FRAC_MIN_WORDS, INT32_BITS, OVERFLOW as OVERFLOW_CODES,
                         ROUNDING, SATURATE, ZERO)
from .native_ops import IS_SUM, mul16_op, native_op, sum_op
from .trig import SineTable, interpolate, phase_of, QUARTER, M32

__all__ = ["FixedFormat", "UNIT", "real_op", "native_real_op", "value", "COLUMNS", "CODES",
           "OPTIONS"]

from .layout import (CA, CB, CODES, COLUMNS, COST, EXACT, FA, FB, FC, FO, MODE, NATIVE,  # noqa: F401
                     NOT_CONST, N_COLS, NP, OPC, OVF, P_INDEX, P_QUARTER, P_TF, RND, SAT,
                     SINE, SLOT_F, SLOT_OVF, SLOT_RND, SLOT_W, WA, WB, WC, WO)

PREPARED_KEPT = 8        # programs whose prepared tables a unit keeps
# 2^-f for every fraction length a word may have (specialize item 5): decoding multiplies
_FRAC_LO, _FRAC_HI = FRAC_MIN_WORDS * 32, FRAC_MAX_WORDS * 32
_SCALE = np.ldexp(1.0, -np.arange(_FRAC_LO, _FRAC_HI + 1))
_MEASURED = "smc68k.emulator.calibration.fixed"     # above the formats: named, not imported
# the unit's setting -> the command-line option that sets it (FixedFormat.add_options)
OPTIONS = {"word_bits": "--word-bits", "margin_bits": "--margin-bits", "rounding": "--rounding",
           "overflow": "--overflow", "scaling": "--scaling", "code": "--fixed-code"}


@njit(cache=True, inline="always")
def _path(neg, q, huge, wo):
    """The fit's branch the statement takes on the rounded magnitude ``q`` (emulator.formats.fixed.code)."""
    if huge or q >> 32 != 0:
        return costs.OVF_HI
    if q > (1 << (wo - 1)) - 1 + (1 if neg else 0):
        return costs.OVF_LO
    return costs.FITS


@njit(cache=True, inline="always")
def _native(table, k, x, y, n):
    """The native statement of operation ``k`` (:mod:`.native_ops`) and its clocks.

    The commonest kinds, 16 x 16 products and sums, inlined here; the others by a call
    (:func:`.native_ops.native_op`, every kind; inlining them all would make the
    executor slow to compile, and their calls are few)."""
    kind = table[k, NP + native.P_KIND]
    integer, second, ones, changes, divu_clocks, zero = 0, 0, 0, 0, 0, False
    if kind == native.K_MUL16:
        word, cond, over, changes = mul16_op(table, k, NP, x, y)
    elif IS_SUM >> kind & 1:
        word, cond, over = sum_op(table, k, NP, kind, x, y)
    else:
        word, integer, second, cond, ones, changes, divu_clocks, over, zero = native_op(
            table, k, NP, x, y, n, SINE, 14 - table[0, P_INDEX])
    c = (table[k, COST + cond] + table[k, COST + native_costs.PER_ONE] * ones
         + table[k, COST + native_costs.PER_CHANGE] * changes + divu_clocks)
    flags = DIVZERO if zero else (OVERFLOW if over else 0)
    return np.int64(word), np.int64(integer), np.int64(second), np.int64(c), np.int64(flags)


@njit(cache=True, inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation on the words of operation ``k``'s formats (row ``k`` of ``table``)."""
    if table[k, MODE] == NATIVE:
        return _native(table, k, x, y, n)
    return _exact(table, k, op, x, y, n)


@njit(cache=True, inline="always")
def native_real_op(table, k, op, x, y, n):
    """:func:`real_op` of a table whose every row is native: a native unit's executor
    (the loop then holds no exact statement)."""
    return _native(table, k, x, y, n)


@njit(cache=True, inline="always")
def _exact(table, k, op, x, y, n):
    """The exact statement of operation ``k`` and its clocks."""
    fa, fb, fo = table[k, FA], table[k, FB], table[k, FO]
    wo, rnd, ovf = table[k, WO], table[k, RND], table[k, OVF]
    z = np.int64(0)
    word, integer, second, flags = z, z, z, z
    n_b, n_q, n_u = z, z, z
    b_zero, q_big = False, False
    path = costs.FITS
    if op == O.CMP:
        integer = np.int64(cmp_k(x, fa, y, fb))
    elif op == O.SINCOS:
        p = phase_of(x, fa)
        ib, quarter, tf = table[0, P_INDEX], table[0, P_QUARTER], table[0, P_TF]
        sine = table[:, SINE]
        neg, num, ub, u = interpolate(p, sine, ib, quarter)
        word = round_fit(neg, num, fo - tf - ub, False, False, wo, 1, rnd, ovf)[0]
        neg, num, ub, u2 = interpolate((p + QUARTER) & M32, sine, ib, quarter)
        second = round_fit(neg, num, table[k, FC] - tf - ub, False, False, wo, 1, rnd, ovf)[0]
        n_u = costs.ones(u) + costs.ones(u2)
    elif op == O.DIV and y == 0:                     # specialize item 3; the code's |a| · 2^32
        b_zero = True
        word, _ = div_k(x, fa, y, fb, wo, fo, 1, rnd, ovf)
        flags = np.int64(DIVZERO)
        path = costs.OVF_HI if x != 0 else costs.FITS
    else:
        big, st = False, False
        if op == O.ADD or op == O.SUB:
            neg, mag, e, st, big = sum_terms(x, fo - fa, y if op == O.ADD else -y, fo - fb)
        elif op == O.MUL:
            neg, mag, e, st, big = product_terms(x, y, fo - fa - fb)
            n_b = costs.ones(abs(y))
        elif op == O.DIV:
            kq = fo - fa + fb
            neg, mag, e, st, big = quotient_terms(x, y, kq)
            kq = min(max(kq, 0), DIV_SHIFT_MAX) + 2
            q2 = (abs(x) << kq) // abs(y)            # the statement's quotient, 2 bits below
            q_big = q2 >> 34 != 0
            n_q = 0 if q_big else costs.ones(q2)
        elif op == O.NEG:
            neg, mag, e = x > 0, abs(x), fo - fa
        elif op == O.ABS:
            neg, mag, e = False, abs(x), fo - fa
        elif op == O.I2F:
            neg, mag, e = n < 0, abs(n), fo
        else:                                        # F2I: toward zero, saturated to int32
            neg, mag, e = x < 0, abs(x), -fa
            wo, rnd, ovf = np.int64(INT32_BITS), np.int64(ZERO), np.int64(SATURATE)
        q, huge = round_q(neg, mag, e, st, big, rnd)
        w, over = fit(neg, q, huge, wo, 1, ovf)
        path = _path(neg, q, huge, wo)
        if op == O.F2I:
            integer = w
        else:
            word = w
        if over:
            flags = np.int64(OVERFLOW)
    c = costs.cycles(table, k, COST, path, b_zero, q_big, n_b, n_q, n_u)
    return np.int64(word), np.int64(integer), np.int64(second), np.int64(c), flags


@njit(cache=True)
def value(w):
    return float(w)


def _forms_bus(profile) -> dict:
    """Each instruction form's bus cycles (:func:`.forms.measure_bus`: any profile's)."""
    return forms.measure_bus()


@functools.lru_cache(maxsize=4096)
def _native_shape(shape: tuple, index_bits: int):
    """:func:`.native.shape` of ``(op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb)``."""
    op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb = shape
    return native.shape(op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, sat, index_bits, ca, cb)


class FixedFormat(NumberFormat):
    """Two's-complement words with a word length and fraction length per program value.

    Parameters
    ----------
    word_bits : int, optional
        16 or 32 for every value; default: per value, as the scaling says (a proposal:
        16 bits unless the value needs 32, :func:`.scaling.propose`).
    margin_bits : int
        Safety margin of a proposed scaling: integer bits beyond the largest magnitude seen.
    rounding : str, optional
        ``floor``, ``zero``, ``nearest`` or ``even`` for every value (default: the
        scaling's per value, else ``nearest``); what each is in the code: :mod:`.native`.
    overflow : str, optional
        ``saturate`` or ``wrap`` for every value (default: the scaling's, else saturate).
    scaling : Scaling or path, optional
        The word and fraction lengths; default: proposed from the program's ranges.
    sine : SineTable, optional
        The ROM sine table (default: 256 intervals over a quarter wave, 16-bit entries).
    code : str
        ``native`` (default): the statements a 68000 programmer writes; ``exact``: the
        exact rational result rounded once, by 64-bit sign-magnitude statements.
    """
    name = "fixed"
    bus_model = ("wait states: each instruction form's bus cycles measured (exact, as its "
                 "clocks)")
    exceptions = ("overflow", "divzero")
    capabilities = frozenset({"sincos"})
    real_op = real_op
    value = value

    def __init__(self, word_bits: int | None = None, margin_bits: int = 2,
                 rounding: str | None = None, overflow: str | None = None, scaling=None,
                 sine: SineTable | None = None, code: str = "native"):
        require(word_bits in (None, 16, 32), "word_bits", "16, 32 or None (per value)",
                word_bits)
        top = (word_bits or 32) - 2
        require(isinstance(margin_bits, int) and not isinstance(margin_bits, bool)
                and 0 <= margin_bits <= top, "margin_bits", f"an integer 0 .. {top}",
                margin_bits)
        require(rounding is None or rounding in ROUNDING, "rounding",
                "one of " + ", ".join(ROUNDING), rounding)
        require(overflow is None or overflow in OVERFLOW_CODES, "overflow",
                "one of " + ", ".join(OVERFLOW_CODES), overflow)
        require(code in CODES, "code", "one of " + ", ".join(CODES), code)
        if isinstance(scaling, (str, Path)):
            scaling = Scaling.load(scaling)
        require(scaling is None or isinstance(scaling, Scaling), "scaling",
                "a Scaling or the path of a file written by smc68k scale", type(scaling).__name__)
        if scaling is not None and word_bits is not None and scaling.word_bits != word_bits:
            raise ConfigError("word_bits", f"the scaling's word length "
                                           f"({scaling.word_bits or 'per value'})", word_bits)
        self.word_bits, self.margin_bits = word_bits, margin_bits
        self.rounding, self.overflow, self.code = rounding, overflow, code
        self.scaling = scaling
        if code == "native":         # its tables' rows are all native (fill_row)
            self.real_op = native_real_op
        self.sine = sine if sine is not None else SineTable()
        self._prepared = {}          # id(program) -> (program, its table)
        words = f"{word_bits}-bit words" if word_bits else "16- or 32-bit words per value"
        self.description = (f"fixed point, {words} with a fraction length per value "
                            f"({rounding or 'nearest'}, {overflow or 'saturate'}; {code} code; "
                            f"sine table {self.sine.rom_bytes} ROM bytes)")

    @property
    def label(self) -> str:
        """How a table names this configuration: its word length and any modes set."""
        parts = [f"fixed point {self.word_bits}-bit" if self.word_bits else "fixed point mixed"]
        parts += [m for m in (self.rounding, self.overflow) if m]
        if self.code != "native":
            parts.append(f"{self.code} code")
        return " ".join(parts)

    def variants(self) -> dict:
        """``fixed16`` and ``fixed32``: this unit with 16- or 32-bit words throughout."""
        if self.word_bits is not None:
            return {}
        if not hasattr(self, "_variants"):
            self._variants = {f"fixed{w}": FixedFormat(w, self.margin_bits, self.rounding,
                                                       self.overflow, None, self.sine, self.code)
                              for w in (16, 32)}
        return self._variants

    @property
    def jit_key(self) -> str:
        """The executor's cache name: a native unit's and an exact one's kernels differ
        (:func:`native_real_op`, :func:`real_op`) in the same module."""
        key = super().jit_key
        return key if self.code == "native" else f"{key}-{self.code}"

    # -- the command-line options -------------------------------------------------
    def add_options(self, parser) -> None:
        """The fixed-point options (:data:`OPTIONS`: word length, margin, rounding,
        overflow, scaling file, code), in a group of their own."""
        g = parser.add_argument_group(f"fixed point (--arith {self.name})")
        g.add_argument("--word-bits", type=int, default=None, choices=(16, 32),
                       help="word length of every value (default: per value, 16 bits unless "
                            "the value needs 32)")
        g.add_argument("--margin-bits", type=int, default=2,
                       help="integer bits beyond the largest magnitude logged (default 2)")
        g.add_argument("--rounding", default=None, choices=tuple(ROUNDING),
                       help="rounding of every value (default: the scaling's, else nearest)")
        g.add_argument("--overflow", default=None, choices=tuple(OVERFLOW_CODES),
                       help="overflow action of every value (default: the scaling's, else "
                            "saturate)")
        g.add_argument("--scaling", metavar="FILE", default=None,
                       help="word and fraction lengths written by smc68k scale (default: from "
                            "the range logs of the experiment with and without the load)")
        g.add_argument("--fixed-code", default="native", choices=CODES,
                       help="native: the statements a 68000 programmer writes (default); "
                            "exact: the exact rational result rounded once, by 64-bit "
                            "statements")

    def from_options(self, args) -> "FixedFormat":
        """The unit the options of :meth:`add_options` describe (this one when ``args``
        has none of them)."""
        if not hasattr(args, "word_bits"):
            return self
        return FixedFormat(args.word_bits, args.margin_bits, args.rounding, args.overflow,
                           args.scaling, code=args.fixed_code)

    def options_given(self, args) -> tuple:
        """The options of :meth:`add_options` whose setting in ``args`` is not the
        default unit's (a scaling file given is one)."""
        if not hasattr(args, "word_bits"):
            return ()
        unit, default = self.from_options(args), FixedFormat()
        return tuple(opt for k, opt in OPTIONS.items() if getattr(unit, k) != getattr(default, k))

    # -- what smc68k calibrate and tools.calibration.bus_counts measure -----------------------------
    def calibrations(self) -> tuple:
        """``fixed_costs.json``: the clocks of the statements' instruction forms and rates
        (emulator.calibration.fixed)."""
        return (Calibration(costs.TABLE_PATH, profiles.DEFAULT, f"{_MEASURED}:forms_table"),)

    def bus_calibrations(self, profile) -> dict:
        """``fixed_forms``: each instruction form's bus cycles (:meth:`with_wait_states`
        prices them), stored once with the default profile's counts (every profile's
        statements are made of the same forms)."""
        return {"fixed_forms": _forms_bus} if profile.name == profiles.DEFAULT else {}

    # -- the scaling ------------------------------------------------------------
    def wants_ranges(self, program) -> bool:
        """True when :meth:`prepare` needs ``program`` to carry ranges (no scaling given)."""
        return self.scaling is None and getattr(program, "real_range", None) is None

    def propose(self, program, max_abs, proved=False, words=None) -> Scaling:
        """A scaling of ``program`` from each real slot's largest magnitude, with this unit's
        word length and margin (:func:`.scaling.propose`; ``proved``, for every slot or
        per slot: a bound, no margin and no saturation check; ``words``: each slot's word
        length, for a unit of mixed words)."""
        return propose(program, max_abs, self.word_bits, self.margin_bits,
                       self.rounding, self.overflow, proved=proved, words=words)

    def value_formats(self, program):
        """Each real slot's word, fraction length and modes in this run's scaling."""
        sc = self.scaling_for(program)
        rnd, ovf, _ = self.value_modes(sc)
        return [{"slot": s, "name": program.slot_name("real", s), "kind": program.real_kind[s],
                 "word_bits": int(sc.words[s]),
                 "frac_bits": int(sc.frac[s]), "rounding": rnd[s], "overflow": ovf[s]}
                for s in range(len(sc.frac))]

    def local_errors(self, program):
        """Each operation's own error and each constant's quantization error
        (:func:`.roundoff.local_errors`)."""
        return roundoff.local_errors(self, program, self.prepare(program))

    def with_scaling(self, scaling) -> "FixedFormat":
        """This unit with ``scaling`` (a Scaling or a file) instead of its own."""
        return FixedFormat(self.word_bits, self.margin_bits, self.rounding, self.overflow,
                           scaling, self.sine, self.code)

    def scaling_for(self, program) -> Scaling:
        """The word and fraction length of every real slot of ``program`` (see the module)."""
        if self.scaling is not None:
            self.scaling.check(program)
            return self.scaling
        rr = getattr(program, "real_range", None)
        if rr is None:
            raise ConfigError("scaling", "a scaling for the fixed format: run `smc68k scale` "
                                         "and pass --scaling FILE (or a program with ranges "
                                         "from a float64 run with log_ranges)", None)
        return self.propose(program, np.abs(rr).max(axis=1))

    def value_modes(self, sc: Scaling) -> tuple:
        """``(rounding, overflow, saturates)`` per real slot, by name: the unit's modes
        where given, else the scaling's, else nearest and saturate.  A value saturates under
        ``saturate`` where its scaling does not rule overflow out (``Scaling.saturates``);
        the unit's own ``overflow="saturate"`` checks every value."""
        n = len(sc.frac)
        rnd = [self.rounding or (sc.rounding[s] if sc.rounding else "nearest") for s in range(n)]
        ovf = [self.overflow or (sc.overflow[s] if sc.overflow else "saturate") for s in range(n)]
        every = self.overflow is not None or not sc.saturates
        sat = [o == "saturate" and (every or bool(sc.saturates[s])) for s, o in enumerate(ovf)]
        return rnd, ovf, sat

    def slot_modes(self, sc: Scaling) -> tuple:
        """:meth:`value_modes` as the codes the kernels take."""
        rnd, ovf, sat = self.value_modes(sc)
        return ([ROUNDING[r] for r in rnd], [OVERFLOW_CODES[o] for o in ovf], sat)

    # -- words --------------------------------------------------------------------
    def _fracs(self, table, slots):
        return table[np.asarray(slots, np.int64), SLOT_F]

    def encode_slots(self, table, slots, x):
        """Host floats into the words of real ``slots`` (each in its own word and fraction)."""
        xs = np.ravel(np.asarray(x, float))
        idx = np.ravel(np.broadcast_to(np.asarray(slots, np.int64), xs.shape))
        out = np.array([kernels.quantize_k(float(v), int(table[s, SLOT_W]), int(table[s, SLOT_F]),
                                           1, int(table[s, SLOT_RND]), int(table[s, SLOT_OVF]))[0]
                        for v, s in zip(xs, idx)], np.int64)
        return out.reshape(np.shape(x))

    def words_from_memory(self, table, slots, longs) -> np.ndarray:
        """Each slot's signed word from its long: the low 16 bits of a word variable's long,
        or the whole long, sign-extended."""
        bits = np.asarray(table[np.asarray(slots, np.int64), SLOT_W], np.int64)
        w = np.asarray(longs, np.int64) & ((np.int64(1) << bits) - 1)
        return np.where(w >> (bits - 1) != 0, w - (np.int64(1) << bits), w)

    def slot_word_bits(self, table, n_slots: int) -> np.ndarray:
        """Each real slot's word length (a 16-bit value lives in its long's low word)."""
        return np.asarray(table[:n_slots, SLOT_W], np.int64)

    def decode_slots(self, table, slots, w):
        """Words of real ``slots`` to host floats."""
        f = np.asarray(self._fracs(table, slots), np.int64)
        w = np.asarray(w, np.float64)
        if f.size and _FRAC_LO <= f.min() and f.max() <= _FRAC_HI:
            return w * _SCALE[f - _FRAC_LO]          # exactly ldexp's (a word times 2^-f)
        return np.ldexp(w, -f)

    def encode(self, x):
        raise ConfigError("arith", "the fixed format's encode_slots (a scale per slot)", "encode")

    decode = encode

    # -- the prepared table ---------------------------------------------------------
    def prepare(self, program=None):
        if program is None:
            return np.zeros((1, N_COLS), np.int64)
        hit = self._prepared.get(id(program))
        if hit is not None and hit[0] is program:       # the kernels only read the table
            return hit[1]
        table = self._prepare(program)
        if len(self._prepared) >= PREPARED_KEPT:
            self._prepared.clear()
        self._prepared[id(program)] = (program, table)
        return table

    def _prepare(self, program):
        sc = self.scaling_for(program)
        frac = np.asarray(sc.frac, np.int64)
        words = np.asarray(sc.words, np.int64)
        rnd, ovf, sat = self.slot_modes(sc)
        entries = self.sine.entries
        # one row past the table: the word after the last entry (read times 0)
        n_rows = max(program.n_ops, len(frac), len(entries) + 1, 1)
        t = np.zeros((n_rows, N_COLS), np.int64)
        t[:len(frac), SLOT_F], t[:len(frac), SLOT_W] = frac, words
        t[:len(frac), SLOT_RND], t[:len(frac), SLOT_OVF] = rnd, ovf
        t[:len(entries), SINE] = entries
        t[0, P_INDEX], t[0, P_QUARTER], t[0, P_TF] = (self.sine.index_bits, int(self.sine.quarter),
                                                      self.sine.frac_bits)
        # the constants' words, which the assembler folds into immediates
        consts = np.nonzero(program.real_is_const)[0]
        const_word = dict(zip(consts.tolist(), self.encode_slots(
            t, consts, np.asarray(program.real_init, float)[consts]).tolist()))
        for k, (op, d, a, b, c) in enumerate(program.code[:, :5]):
            op = int(op)
            if not O.IS_RUNTIME[op]:
                continue
            spec = O.SPECS[op]
            real_a, real_b = spec.operands[0] == O.REAL, spec.operands[1] == O.REAL
            fa, wa = (frac[a], words[a]) if real_a else (0, 32)
            fb, wb = (frac[b], words[b]) if real_b else (0, 16)
            fo, wo = (frac[d], words[d]) if spec.writes == O.REAL else (0, 32)
            fc, wc = (frac[c], words[c]) if spec.second == "c" else (0, 16)
            # a result rounds and overflows as its value says (every runtime opcode writes a
            # real or reads one; CMP and F2I have their own rules, the modes unused)
            m = d if spec.writes == O.REAL else a
            r, v, sv = rnd[m], ovf[m], sat[m]
            ca = const_word.get(int(a)) if real_a else None
            cb = const_word.get(int(b)) if real_b else None
            self.fill_row(t, k, (op, int(wa), int(fa), int(wb), int(fb), int(wo), int(fo),
                                 int(wc), int(fc), int(r), int(v), bool(sv), ca, cb))
        return t

    def fill_row(self, table, k, shape) -> list:
        """Row ``k`` of a prepared ``table`` for one operation of ``shape`` ``(op, wa, fa,
        wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb)`` in this unit's code; its
        instructions.  (Row 0 must hold the sine table's parameters.)"""
        op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb = shape
        mode = NATIVE if self.code == "native" else EXACT
        table[k, OPC:OVF + 1] = (op, fa, fb, fo, fc, wo, rnd, ovf)
        table[k, MODE], table[k, WA], table[k, WB], table[k, WC] = mode, wa, wb, wc
        table[k, SAT] = int(sat)
        table[k, CA] = NOT_CONST if ca is None else ca
        table[k, CB] = NOT_CONST if cb is None else cb
        instrs = self._statement(shape, mode)
        if mode == NATIVE:
            table[k, NP:NP + native.N_PARAMS] = _native_shape(shape, self.sine.index_bits)[1]
            table[k, COST:COST + native_costs.ROW] = native_costs.row(instrs)
        else:
            table[k, COST:COST + costs.N_WHEN] = costs.cost_row(instrs)
        return instrs

    def _statement(self, shape, mode) -> list:
        """The instructions of one operation's statement (``shape`` as :meth:`_prepare` makes it)."""
        op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb = shape
        if mode == NATIVE:
            return _native_shape(shape, self.sine.index_bits)[0]
        return costs.statement(op, fa, fb, fo, fc, wo, rnd, ovf, self.sine.index_bits)

    @staticmethod
    def _shape_of(table, k) -> tuple:
        """``(op, wa, fa, wb, fb, wo, fo, wc, fc, rnd, ovf, sat, ca, cb)`` of operation ``k``
        (``ca``/``cb``: a constant operand's word, else None)."""
        r = [int(v) for v in table[k]]
        const = [None if r[col] == NOT_CONST else r[col] for col in (CA, CB)]
        return (r[OPC], r[WA], r[FA], r[WB], r[FB], r[WO], r[FO], r[WC], r[FC], r[RND], r[OVF],
                bool(r[SAT]), *const)

    def instructions(self, program, k, table=None) -> list:
        """The instructions of operation ``k``'s statement (``(text, form, count, when,
        times)``: :mod:`.native` or :mod:`.code`)."""
        table = self.prepare(program) if table is None else table
        return self._statement(self._shape_of(table, k), int(table[k, MODE]))

    def with_wait_states(self, table, wait_states, program=None):
        """``table`` for a board whose memory adds ``wait_states`` clocks to each bus cycle:
        every statement's cost row plus ``wait_states`` times its bus row (each
        instruction form's bus cycles); exact as the clocks are."""
        out = np.array(table, copy=True)
        if program is None:
            raise ConfigError("program", "the program of the prepared table", None)
        for k in range(min(out.shape[0], program.n_ops)):
            if not O.IS_RUNTIME[int(program.code[k, C_OP])]:
                continue
            instrs = self.instructions(program, k, table)
            if int(out[k, MODE]) == NATIVE:
                out[k, COST:COST + native.N_PATHS] += (
                    wait_states * native_costs.bus_row(instrs)[:native.N_PATHS])
            else:
                out[k, COST:COST + costs.N_WHEN] += wait_states * costs.bus_row(instrs)
        return out

    def _row_wcet(self, table, k) -> int:
        if int(table[k, MODE]) == NATIVE:
            return native_costs.wcet(table[k, COST:COST + native_costs.ROW])
        return costs.wcet(table[k, COST:COST + costs.N_WHEN])

    def wcet(self, table, op):
        rows = [k for k in range(table.shape[0]) if table[k, WO] != 0 and table[k, OPC] == op]
        return max((self._row_wcet(table, k) for k in rows), default=0)

    def op_wcet(self, program, table=None) -> np.ndarray:
        """Static worst case per operation: each operation's own statement (its shifts)."""
        table = self.prepare(program) if table is None else table
        ops = program.code[:, C_OP]
        from smc68k.emulator.costs import inline, profiles
        out = inline.worst_paths(program.code, self.inline_cost(program))   # the slowest path
        for k in np.nonzero(O.IS_RUNTIME[ops])[0]:
            out[k] = self._row_wcet(table, k)
        return out + profiles.frame_cycles(program)      # the procedures' entries and exits

    def statements(self, program, table=None) -> list:
        """The 68000 text of every operation of ``program`` (None for inline opcodes)."""
        table = self.prepare(program) if table is None else table
        return [costs.text(self.instructions(program, k, table)) if O.IS_RUNTIME[int(op)]
                else None for k, op in enumerate(program.code[:, C_OP])]

    # -- the 68000 form (code generation) -----------------------------------------
    def _check_68000_form(self, program, table) -> None:
        """Refuse a program whose statements are outside what the 68000 text computes exactly."""
        if not (self.sine.quarter and self.sine.entry_bits == 16):
            raise ConfigError("sine", "a quarter-wave table of 16-bit entries for the 68000 "
                                      "table read", self.sine)
        if self.code == "native":           # the kernels compute what every native shape does
            return
        for k, op in enumerate(program.code[:, C_OP]):
            op = int(op)
            if not O.IS_RUNTIME[op]:
                continue
            why = code.unsupported(op, *(int(v) for v in table[k, FA:FC + 1]), int(table[k, WO]))
            if why is None and op == O.DIV and int(table[k, OVF]) != SATURATE:
                why = "a quotient under wrap (its zero-divisor case saturates)"
            if why:
                path, line = program.lines[int(program.code[k, C_LINE])]
                raise ConfigError("scaling", f"fraction lengths the 68000 statements compute "
                                             f"exactly (op {k} {O.NAMES[op]} at {path}:{line}: "
                                             f"{why}; or --fixed-code native)", None)

    def call_statements(self) -> dict:
        """``{opcode: statement(program, k) -> text}``: each operation's own statement (its
        shifts follow the word and fraction lengths), for emulator.codegen."""
        cache = {}

        def text_of(program, k):
            key = id(program)
            if key not in cache:
                cache.clear()
                table = self.prepare(program)
                self._check_68000_form(program, table)
                cache[key] = (program, table)
            return costs.text(self.instructions(program, k, cache[key][1]))

        return {op: text_of for op in sorted(self.opcodes)}

    def runtime_sources(self) -> list:
        """fix_sin_phase.s (the exact code's table read) and the ROM sine table (with its
        shifts) the table reads use."""
        n = self.sine.index_bits
        words = [int(w) for w in self.sine.entries] + [0]     # one word past the last entry
        lines = ["| the ROM sine table of the fixed format, made by emulator/formats/fixed/unit.py",
                 "\t.text", "\t.globl fix_sine_tab, fix_sine_sh, fix_sine_ush", "\t.balign 2",
                 f"fix_sine_sh:\t.word {30 - n}", f"fix_sine_ush:\t.word {14 - n}", "fix_sine_tab:"]
        lines += [f"\t.word {', '.join(str(w) for w in words[i:i + 8])}"
                  for i in range(0, len(words), 8)]
        return [code.SIN_SOURCE, ("fix_sine_tab.s", "\n".join(lines) + "\n")]

    @property
    def rom_bytes(self) -> int:
        """ROM bytes of the sine table."""
        return self.sine.rom_bytes


UNIT = FixedFormat()
