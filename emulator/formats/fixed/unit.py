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

from . import costs, kernels
from .scaling import Scaling, propose
from .specialize import OVERFLOW as OVERFLOW_CODES, ROUNDING
from .trig import SineTable, phase_of, sin_phase, QUARTER, M32

__all__ = ["FixedFormat", "UNIT", "real_op", "value", "COLUMNS"]

# columns of the prepared table: per operation k (row k), per real slot s (row s),
# the ROM sine table (row i), the table's parameters (row 0)
COLUMNS = ("op", "fa", "fb", "fo", "fc", "wo", "rnd", "ovf", "slot_frac", "sine", "index_bits",
           "quarter", "table_frac", "cost")
(OPC, FA, FB, FO, FC, WO, RND, OVF, SLOT_F, SINE, P_INDEX, P_QUARTER, P_TF, COST) = range(len(COLUMNS))
N_COLS = COST + costs.N_WHEN


@njit(cache=True)
def _sin(table, p, fo, wo, rnd, ovf):
    return sin_phase(p, table[:, SINE], table[0, P_INDEX], table[0, P_QUARTER],
                     table[0, P_TF], wo, fo, 1, rnd, ovf)


@njit(cache=True)
def real_op(table, k, op, x, y, n):
    """One REAL operation on the words of operation ``k``'s formats (row ``k`` of ``table``)."""
    fa, fb, fo = table[k, FA], table[k, FB], table[k, FO]
    wo, rnd, ovf = table[k, WO], table[k, RND], table[k, OVF]
    z = np.int64(0)
    word, integer, second, q = z, z, z, z
    over = False
    r_neg = False
    if op == O.ADD or op == O.SUB or op == O.MUL or op == O.DIV:
        word, over = kernels.binary_k(op, x, fa, y, fb, wo, fo, 1, rnd, ovf)
        if op == O.ADD:
            r_neg = kernels.cmp_k(x, fa, -y, fb) < 0
        elif op == O.SUB:
            r_neg = kernels.cmp_k(x, fa, y, fb) < 0
        else:
            r_neg = x != 0 and y != 0 and ((x < 0) != (y < 0))
        if op == O.DIV and y != 0:
            sh = fo - fa + fb
            m = abs(x) << sh if 0 <= sh < 31 else abs(x)
            q = m // abs(y)
    elif op == O.CMP:
        integer = np.int64(kernels.cmp_k(x, fa, y, fb))
    elif op == O.F2I:
        integer, over = kernels.to_int_k(x, fa)
    elif op == O.I2F:
        word, over = kernels.from_int_k(n, wo, fo, 1, rnd, ovf)
        x = n
    elif op == O.SINCOS:
        p = phase_of(x, fa)
        word = _sin(table, p, fo, wo, rnd, ovf)
        second = _sin(table, (p + QUARTER) & M32, table[k, FC], wo, rnd, ovf)
    else:                                            # NEG, ABS
        word, over = kernels.unary_k(op, x, fa, wo, fo, 1, rnd, ovf)
        r_neg = word < 0
    flags = z
    if over:
        flags = np.int64(DIVZERO if (op == O.DIV and y == 0) else OVERFLOW)
    c = costs.cycles(table[k], COST, x < 0, y < 0, r_neg, over, y, q)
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
    exceptions = ("overflow", "divzero")
    capabilities = frozenset({"sincos"})
    exact_costs = False          # the statements' forms are measured, the statements not yet run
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

    def statement_of(self, op, fa, fb, fo, fc=0):
        """The instructions of one operation in these formats (emulator.formats.fixed.costs)."""
        return costs.statement(op, int(fa), int(fb), int(fo), int(fc), self.word_bits,
                               ROUNDING[self.rounding], self.sine.index_bits)

    def wcet(self, table, op):
        rows = [k for k in range(table.shape[0]) if table[k, WO] != 0 and table[k, OPC] == op]
        return max((costs.wcet(table[k, COST:]) for k in rows), default=0)

    def op_wcet(self, program, table=None) -> np.ndarray:
        """Static worst case per operation: each operation's own statement (its shifts)."""
        table = self.prepare(program) if table is None else table
        ops = program.code[:, 0]
        out = self.inline_cost()[ops].max(axis=1).astype(np.int64)
        for k in np.nonzero(O.IS_RUNTIME[ops])[0]:
            out[k] = costs.wcet(table[k, COST:])
        return out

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

    @property
    def rom_bytes(self) -> int:
        """ROM bytes of the sine table."""
        return self.sine.rom_bytes


UNIT = FixedFormat()
