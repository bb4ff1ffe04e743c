"""Run a piece of firmware once on given REAL arguments, in any number format.

``evaluate(fn, args, arith)`` traces ``fn(fw, *args)`` with the arguments as RAM
reals, runs the program once through the executor and returns the decoded
results and the cycles it took: the same path the closed loop uses, for tests
and for users who want to emulate one routine.  ``run_steps`` runs a traced
firmware step on recorded port readings, open loop.
"""
from __future__ import annotations

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.executor import machine
from smc68k.emulator.program import Real, Tracer

__all__ = ["evaluate", "trace", "run_steps", "Real"]


def _flatten(x):
    if isinstance(x, (tuple, list)):
        for y in x:
            yield from _flatten(y)
    else:
        yield x


def trace(fn, n_args: int, capabilities=frozenset()):
    """(program, argument slots, result slots) of ``fn`` traced with ``n_args`` RAM reals."""
    fw = Tracer(capabilities=capabilities)
    args = [fw.state_real(0.0) for _ in range(n_args)]
    results = [fw.real(r) for r in _flatten(fn(fw, *args))]
    return fw.program(), [a.slot for a in args], [r.slot for r in results]


def evaluate(fn, args, arith="float64"):
    """(results as floats, cycles) of ``fn(fw, *args)`` computed in ``arith``."""
    unit = formats.get(arith)
    prog, arg_slots, res_slots = trace(fn, len(args), unit.capabilities)
    m = machine(prog, unit)
    if arg_slots:
        m.rw[arg_slots] = unit.encode_slots(m.table, arg_slots, np.asarray(args, dtype=float))
    cycles = m.step()
    return [float(v) for v in m.reals(res_slots)], cycles


def run_steps(program, arith, inputs: dict):
    """Run a traced firmware step on recorded port inputs, open loop.

    ``inputs``: ``{input name: array of one value per step}`` (e.g. ``encoder1``,
    ``encoder2``, ``tick`` from a trace).  Returns (outputs ``{name: int64 array}``,
    cycles per step): what the firmware in ``arith`` writes for exactly those readings.
    """
    m = machine(program, arith)
    n = len(next(iter(inputs.values())))
    outs = {name: np.zeros(n, np.int64) for name in program.outputs}
    cycles = np.zeros(n, np.int64)
    for k in range(n):
        for name, values in inputs.items():
            m.iv[program.inputs[name]] = int(values[k])
        if k == 0:
            program.power_up(m.iv)
        cycles[k] = m.step()
        for name, slot in program.outputs.items():
            outs[name][k] = m.iv[slot]
    return outs, cycles
