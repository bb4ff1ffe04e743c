"""What a number format is to the rest of the emulator: one :class:`NumberFormat` object.

A format lives in one folder under ``emulator/formats/`` (or in any importable
module of a user's) and is reached only through this interface, from the
registry (:mod:`emulator.formats`).  The executor, the closed loop, ``evaluate``,
the budget, the code generator and verify-step never test a format's name.

The interface:

``real_op``
    The format's jitted kernel for one REAL operation (a module-level
    ``@njit(cache=True)`` function)::

        real_op(table, k, op, x, y, n) -> (word, integer, second, cycles, flags)

    ``table``: what :meth:`NumberFormat.prepare` made for the program (cost
    tables, per-operation parameters); ``k``: the operation's index in the
    program; ``op``: its opcode (emulator.ops, a RUNTIME opcode); ``x``, ``y``:
    the words of the real operands (a zero word where the opcode has none);
    ``n``: the integer operand (I2F).  Results: the real result word, the
    integer result (CMP, F2I), the second real result (SINCOS: the cosine), the
    68000 clocks of the call (statement and routine), and the exception events
    as a bit set of :data:`FLAGS`.
``value``
    ``value(word) -> float64``, jitted: the real a word stands for (range logging).
``encode`` / ``decode``
    Host floats to words and back, for numpy arrays.
``word_dtype``
    ``np.int64`` (bit patterns) or ``np.float64`` (the host format).
``opcodes``
    The RUNTIME opcodes the format's runtime has; a program using another one
    is refused when it is built (:meth:`check`).
``capabilities``
    What the tracer may use: ``"sincos"`` (the runtime has a sine/cosine routine).
``exceptions``
    The names of the events its ``flags`` can report (a subset of :data:`FLAGS`).
``timed``
    Whether operations cost 68000 clocks (False for the host's float64).

A format with a 68000 runtime also gives :meth:`call_statements` and
:meth:`runtime_sources`, which the code generator links.
"""
from __future__ import annotations

import hashlib
import inspect

import numpy as np

from emulator import ops as O
from emulator.errors import ConfigError

__all__ = ["FLAGS", "OVERFLOW", "UNDERFLOW", "INVALID", "DIVZERO", "N_FLAGS", "NumberFormat",
           "WordFormat", "flag_names"]

# exception events, bit i of a kernel's ``flags``
FLAGS = ("overflow", "underflow", "invalid", "divzero")
OVERFLOW, UNDERFLOW, INVALID, DIVZERO = (1 << i for i in range(len(FLAGS)))
N_FLAGS = len(FLAGS)


def flag_names(flags: int) -> list:
    """The event names set in ``flags``."""
    return [name for i, name in enumerate(FLAGS) if flags >> i & 1]


class NumberFormat:
    """Base of every number format unit; see the module docstring for the interface.

    Subclasses set the class attributes and implement :meth:`encode`,
    :meth:`decode`, and usually :meth:`prepare` and :meth:`wcet`.
    """
    name: str = ""
    description: str = ""
    word_dtype = np.int64
    word_bits: int = 32
    real_op = None
    value = None
    opcodes: frozenset = frozenset(O.RUNTIME_OPS)
    capabilities: frozenset = frozenset()
    exceptions: tuple = ()
    timed: bool = True
    exact_costs: bool = True       # False: a fitted cost model (held to the ISS within a tolerance)
    runtime_needs: tuple = ()      # parts of the cross toolchain its runtime is built from

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        # a jitted function is a descriptor (it binds like a method): keep the kernels plain
        for attr in ("real_op", "value"):
            fn = cls.__dict__.get(attr)
            if fn is not None and not isinstance(fn, staticmethod):
                setattr(cls, attr, staticmethod(fn))

    # -- words -------------------------------------------------------------
    def encode(self, x):
        """Host float(s) -> word(s) (numpy array in, array of ``word_dtype`` out)."""
        raise NotImplementedError

    def decode(self, w):
        """Word(s) -> host float(s)."""
        raise NotImplementedError

    def encode_slots(self, table, slots, x):
        """Host floats into the words of real ``slots`` (a format with a scale per slot reads it from ``table``)."""
        return self.encode(x)

    def decode_slots(self, table, slots, w):
        """Words of real ``slots`` to host floats (see :meth:`encode_slots`)."""
        return self.decode(w)

    def words_from_memory(self, table, slots, longs) -> np.ndarray:
        """The words of real ``slots`` from the longs their variables hold in the 68000's
        memory (unsigned 32-bit patterns: as they are, by default)."""
        return np.asarray(longs, np.int64)

    def slot_word_bits(self, table, n_slots: int) -> np.ndarray:
        """The bits of the variable that holds each real slot (32: a long; a format with word
        variables says which are 16 bits, held in a long's low word)."""
        return np.full(n_slots, 32, np.int64)

    # -- costs -------------------------------------------------------------
    def prepare(self, program) -> np.ndarray:
        """The ``table`` argument of :attr:`real_op` for ``program`` (default: an empty one)."""
        return np.zeros(1)

    def wcet(self, table, op: int) -> int:
        """Worst-case clocks of RUNTIME opcode ``op`` (the statement around the call included)."""
        return 0

    def inline_cost(self, program=None) -> np.ndarray:
        """Clocks per (inline opcode, branch path): the measured table of ``program``'s code
        profile (emulator.costs.profiles; none given: gcc), or zeros if untimed."""
        from emulator.costs import inline, profiles
        if not self.timed:
            return np.zeros((O.N_OPCODES, inline.MAX_PATHS), np.int64)
        return inline.load_paths(profile=profiles.of_program(program) if program is not None
                                 else None)

    def op_wcet(self, program, table=None) -> np.ndarray:
        """Static worst-case clocks of each operation of ``program`` (int64 per row)."""
        ops = program.code[:, 0]
        if not self.timed:
            return np.zeros(len(ops), np.int64)
        table = self.prepare(program) if table is None else table
        from emulator.costs import inline, profiles
        out = inline.worst_paths(program.code, self.inline_cost(program))   # the slowest path
        runtime = O.IS_RUNTIME[ops]
        out[runtime] = [self.wcet(table, int(op)) for op in ops[runtime]]
        return out + profiles.frame_cycles(program)      # the procedures' entries and exits

    def wants_ranges(self, program) -> bool:
        """True when :meth:`prepare` needs ``program`` to carry its slots' ranges (from a
        range-logged float64 run: hostsim.scaling supplies them); False by default."""
        return False

    @property
    def label(self) -> str:
        """How a table names this format (its name unless the unit says better)."""
        return type(self).display or self.name

    display: str = ""

    def variants(self) -> dict:
        """``{name: unit}``: configurations of this format a study or a table names on their
        own (fixed point: ``fixed16``, ``fixed32``); none by default.  The same unit each
        call, so that its prepared tables are kept."""
        return {}

    def propose(self, program, max_abs):
        """A scaling of ``program`` from its real slots' largest magnitudes, for a format with
        a scale per value (fixed point); the others have none to propose."""
        raise ConfigError("arith", "a format with a scaling per value (fixed)", self.name)

    def with_scaling(self, scaling) -> "NumberFormat":
        """This format with ``scaling`` (see :meth:`propose`)."""
        raise ConfigError("arith", "a format with a scaling per value (fixed)", self.name)

    # -- what programs may use ------------------------------------------------
    def check(self, program) -> None:
        """Refuse, before any run, a program with a RUNTIME opcode this format lacks."""
        used = set(int(op) for op in program.code[:, 0]) if program.n_ops else set()
        missing = sorted(op for op in used if O.IS_RUNTIME[op] and op not in self.opcodes)
        if missing:
            k = int(np.nonzero(program.code[:, 0] == missing[0])[0][0])
            path, line = program.lines[int(program.code[k, 6])]
            raise ConfigError(
                "arith", f"a format whose runtime has {O.NAMES[missing[0]]} (the program uses it "
                f"at {path}:{line}); {self.name} has "
                f"{', '.join(O.NAMES[o] for o in sorted(self.opcodes))}", self.name)
        caps = getattr(program, "capabilities", frozenset())
        if not set(caps) <= set(self.capabilities):
            raise ConfigError("arith", f"a format with {sorted(caps)} (the program was traced "
                                       f"for them)", self.name)

    # -- the 68000 form (code generation) -------------------------------------
    def call_statements(self) -> dict:
        """``{opcode: "instr; instr; ..."}``: the statement around each runtime call."""
        raise ConfigError("arith", "a format with a 68000 runtime (this one runs on the host)",
                          self.name)

    def runtime_sources(self) -> list:
        """The runtime to link with a compiled step: paths or (name, text) pairs."""
        raise ConfigError("arith", "a format with a 68000 runtime (this one runs on the host)",
                          self.name)

    @property
    def has_68000_form(self) -> bool:
        return type(self).call_statements is not NumberFormat.call_statements

    # -- identity --------------------------------------------------------------
    def words(self, n: int) -> np.ndarray:
        return np.zeros(n, self.word_dtype)

    @property
    def jit_key(self) -> str:
        """Names this format's specialised executor in numba's cache: its name and the hash of
        the source of its kernel's module (a changed kernel gets a fresh compilation)."""
        h = hashlib.sha256(self.name.encode())
        for fn in (self.real_op, self.value):
            try:
                h.update(inspect.getsource(inspect.getmodule(fn.py_func)).encode())
            except (OSError, TypeError, AttributeError):
                h.update(repr(fn).encode())
        return f"{self.name}-{h.hexdigest()[:12]}"

    def __repr__(self):
        return f"<number format {self.name!r}: {self.description}>"


class WordFormat(NumberFormat):
    """A format of 32-bit words with a codec module (``encode``/``decode`` of arrays) and a
    costs module (``load_table()``, jitted ``wcet(table, op)``): FFP and ieee32."""
    codec = None
    costs = None

    def encode(self, x):
        return np.asarray(self.codec.encode(np.asarray(x, dtype=np.float64)), dtype=np.int64)

    def decode(self, w):
        return np.asarray(self.codec.decode(np.asarray(w, dtype=np.int64)), dtype=np.float64)

    def prepare(self, program=None):
        """The costs module's table in ``program``'s code profile (none given: gcc)."""
        from emulator.costs import profiles
        return self.costs.load_table(profile=profiles.of_program(program)
                                     if program is not None else None)

    def wcet(self, table, op):
        return int(self.costs.wcet(table, op))
