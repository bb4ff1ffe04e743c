"""Board overheads around the control step: bus wait states, the timer interrupt, data logging.

Each is a :class:`~emulator.peripherals.BoardConfig` field, priced by the project's
68000 timing model (emulator.iss.timing) from a 68000 text and measured on the
instruction-level 68000 (``smc68k bus-counts`` stores the counts in
``emulator/costs/bus_counts.json``; tests/test_board_overheads.py runs the texts):

- ``wait_states`` (0..15): every bus cycle ``k`` clocks late; each operation costs its
  clocks plus ``k`` times its bus cycles (:func:`apply_wait_states`: the inline table, the
  format's table and the pascal profile's frames, each code profile's counts measured;
  FFP's routines by ffp/bus.py).
- ``interrupt``: the step runs in the timer's interrupt handler, the EPROM's (emulator.handler:
  the texts emulator/rom/build.py links, priced here piece by piece).  Exception processing
  is Table 8-14's interrupt entry, 44(5/3), taking the acknowledge as one 4-clock bus
  cycle that returns the vector (a vectored interrupt; an autovector through VPA* would
  add the E-clock synchronisation, 10 to 18 clocks more, not modelled); then
  :data:`ISR_ENTRY` (save the registers the step changes, clear the timer's flag) and,
  after the step, :data:`ISR_EXIT` (restore, ``RTE``).  The registers: D0, D1 (the
  statements' operands) and A0, A1 (scratch of both runtimes, which keep every other
  register); the interrupted background loop may hold anything in them.
- ``logging`` (values per sample, 0 = off): after the D/A write the step stores that many
  32-bit values (default: the paper's plotted probes) to a RAM ring buffer of
  :data:`LOG_BYTES` (:func:`logging_text`); the wrap branch is taken once per buffer.

In the loop (:func:`loop_overheads`, hostsim/loop_kernel.py) the handler runs as the ISS
runs the EPROM: the interrupt taken at the background loop's first ``BRA.S`` boundary at or
after the tick, exception processing, the handler's entry, port reads and (first sample)
power-up latches, ``JSR``, the step, ``RTS`` and the D/A1 store, the D/A2 store (each joint's
voltage changes at the end of its own store), logging, exit.  A sample's ``cycles`` is all
of it from the interrupt's acceptance to ``RTE`` (the wait for the ``BRA.S`` boundary not
included; the worst case counts it).
"""
from __future__ import annotations

import numpy as np

from smc68k.emulator import formats, ops
from smc68k.emulator.program import C_OP
from smc68k.emulator.costs import bus_counts, inline, profiles
from smc68k.emulator.errors import ConfigError

__all__ = ["ISR_ENTRY", "ISR_EXIT", "ISR_REGISTERS", "LOG_BYTES", "LOG_PROBES", "logging_text",
           "apply_wait_states", "op_wcet", "interrupt_cycles", "logging_cycles", "step_overhead",
           "loop_overheads", "handler_cycles", "sample_overheads", "describe"]

ISR_REGISTERS = "d0-d1/a0-a1"
ISR_ENTRY = f"movem.l {ISR_REGISTERS},-(sp); move.b #1,timer_tsr"
ISR_EXIT = f"movem.l (sp)+,{ISR_REGISTERS}; rte"
LOG_BYTES = 32768
LOG_PROBES = ("e1", "e2", "u1", "u2", "s1", "s2")   # the paper's plotted responses


def logging_text(n: int) -> str:
    """The logging statement for ``n`` values (``log_v0`` ... are their variables)."""
    body = ["movea.l log_ptr,a0"] + [f"move.l log_v{i},(a0)+" for i in range(n)]
    return "; ".join(body + ["cmpa.l #log_end,a0", "bcs.s 1f", "lea log_buf,a0",
                             "1: move.l a0,log_ptr"])


def _table() -> dict:
    return bus_counts.load()["overheads"]


def _price(entry, ws):
    return entry["clocks"] + ws * entry["bus"]


_ENTRY, _EXIT = ("exception", "isr_entry"), ("isr_exit",)


def interrupt_cycles(ws: int = 0, parts=_ENTRY + _EXIT) -> int:
    """Clocks of interrupt entry, handler entry and exit around one step at ``ws``
    (``parts``: the entries of the table to add)."""
    t = _table()
    return sum(_price(t[k], ws) for k in parts)


def logging_cycles(n: int, ws: int = 0, wrap: bool = False) -> int:
    """Clocks of logging ``n`` values at ``ws`` wait states (``wrap``: the buffer wraps)."""
    if n == 0:
        return 0
    t = _table()
    return (_price(t["log_head"], ws) + n * _price(t["log_value"], ws)
            + _price(t["log_wrap" if wrap else "log_nowrap"], ws))


def handler_cycles(board, program) -> dict:
    """Clocks of the EPROM handler's parts around ``program``'s step at the board's wait
    states (emulator.handler's pieces; ``program`` gives the inputs read, the latches and
    the code profile): ``pre``/``pre_first`` from the interrupt's acceptance to the step's
    first instruction (later samples / the first, with the latches), ``clear`` to the
    timer flag's clear, ``dac1`` from the step's final ``RTS`` to the end of the D/A1
    store, ``dac2`` from there to the end of D/A2's, ``exit`` from there to the end of
    ``RTE``, ``idle`` one ``BRA.S`` of the background loop and ``idle_start`` the clock
    start-up reaches it, counted from the timer's first tick."""
    t, ws = _table(), board.wait_states
    h = t["handler"]
    piece = lambda k: _price(h[k], ws)  # noqa: E731
    clear = _price(t["exception"], ws) + _price(t["isr_entry"], ws)
    structured = profiles.of_program(program).structured
    ins = program.inputs
    pre = (clear + (piece("isr_a5_save") if structured else 0)
           + sum(piece("encoder_read") for k in ("encoder1", "encoder2") if k in ins)
           + (piece("tick_read") if "tick" in ins else 0) + piece("call"))
    first = pre
    if program.latches:
        key = lambda bits: f"latch_sign_{bits}" if bits else "latch_copy"  # noqa: E731
        if any(key(b) not in h for _, b in program.latches.values()):
            raise ConfigError("encoder_bits", "1..31 with --interrupt on (the handler's "
                                              "latches)", board.encoder_bits)
        first += piece("latch_first") + sum(piece(key(b)) for _, b in program.latches.values())
        pre += piece("latch_after")
    return {"pre": pre, "pre_first": first, "clear": clear,
            "dac1": piece("return") + piece("dac_store"), "dac2": piece("dac_store"),
            "exit": (piece("isr_a5_restore") if structured else 0) + _price(t["isr_exit"], ws),
            "idle": piece("idle"), "idle_start": piece("startup_tail") - board.budget_cycles}


def step_overhead(board, steps: int | None = None, program=None) -> dict:
    """The board's overhead per step: ``worst`` and ``mean`` over ``steps`` samples
    (default: one turn of the ring buffer, which wraps every ``LOG_BYTES // (4 n)``
    samples) and its parts; ``in_cycles``: the loop adds them to a sample's cycles (but
    the wait for the idle loop's ``BRA.S`` boundary, ``idle_wait``, which the worst case
    counts: a tick one clock after a boundary).  ``program``: the step's, when the
    interrupt is on (:func:`handler_cycles`)."""
    o = [int(v) for v in loop_overheads(board, program)]
    entry, leave, log, wrap, depth, first, _clear, dac1, dac2, idle, _ = o
    k = steps or depth or 1
    irq = entry + dac1 + dac2 + leave
    irq_first = first + dac1 + dac2 + leave
    per = sample_overheads(board, k, program)
    log_mean = float(per.mean()) - irq - (irq_first - irq) / k
    wait = idle - 1 if idle else 0
    return {"interrupt": irq_first, "idle_wait": wait, "logging_worst": log + wrap,
            "logging_mean": log_mean, "worst": wait + irq_first + log + wrap,
            "mean": float(per.mean()), "in_cycles": True}


def loop_overheads(board, program=None) -> tuple:
    """The loop kernel's overhead clocks (hostsim.loop.LoopBoard's last eleven fields):
    the handler's clocks before the step and after the D/A2 store (:func:`handler_cycles`
    ``pre`` and ``exit``), logging per sample, the extra of the sample whose logging wraps
    the buffer, the buffer's depth in samples (0: no logging); then ``pre_first``,
    ``clear``, ``dac1``, ``dac2``, ``idle`` (0: no interrupt) and ``idle_start``."""
    ws, n = board.wait_states, board.logging
    if board.interrupt:
        if program is None:
            raise ValueError("loop_overheads: the interrupt's handler needs the program")
        h = handler_cycles(board, program)
        irq = [h[k] for k in ("pre", "exit")]
        rest = [h[k] for k in ("pre_first", "clear", "dac1", "dac2", "idle", "idle_start")]
    else:
        irq, rest = [0, 0], [0] * 6
    log = logging_cycles(n, ws) if n else 0
    wrap = logging_cycles(n, ws, wrap=True) - log if n else 0
    depth = LOG_BYTES // (4 * n) if n else 0
    return tuple(np.int64(v) for v in (*irq, log, wrap, depth, *rest))


def sample_overheads(board, n: int, program=None) -> np.ndarray:
    """int64 overhead clocks of each of the first ``n`` samples, as the loop adds them to
    a sample's cycles (the same rule as hostsim/loop_kernel.py; the interrupt's handler
    priced for ``program``)."""
    entry, leave, log, wrap, depth, first, _c, dac1, dac2, _i, _s = (
        int(v) for v in loop_overheads(board, program))
    out = np.full(n, entry + dac1 + dac2 + leave + log, np.int64)
    if n:
        out[0] += first - entry
    if depth:
        out[depth - 1::depth] += wrap
    return out


def describe(board) -> str:
    """One line: the board overheads assumed."""
    irq = (f"on (the EPROM's handler: entry 44(5/3), MOVEM.L {ISR_REGISTERS}, port reads, "
           f"JSR/RTS, D/A stores, RTE)" if board.interrupt else "off")
    log = f"{board.logging} value(s) per sample" if board.logging else "off"
    return (f"board overheads: {board.wait_states} wait state(s); timer interrupt {irq}; "
            f"logging {log}")


def _priced_inline(unit, program, wait_states: int) -> np.ndarray:
    """The inline table of ``program``'s profile with each path's bus cycles at
    ``wait_states``."""
    paths = unit.inline_cost(program)
    bus = bus_counts.inline_bus(profiles.of_program(program))
    return np.where(paths >= 0, paths + wait_states * bus, paths)


def _frame_bus_cycles(program, wait_states: int) -> np.ndarray:
    """int64 clocks the wait states add to each operation's frame (pascal's procedures)."""
    code = profiles.of_program(program)
    if not code.structured:
        return np.zeros(program.n_ops, np.int64)
    return wait_states * profiles.frame_cycles(program, code, bus_counts.frame_bus(code))


def _in_words(names) -> str:
    """``a, b and c`` (at least one name)."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _check_priced(unit, wait_states: int) -> None:
    """ConfigError unless ``unit`` has a bus-cycle model (``prices_wait_states``), naming
    the registered formats that have one."""
    if not unit.prices_wait_states:
        priced = [n for n in formats.names() if formats.get(n).prices_wait_states]
        raise ConfigError("wait_states", f"0 with --arith {unit.name} (its unit has no "
                                         f"bus-cycle model, with_wait_states; "
                                         f"{_in_words(priced)} have one)", wait_states)


def op_wcet(unit, program, wait_states: int = 0) -> np.ndarray:
    """Static worst case per operation of ``program`` in ``unit`` at ``wait_states``."""
    if not wait_states or not unit.timed:
        return unit.op_wcet(program)
    _check_priced(unit, wait_states)
    table = unit.with_wait_states(unit.prepare(program), wait_states, program)
    out = unit.op_wcet(program, table)          # the runtime rows, frames at 0 wait states
    rows = ~ops.IS_RUNTIME[program.code[:, C_OP]]
    priced = inline.worst_paths(program.code, _priced_inline(unit, program, wait_states))
    out[rows] = (priced + profiles.frame_cycles(program))[rows]
    return out + _frame_bus_cycles(program, wait_states)


def apply_wait_states(m, wait_states: int) -> None:
    """Price machine ``m`` (emulator.executor.Machine) for a board with ``wait_states``:
    the runtime's table, the inline paths and (pascal) the frame column of its code."""
    if not wait_states or not m.unit.timed:
        return
    _check_priced(m.unit, wait_states)
    m.table = m.unit.with_wait_states(m.table, wait_states, m.program)
    m.inline_cost = _priced_inline(m.unit, m.program, wait_states)
    if profiles.of_program(m.program).structured:
        m.code = m.code.copy()
        m.code[:, profiles.C_FRAME] += _frame_bus_cycles(m.program, wait_states).astype(m.code.dtype)
