"""The closed loop: the plant and the board, tied through counts, codes and time.

:func:`loop_for` gives the loop kernel (:mod:`hostsim.loop_kernel`) compiled for
one number format; the records below are its arguments, so the kernel takes a
few grouped values instead of dozens of positionals.  The whole run is numba:
no Python per sample (:func:`hostsim.simulate.simulate` calls it in chunks, to
show progress).
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from smc68k.emulator import overheads
from smc68k.emulator.executor import executor_for
from smc68k.emulator.formats import get as get_format
from smc68k.emulator.jitcache import specialize
from smc68k.hostsim.loop_kernel import (DELAY_FIXED, DELAY_OF, DIVERGED, DIVERGENCE_BOUND, FULL, IDLE, N,
                                        OK, OVERRUNS, OWN, PHASE, POWERED, TICK)

__all__ = ["MachineRec", "Ports", "World", "LoopBoard", "BOARD_FIELDS", "OVERHEAD_FIELDS",
           "Outputs", "LoopState", "Timing", "loop_for", "machine_rec", "ports_for", "loop_board",
           "new_outputs", "new_state", "OK", "DIVERGED", "FULL", "DIVERGENCE_BOUND", "OWN",
           "DELAY_OF", "DELAY_FIXED", "TICK", "N", "OVERRUNS", "PHASE", "POWERED", "IDLE"]

MachineRec = namedtuple("MachineRec", ["table", "code", "rw", "iv", "inline_cost", "acc"])
MachineRec.__doc__ = "The program loaded in one format (emulator.executor.Machine's arrays)."
Ports = namedtuple("Ports", ["enc_slot", "tick_slot", "dac_slot", "latch_dst", "latch_src",
                             "latch_bits", "real_probe", "int_probe"])
Ports.__doc__ = "Where the board's ports and the probes are in the program's slots."
World = namedtuple("World", ["plants", "phase_tick", "dist"])
World.__doc__ = ("The plant parameter vector per phase (from tick phase_tick[i] on), and the "
                 "disturbance u_r (2, 3).")
#: LoopBoard's board fields, and its overhead fields in the order of
#: :func:`emulator.overheads.loop_overheads`.
BOARD_FIELDS = ("home", "counts_per_rad", "dac_mid", "dac_volts", "period_s", "budget_cycles",
                "clock_hz", "substeps", "encoder_bits", "dac_offset_lsb", "dac_gain_error")
OVERHEAD_FIELDS = ("irq_entry", "irq_exit", "log_cycles", "log_wrap", "log_depth", "irq_first",
                   "irq_clear", "dac1_after", "dac2_after", "idle_bra", "idle_start")
LoopBoard = namedtuple("LoopBoard", BOARD_FIELDS + OVERHEAD_FIELDS)
LoopBoard.__doc__ = ("The board's scales and timing, the plant's RK4 substeps, the encoder "
                     "port's width and the D/A's offset (codes) and gain error; the board "
                     "overheads' clocks (emulator.overheads.loop_overheads: interrupt entry "
                     "and exit, logging per sample, the extra when its buffer wraps, every "
                     "log_depth samples; 0 when off), and the EPROM handler's timing: the entry of the "
                     "first sample (its latches), the timer flag's clear, D/A1's store after "
                     "the step, D/A2's after D/A1's, the idle loop's BRA.S (0: no interrupt) "
                     "and the clock start-up reaches it (emulator.overheads.handler_cycles).")
Outputs = namedtuple("Outputs", ["t", "ticks", "x", "counts", "codes", "cycles", "real_probes",
                                 "int_probes"])
Outputs.__doc__ = "One row per sample."
Timing = namedtuple("Timing", ["mode", "cycles", "machine", "ports"])
Timing.__doc__ = ("Whose cycles delay the D/A write (loop_kernel OWN, DELAY_OF, DELAY_FIXED): "
                  "the given cycles (DELAY_FIXED), or another format's program and its ports "
                  "(DELAY_OF; otherwise the run's own machine and ports, unused).")
LoopState = namedtuple("LoopState", ["x", "v", "x_prev", "counters"])
LoopState.__doc__ = ("Plant state, held D/A voltages, the state at the last sample, and the "
                     "counters, indexed by TICK, N (samples), OVERRUNS, PHASE, POWERED and IDLE "
                     "(the clock the handler's RTE returned to the idle loop).")


def loop_for(fmt, ranges: bool = False, timer=None):
    """The module holding ``closed_loop`` compiled for format ``fmt`` (``ranges``: with the
    executor that logs the slot ranges; ``timer``: the format whose program runs beside it
    for the computation delay, ``Timing.mode`` DELAY_OF)."""
    unit = get_format(fmt)
    own = executor_for(unit, ranges).execute
    key = unit.jit_key + ("-ranges" if ranges else "")
    if timer is None:
        return specialize("smc68k.hostsim.loop_kernel", {"execute": own, "execute_timer": own}, key)
    timer = get_format(timer)
    return specialize("smc68k.hostsim.loop_kernel",
                      {"execute": own, "execute_timer": executor_for(timer).execute},
                      f"{key}-timer-{timer.jit_key}")


def machine_rec(m) -> MachineRec:
    """The kernel's view of machine ``m`` (:class:`emulator.executor.Machine`): its arrays."""
    return MachineRec(m.table, m.code, m.rw, m.iv, m.inline_cost, m.acc)


def ports_for(m, real_probes=(), int_probes=()) -> Ports:
    """Where machine ``m``'s program has its ports and the named probes.

    Parameters
    ----------
    m : emulator.executor.Machine
        The loaded program; an input it does not read goes to a scratch slot appended to
        ``m.iv`` (so the kernel writes every port without a test).
    real_probes, int_probes : sequence of str
        The probes to record, real and integer, in their columns' order.

    Returns
    -------
    Ports
    """
    prog = m.program
    latches = list(prog.latches.items())
    scratch = len(m.iv)
    m.iv = np.concatenate([m.iv, np.zeros(1, np.int64)])

    def slot(name):
        return prog.inputs.get(name, scratch)

    return Ports(
        np.array([slot("encoder1"), slot("encoder2")], np.int64), np.int64(slot("tick")),
        np.array([prog.outputs["dac1"], prog.outputs["dac2"]], np.int64),
        np.array([d for d, _ in latches], np.int64), np.array([s for _, (s, _) in latches], np.int64),
        np.array([b for _, (_, b) in latches], np.int64),
        np.array([prog.probes[n][1] for n in real_probes], np.int64),
        np.array([prog.probes[n][1] for n in int_probes], np.int64))


def loop_board(board, home, substeps: int, program) -> LoopBoard:
    """The kernel's board record.

    Parameters
    ----------
    board : emulator.peripherals.BoardConfig
        Its scales, timing, encoder width and D/A errors.
    home : ndarray
        The joint angles at which the encoders read 0 (rad).
    substeps : int
        RK4 steps per sample period.
    program : Program
        The step the board runs (the interrupt handler's clocks depend on its inputs,
        latches and code profile: :func:`emulator.overheads.loop_overheads`).

    Returns
    -------
    LoopBoard
    """
    clocks = overheads.loop_overheads(board, program)
    return LoopBoard(
        home=home, counts_per_rad=float(board.counts_per_rad), dac_mid=np.int64(board.dac_mid),
        dac_volts=float(board.dac_volts), period_s=float(board.period_s),
        budget_cycles=np.int64(board.budget_cycles), clock_hz=float(board.clock_hz),
        substeps=np.int64(substeps), encoder_bits=np.int64(board.encoder_bits),
        dac_offset_lsb=float(board.dac_offset_lsb), dac_gain_error=float(board.dac_gain_error),
        **dict(zip(OVERHEAD_FIELDS, clocks, strict=True)))


def new_outputs(n_rows: int, n_real_probes: int, n_int_probes: int, word_dtype,
                n_state: int = 4) -> Outputs:
    """Empty rows; ``n_state``: the plant state's length (6 with the drive electrics)."""
    return Outputs(np.zeros(n_rows), np.zeros(n_rows, np.int64), np.zeros((n_rows, n_state)),
                   np.zeros((n_rows, 2), np.int64), np.zeros((n_rows, 2), np.int64),
                   np.zeros(n_rows, np.int64), np.zeros((n_rows, n_real_probes), word_dtype),
                   np.zeros((n_rows, n_int_probes), np.int64))


def new_state(x0, volts0) -> LoopState:
    """The state at power-up: plant state ``x0``, D/A voltages ``volts0``, counters at 0."""
    x = np.array(x0, dtype=np.float64)
    return LoopState(x, np.array(volts0, dtype=np.float64), x.copy(), np.zeros(6, np.int64))
