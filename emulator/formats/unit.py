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

The optional hooks, each with a default, through which the tools reach a format
(none of them tests a format's name):

- wait states: :meth:`NumberFormat.with_wait_states` (:attr:`~NumberFormat.prices_wait_states`,
  :attr:`~NumberFormat.bus_model`);
- a scaling per value: :meth:`~NumberFormat.propose`, :meth:`~NumberFormat.with_scaling`
  (:attr:`~NumberFormat.proposes_scaling`);
- its own command-line options: :meth:`~NumberFormat.add_options`,
  :meth:`~NumberFormat.options_given`, :meth:`~NumberFormat.from_options`;
- configurations named on their own: :meth:`~NumberFormat.variants`;
- what ``smc68k calibrate`` and ``smc68k bus-counts`` measure for it:
  :meth:`~NumberFormat.calibrations` (:class:`Calibration`),
  :meth:`~NumberFormat.bus_calibrations`;
- how a table names it: :attr:`~NumberFormat.label`; what its runtime is built from:
  :attr:`~NumberFormat.runtime_needs`.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib
import inspect
from pathlib import Path
from typing import Callable

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.program import C_LINE, C_OP
from smc68k.emulator.errors import ConfigError

__all__ = ["FLAGS", "OVERFLOW", "UNDERFLOW", "INVALID", "DIVZERO", "N_FLAGS", "NumberFormat",
           "WordFormat", "Calibration", "flag_names", "resolve"]

# exception events, bit i of a kernel's ``flags``
FLAGS = ("overflow", "underflow", "invalid", "divzero")
OVERFLOW, UNDERFLOW, INVALID, DIVZERO = (1 << i for i in range(len(FLAGS)))
N_FLAGS = len(FLAGS)


def flag_names(flags: int) -> list:
    """The event names set in ``flags``."""
    return [name for i, name in enumerate(FLAGS) if flags >> i & 1]


def resolve(function):
    """A function given as itself, or named ``"module:function"`` and imported now.

    A built-in unit names the measuring code of :mod:`emulator.calibration` this way: that
    code sits above the formats (it runs them on the ISS), so a unit names it and the tool
    that measures imports it.
    """
    if callable(function):
        return function
    module, _, name = function.partition(":")
    return getattr(importlib.import_module(module), name)


@dataclasses.dataclass(frozen=True)
class Calibration:
    """A cost table a format's model reads, measured on the instruction-level 68000 by
    ``smc68k calibrate`` (:meth:`NumberFormat.calibrations`).

    Parameters
    ----------
    path : Path
        The table's read-only default in the package (``calibrate --package`` writes it);
        its file name names the table (``calibrate --only NAME``, ``--out DIR/NAME``).
    profile : str
        The code profile whose texts it measures (emulator.costs.profiles: ``gcc``,
        ``pascal``; ``calibrate --code``).
    measure : callable or str
        ``measure(log=print, **arguments, **options) -> dict``, the table as a JSON
        document; or its name, ``"module:function"`` (:func:`resolve`).
    arguments : dict
        Keyword arguments ``measure`` is always given (a table per code profile: the
        profile); none by default.
    options : tuple of str
        The settings of ``smc68k calibrate`` that ``measure`` also takes by keyword
        (``samples``, ``seed``, ``search``); none by default.
    """

    path: Path
    profile: str
    measure: Callable[..., dict] | str
    arguments: dict = dataclasses.field(default_factory=dict)
    options: tuple = ()

    @property
    def name(self) -> str:
        """The table's file name."""
        return Path(self.path).name

    def run(self, log=print, **settings) -> dict:
        """The table, measured.

        Parameters
        ----------
        log : callable
            Where progress lines go.
        **settings
            calibrate's settings; those named in :attr:`options` are passed on.

        Returns
        -------
        dict
            The table as a JSON document.
        """
        taken = {k: settings[k] for k in self.options}
        return resolve(self.measure)(log=log, **self.arguments, **taken)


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
    runtime_needs: tuple = ()      # parts of the cross toolchain its runtime is built from
    bus_model: str = ""            # how wait states are priced, for a report's notes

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
        from smc68k.emulator.costs import inline, profiles
        if not self.timed:
            return np.zeros((O.N_OPCODES, inline.MAX_PATHS), np.int64)
        return inline.load_paths(profile=profiles.of_program(program) if program is not None
                                 else None)

    def op_wcet(self, program, table=None) -> np.ndarray:
        """Static worst-case clocks of each operation of ``program`` (int64 per row)."""
        ops = program.code[:, C_OP]
        if not self.timed:
            return np.zeros(len(ops), np.int64)
        table = self.prepare(program) if table is None else table
        from smc68k.emulator.costs import inline, profiles
        out = inline.worst_paths(program.code, self.inline_cost(program))   # the slowest path
        runtime = O.IS_RUNTIME[ops]
        out[runtime] = [self.wcet(table, int(op)) for op in ops[runtime]]
        return out + profiles.frame_cycles(program)      # the procedures' entries and exits

    def with_wait_states(self, table, wait_states: int, program=None) -> np.ndarray:
        """``table`` (from :meth:`prepare`) for a board whose memory adds ``wait_states``
        clocks to every bus cycle.

        Parameters
        ----------
        table : ndarray
            What :meth:`prepare` made for ``program``.
        wait_states : int
            Clocks added per bus cycle (emulator.overheads).
        program : Program, optional
            The program of ``table`` (its code profile; a format with a statement per
            operation prices each one).

        Returns
        -------
        ndarray
            The table :attr:`real_op` prices the board's operations from.

        Raises
        ------
        ConfigError
            By default: the format has no bus-cycle model (:attr:`prices_wait_states`).
        """
        raise ConfigError("wait_states", f"0 with --arith {self.name} (its unit has no "
                                         "bus-cycle model, with_wait_states)", wait_states)

    @property
    def prices_wait_states(self) -> bool:
        """True when the unit has a bus-cycle model (overrides :meth:`with_wait_states`)."""
        return type(self).with_wait_states is not NumberFormat.with_wait_states

    def wants_ranges(self, program) -> bool:
        """True when :meth:`prepare` needs ``program`` to carry its slots' ranges (from a
        range-logged float64 run: hostsim.scaling supplies them); False by default."""
        return False

    @property
    def label(self) -> str:
        """How a table names this format (:attr:`display`, else its name)."""
        return type(self).display or self.name

    display: str = ""

    def variants(self) -> dict:
        """Configurations of this format that a study or a table names on their own.

        Returns
        -------
        dict
            ``{name: unit}`` (fixed point: ``fixed16``, ``fixed32``); none by default.
            The same units each call, so that their prepared tables are kept.
        """
        return {}

    # -- a scaling per value ----------------------------------------------------
    def propose(self, program, max_abs, proved=False, words=None):
        """A scaling of ``program`` from its real slots' largest magnitudes.

        Parameters
        ----------
        program : Program
            The traced program (its real slots).
        max_abs : ndarray
            Each real slot's largest magnitude (a range-logged float64 run).
        proved : bool or array of bool
            The magnitudes are proved bounds (emulator.analysis.static_ranges, with the
            round-off added), for every slot or per slot: no margin, and those values'
            code need not check for overflow.
        words : sequence of int, optional
            Each slot's word length, where the format has a choice (a search's).

        Returns
        -------
        object
            The format's scaling, for :meth:`with_scaling`.

        Raises
        ------
        ConfigError
            By default: the format has no scaling per value (:attr:`proposes_scaling`).
        """
        raise ConfigError("arith", "a format with a scaling per value (fixed)", self.name)

    def with_scaling(self, scaling) -> "NumberFormat":
        """This format with ``scaling`` (from :meth:`propose`); by default a ConfigError."""
        raise ConfigError("arith", "a format with a scaling per value (fixed)", self.name)

    @property
    def proposes_scaling(self) -> bool:
        """True when the unit has a scaling per value to propose (overrides :meth:`propose`):
        the formats ``smc68k scale`` works for."""
        return type(self).propose is not NumberFormat.propose

    def value_formats(self, program):
        """Each real slot's format as a run's report shows it (``[{"slot", "name", "kind",
        "word_bits", "frac_bits", "rounding", "overflow"}]``), for a format with one per
        value; None, the default, for a format with one for every value."""
        return None

    def local_errors(self, program):
        """This format's own error per operation of ``program``, for the round-off bound
        against float64 (:class:`emulator.analysis.roundoff.LocalErrors`); None, the
        default, where the format has no such model."""
        return None

    # -- its own command-line options ---------------------------------------------
    def add_options(self, parser) -> None:
        """Add this format's own options to ``parser``; none by default.

        Parameters
        ----------
        parser : argparse.ArgumentParser or argument group
            The command's parser; the unit adds a group of its own.
        """

    def options_given(self, args) -> tuple:
        """The options of :meth:`add_options` that ``args`` sets away from their defaults.

        Parameters
        ----------
        args : argparse.Namespace
            Parsed options (a command that did not offer this format's options has none).

        Returns
        -------
        tuple of str
            The option strings (``--word-bits``), in the order the unit lists them; empty
            by default.
        """
        return ()

    def from_options(self, args) -> "NumberFormat":
        """This format as the options of :meth:`add_options` in ``args`` configure it.

        Parameters
        ----------
        args : argparse.Namespace
            Parsed options.

        Returns
        -------
        NumberFormat
            A unit built from the options (this unit by default).
        """
        return self

    # -- what smc68k calibrate and tools.calibration.bus_counts measure for it -------------------
    def calibrations(self) -> tuple:
        """The cost tables this unit's model reads that ``smc68k calibrate`` measures.

        Returns
        -------
        tuple of Calibration
            One per table (:class:`Calibration`: file, code profile, the function that
            measures it); none by default.
        """
        return ()

    def bus_calibrations(self, profile) -> dict:
        """The parts of emulator/costs/bus_counts.json this unit's wait-state model reads,
        for code ``profile`` (``smc68k bus-counts`` measures them).

        Parameters
        ----------
        profile : CodeProfile
            The code profile (emulator.costs.profiles): the gcc one's parts are stored
            at the file's top level, the others' under ``profiles``.

        Returns
        -------
        dict
            ``{key: measure}``: ``measure(profile)`` gives the counts stored under ``key``
            (a function, or its name ``"module:function"``: :func:`resolve`); none by
            default.
        """
        return {}

    # -- what programs may use ------------------------------------------------
    def check(self, program) -> None:
        """Refuse, before any run, a program with a RUNTIME opcode this format lacks."""
        used = set(int(op) for op in program.code[:, C_OP]) if program.n_ops else set()
        missing = sorted(op for op in used if O.IS_RUNTIME[op] and op not in self.opcodes)
        if missing:
            k = int(np.nonzero(program.code[:, C_OP] == missing[0])[0][0])
            path, line = program.lines[int(program.code[k, C_LINE])]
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
        return _jit_key(self.name, self.real_op, self.value)

    def __repr__(self):
        return f"<number format {self.name!r}: {self.description}>"


@functools.lru_cache(maxsize=256)
def _jit_key(name: str, real_op, value) -> str:
    """:attr:`NumberFormat.jit_key` of a name and its kernels, read once per process (their
    modules' source does not change under a running process; every run asks)."""
    h = hashlib.sha256(name.encode())
    for fn in (real_op, value):
        try:
            h.update(inspect.getsource(inspect.getmodule(fn.py_func)).encode())
        except (OSError, TypeError, AttributeError):
            h.update(repr(fn).encode())
    return f"{name}-{h.hexdigest()[:12]}"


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
        from smc68k.emulator.costs import profiles
        return self.costs.load_table(profile=profiles.of_program(program)
                                     if program is not None else None)

    def wcet(self, table, op):
        return int(self.costs.wcet(table, op))
