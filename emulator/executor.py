"""The executor: runs a traced program for one sample in a number format, counting 68000 cycles.

``executor_for(fmt)`` gives the kernel compiled for one format unit
(:mod:`emulator.step_kernel`, specialised by :func:`emulator.jitcache.specialize`):
``execute(table, code, rw, iv, inline_cost, acc) -> cycles``.  :class:`Machine`
bundles everything one run of a program needs (the format, its prepared table,
the slots, the accumulators) and is what ``evaluate``, ``run_steps``, the
closed loop and verify-step use.
"""
from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.formats.unit import FLAGS, N_FLAGS, NumberFormat
from smc68k.emulator.jitcache import specialize

__all__ = ["Accumulators", "new_accumulators", "executor_for", "Machine", "machine"]

Accumulators = namedtuple("Accumulators", [
    "op_sum", "op_min", "op_max",      # clocks per operation over the steps run
    "op_flags",                        # exception events per (operation, FLAGS bit)
    "real_lo", "real_hi", "int_lo", "int_hi"])
Accumulators.__doc__ = """What the executor adds up over the steps it runs (numpy arrays)."""


def new_accumulators(n_ops: int, n_real: int = 0, n_int: int = 0):
    """Fresh :class:`Accumulators` for a program of ``n_ops`` operations and its slots (the
    slot ranges are filled only by the executor copy that logs them: ``executor_for``)."""
    big = np.iinfo(np.int64).max
    return Accumulators(np.zeros(n_ops, np.int64), np.full(n_ops, big, np.int64),
                        np.zeros(n_ops, np.int64), np.zeros((n_ops, N_FLAGS), np.int64),
                        np.full(n_real, np.inf), np.full(n_real, -np.inf),
                        np.full(n_int, big, np.int64), np.full(n_int, -big - 1, np.int64))


def executor_for(fmt, ranges: bool = False):
    """The module holding ``execute`` compiled for format ``fmt`` (a name or a unit);
    ``ranges``: the copy that logs every slot's range (a run with range logging)."""
    unit = formats.get(fmt)
    zero = np.zeros(1, unit.word_dtype)[0]
    return specialize("smc68k.emulator.step_kernel",
                      {"real_op": unit.real_op, "value": unit.value, "ZERO": zero,
                       "LOG_RANGES": bool(ranges)},
                      unit.jit_key + ("-ranges" if ranges else ""))


@dataclass
class Machine:
    """One program loaded into the emulated board in one number format.

    ``rw``/``iv`` are the slots (at power-up after :func:`machine`); ``step()`` runs the
    program once and returns its clocks.
    """
    unit: NumberFormat
    program: object
    table: np.ndarray
    code: np.ndarray
    rw: np.ndarray
    iv: np.ndarray
    inline_cost: np.ndarray
    acc: Accumulators
    kernel: object

    def copy(self) -> "Machine":
        """A machine for another run: slots and accumulators of its own, as they are now;
        the program, table, code and costs shared (a run only reads them)."""
        acc = type(self.acc)(*(a.copy() for a in self.acc))
        return Machine(self.unit, self.program, self.table, self.code, self.rw.copy(),
                       self.iv.copy(), self.inline_cost, acc, self.kernel)

    def step(self) -> int:
        return int(self.kernel.execute(self.table, self.code, self.rw, self.iv,
                                       self.inline_cost, self.acc))

    def reals(self, slots) -> np.ndarray:
        """The values of real ``slots`` now (decoded)."""
        slots = np.asarray(slots, np.int64)
        return np.asarray(self.unit.decode_slots(self.table, slots, self.rw[slots]), dtype=float)

    def exceptions(self) -> dict:
        """Exception events so far, per name (every name of :data:`FLAGS`)."""
        totals = self.acc.op_flags.sum(axis=0)
        return {name: int(totals[i]) for i, name in enumerate(FLAGS)}


def initial_words(unit: NumberFormat, program, table=None) -> np.ndarray:
    """The real slots at power-up: the program's initial values encoded in ``unit``."""
    rw = np.zeros(len(program.real_init), unit.word_dtype)
    if len(rw):
        table = unit.prepare(program) if table is None else table
        rw[:] = unit.encode_slots(table, np.arange(len(rw)), program.real_init)
    return rw


def machine(program, fmt, ranges: bool = False) -> Machine:
    """``program`` loaded in format ``fmt`` (checked: its opcodes must be the format's)."""
    unit = formats.get(fmt)
    unit.check(program)
    acc = new_accumulators(program.n_ops, len(program.real_init), len(program.int_init))
    table = unit.prepare(program)
    from smc68k.emulator.costs import profiles      # the code profile: its tables and frame clocks
    return Machine(unit, program, table, profiles.machine_code(program, unit.timed),
                   initial_words(unit, program, table), program.int_init.copy(),
                   unit.inline_cost(program),
                   acc, executor_for(unit, ranges))


__all__ += ["initial_words"]
