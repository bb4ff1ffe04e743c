"""The fixed-point format as a unit: a Q format per program value, overflows counted per value.

Every real slot has its own fraction length (a :class:`~.scaling.Scaling`);
the word length, rounding and overflow action are the unit's.  A word is the
signed integer value of the 68000 word, standing for ``word · 2^-frac``.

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

from pathlib import Path

import numpy as np
from numba import njit

from emulator import ops as O
from emulator.errors import ConfigError, require
from emulator.formats.unit import DIVZERO, OVERFLOW, NumberFormat

from . import code, costs, kernels
from .addsub import cmp as cmp_k, sum_terms
from .code import DIV_SHIFT_MAX
from .divide import div as div_k, quotient_terms
from .multiply import product_terms
from .rounding import fit, round_fit, round_q
from .scaling import Scaling, propose
from .specialize import INT32_BITS, OVERFLOW as OVERFLOW_CODES, ROUNDING, SATURATE, ZERO
from .trig import SineTable, interpolate, phase_of, QUARTER, M32

__all__ = ["FixedFormat", "UNIT", "real_op", "value", "COLUMNS"]

# columns of the prepared table: per operation k (row k), per real slot s (row s),
# the ROM sine table (row i), the table's parameters (row 0)
COLUMNS = ("op", "fa", "fb", "fo", "fc", "wo", "rnd", "ovf", "slot_frac", "sine", "index_bits",
           "quarter", "table_frac", "cost")
(OPC, FA, FB, FO, FC, WO, RND, OVF, SLOT_F, SINE, P_INDEX, P_QUARTER, P_TF, COST) = range(len(COLUMNS))
N_COLS = COST + costs.N_WHEN
PREPARED_KEPT = 8        # programs whose prepared tables a unit keeps


@njit(cache=True, inline="always")
def _path(neg, q, huge, wo):
    """The fit's branch the statement takes on the rounded magnitude ``q`` (emulator.formats.fixed.code)."""
    if huge or q >> 32 != 0:
        return costs.OVF_HI
    if q > (1 << (wo - 1)) - 1 + (1 if neg else 0):
        return costs.OVF_LO
    return costs.FITS


@njit(cache=True, inline="always")
def real_op(table, k, op, x, y, n):
    """One REAL operation on the words of operation ``k``'s formats (row ``k`` of ``table``)."""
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


class FixedFormat(NumberFormat):
    """Two's-complement words with a fraction length per program value.

    Parameters
    ----------
    word_bits : int
        16 or 32 (the 68000's word and long).
    margin_bits : int
        Safety margin of a proposed scaling: integer bits beyond the largest magnitude seen.
    rounding : str
        ``floor``, ``zero``, ``nearest`` (ties away from zero) or ``even``.
    overflow : str
        ``saturate`` or ``wrap``.
    scaling : Scaling or path, optional
        The fraction lengths; default: proposed from the program's ranges.
    sine : SineTable, optional
        The ROM sine table (default: 256 intervals over a quarter wave, 16-bit entries).
    """
    name = "fixed"
    bus_model = ("wait states: each instruction form's bus cycles measured (exact, as its "
                 "clocks)")
    exceptions = ("overflow", "divzero")
    capabilities = frozenset({"sincos"})
    exact_costs = True           # verify-step: every operation's clocks equal the ISS's
    real_op = real_op
    value = value

    def __init__(self, word_bits: int = 32, margin_bits: int = 2, rounding: str = "nearest",
                 overflow: str = "saturate", scaling=None, sine: SineTable | None = None):
        require(word_bits in (16, 32), "word_bits", "16 or 32", word_bits)
        require(isinstance(margin_bits, int) and not isinstance(margin_bits, bool)
                and 0 <= margin_bits <= word_bits - 2, "margin_bits",
                f"an integer 0 .. {word_bits - 2}", margin_bits)
        require(rounding in ROUNDING, "rounding", "one of " + ", ".join(ROUNDING), rounding)
        require(overflow in OVERFLOW_CODES, "overflow", "one of " + ", ".join(OVERFLOW_CODES),
                overflow)
        if isinstance(scaling, (str, Path)):
            scaling = Scaling.load(scaling)
        require(scaling is None or isinstance(scaling, Scaling), "scaling",
                "a Scaling or the path of a file written by smc68k scale", type(scaling).__name__)
        if scaling is not None and scaling.word_bits != word_bits:
            raise ConfigError("word_bits", f"the scaling's word length ({scaling.word_bits})",
                              word_bits)
        self.word_bits, self.margin_bits = word_bits, margin_bits
        self.rounding, self.overflow = rounding, overflow
        self.scaling = scaling
        self.sine = sine if sine is not None else SineTable()
        self._prepared = {}          # id(program) -> (program, its table)
        self.description = (f"fixed point, {word_bits}-bit words with a fraction length per "
                            f"value ({rounding}, {overflow}; sine table "
                            f"{self.sine.rom_bytes} ROM bytes)")

    # -- the scaling ------------------------------------------------------------
    def wants_ranges(self, program) -> bool:
        """True when :meth:`prepare` needs ``program`` to carry ranges (no scaling given)."""
        return self.scaling is None and getattr(program, "real_range", None) is None

    def scaling_for(self, program) -> Scaling:
        """The fraction length of every real slot of ``program`` (see the module)."""
        if self.scaling is not None:
            self.scaling.check(program)
            return self.scaling
        rr = getattr(program, "real_range", None)
        if rr is None:
            raise ConfigError("scaling", "a scaling for the fixed format: run `smc68k scale` "
                                         "and pass --scaling FILE (or a program with ranges "
                                         "from a float64 run with log_ranges)", None)
        return propose(program, np.abs(rr).max(axis=1), self.word_bits, self.margin_bits)

    # -- words --------------------------------------------------------------------
    def _fracs(self, table, slots):
        return table[np.asarray(slots, np.int64), SLOT_F]

    def encode_slots(self, table, slots, x):
        """Host floats into the words of real ``slots`` (each at its own fraction length)."""
        xs = np.ravel(np.asarray(x, float))
        fs = np.ravel(np.broadcast_to(self._fracs(table, slots), xs.shape))
        rnd, ovf = ROUNDING[self.rounding], OVERFLOW_CODES[self.overflow]
        out = np.array([kernels.quantize_k(float(v), self.word_bits, int(f), 1, rnd, ovf)[0]
                        for v, f in zip(xs, fs)], np.int64)
        return out.reshape(np.shape(x))

    def decode_slots(self, table, slots, w):
        """Words of real ``slots`` to host floats."""
        f = self._fracs(table, slots)
        return np.ldexp(np.asarray(w, np.float64), -np.asarray(f, np.int64))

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
        entries = self.sine.entries
        n_rows = max(program.n_ops, len(frac), len(entries), 1)
        t = np.zeros((n_rows, N_COLS), np.int64)
        t[:len(frac), SLOT_F] = frac
        t[:len(entries), SINE] = entries
        t[0, P_INDEX], t[0, P_QUARTER], t[0, P_TF] = (self.sine.index_bits, int(self.sine.quarter),
                                                      self.sine.frac_bits)
        rnd, ovf = ROUNDING[self.rounding], OVERFLOW_CODES[self.overflow]
        for k, (op, d, a, b, c) in enumerate(program.code[:, :5]):
            op = int(op)
            if not O.IS_RUNTIME[op]:
                continue
            spec = O.SPECS[op]
            fa = frac[a] if spec.operands[0] == O.REAL else 0
            fb = frac[b] if spec.operands[1] == O.REAL else 0
            fo = frac[d] if spec.writes == O.REAL else 0
            fc = frac[c] if spec.second == "c" else 0
            t[k, OPC:OVF + 1] = (op, fa, fb, fo, fc, self.word_bits, rnd, ovf)
            t[k, COST:] = costs.cost_row(self.statement_of(op, fa, fb, fo, fc))
        return t

    def with_wait_states(self, table, wait_states, program=None):
        """``table`` for a board whose memory adds ``wait_states`` clocks to each bus cycle:
        every statement's cost row plus ``wait_states`` times its bus row (each
        instruction form's bus cycles, :func:`.costs.bus_row`); exact as the clocks are."""
        out = np.array(table, copy=True)
        for k in range(out.shape[0]):
            if out[k, WO] != 0:
                instrs = self.statement_of(int(out[k, OPC]), *out[k, FA:FC + 1])
                out[k, COST:] += wait_states * costs.bus_row(instrs)
        return out

    def statement_of(self, op, fa, fb, fo, fc=0):
        """The instructions of one operation in these formats (emulator.formats.fixed.code)."""
        return costs.statement(op, int(fa), int(fb), int(fo), int(fc), self.word_bits,
                               ROUNDING[self.rounding], OVERFLOW_CODES[self.overflow],
                               self.sine.index_bits)

    def wcet(self, table, op):
        rows = [k for k in range(table.shape[0]) if table[k, WO] != 0 and table[k, OPC] == op]
        return max((costs.wcet(table[k, COST:]) for k in rows), default=0)

    def op_wcet(self, program, table=None) -> np.ndarray:
        """Static worst case per operation: each operation's own statement (its shifts)."""
        table = self.prepare(program) if table is None else table
        ops = program.code[:, 0]
        from emulator.costs import inline, profiles
        out = inline.worst_paths(program.code, self.inline_cost(program))   # the slowest path
        for k in np.nonzero(O.IS_RUNTIME[ops])[0]:
            out[k] = costs.wcet(table[k, COST:])
        return out + profiles.frame_cycles(program)      # the procedures' entries and exits

    def statements(self, program, table=None) -> list:
        """The 68000 text of every operation of ``program`` (None for inline opcodes)."""
        table = self.prepare(program) if table is None else table
        out = []
        for k, op in enumerate(program.code[:, 0]):
            if not O.IS_RUNTIME[int(op)]:
                out.append(None)
                continue
            out.append(costs.text(self.statement_of(int(op), *table[k, FA:FC + 1])))
        return out

    # -- the 68000 form (code generation) -----------------------------------------
    def _check_68000_form(self, program, table) -> None:
        """Refuse a program whose statements are outside what the 68000 text computes exactly."""
        if not (self.sine.quarter and self.sine.entry_bits == 16):
            raise ConfigError("sine", "a quarter-wave table of 16-bit entries for the 68000 "
                                      "routine fix_sin_phase", self.sine)
        ovf = OVERFLOW_CODES[self.overflow]
        for k, op in enumerate(program.code[:, 0]):
            op = int(op)
            if not O.IS_RUNTIME[op]:
                continue
            why = code.unsupported(op, *(int(v) for v in table[k, FA:FC + 1]), self.word_bits)
            if why is None and op == O.DIV and ovf != SATURATE:
                why = "a quotient under wrap (its zero-divisor case saturates)"
            if why:
                path, line = program.lines[int(program.code[k, 6])]
                raise ConfigError("scaling", f"fraction lengths the 68000 statements compute "
                                             f"exactly (op {k} {O.NAMES[op]} at {path}:{line}: "
                                             f"{why})", None)

    def call_statements(self) -> dict:
        """``{opcode: statement(program, k) -> text}``: each operation's own statement (its
        shifts follow the fraction lengths), for emulator.codegen."""
        cache = {}

        def text_of(program, k):
            key = id(program)
            if key not in cache:
                cache.clear()
                table = self.prepare(program)
                self._check_68000_form(program, table)
                cache[key] = (program, table)
            table = cache[key][1]
            return costs.text(self.statement_of(int(program.code[k, 0]), *table[k, FA:FC + 1]))

        return {op: text_of for op in sorted(self.opcodes)}

    def runtime_sources(self) -> list:
        """fix_sin_phase.s and the ROM sine table (with its shifts) it reads."""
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
