"""Fixed-point scaling from range logs: float64 runs over scenarios, a proposal, its report.

:func:`range_logs` runs the closed loop in float64 with range logging over a set
of scenarios (default: the configured experiment with and without the 2-kg
load; a user adds disturbances, gains, ... as Scenario overrides) and keeps each
real slot's largest magnitude.  :func:`propose_scaling` asks the format unit to turn
that into its scaling (``unit.propose``: for the fixed format a word and fraction
length per value, emulator.formats.fixed.scaling says how).  :func:`report` runs the fixed
format with it, closed loop (overflows per value) and open loop on the float64
run's port readings (each value's error against float64 on the same readings,
and the D/A codes), and gives the JSON document ``smc68k scale`` writes.
(:func:`hostsim.simulate.range_logs` and :mod:`hostsim.ranges` give the range logs,
which ``simulate`` itself attaches for a format that asks for them.)
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from smc68k.emulator.executor import machine
from smc68k.hostsim.ranges import DEFAULT_PAYLOADS, REFERENCE, scenario_configs
from smc68k.hostsim.simulate import range_logs, simulate
from smc68k.emulator.program import C_DST

__all__ = ["DEFAULT_PAYLOADS", "scenario_configs", "range_logs", "propose_scaling",
           "open_loop_errors", "open_loop_inputs", "logged_ranges", "report",
           "overflows_by_value"]

def propose_scaling(cfg, unit, extra=()):
    """``(scaling, program, max_abs, traces)``: ``unit``'s proposal (``unit.propose``) from
    the float64 runs of :func:`scenario_configs`."""
    program, max_abs, traces = range_logs(scenario_configs(cfg, extra))
    return unit.propose(program, max_abs), program, max_abs, traces


def open_loop_errors(program, unit, inputs: dict):
    """Per real slot the largest |fixed - float64| over the steps, and both formats' D/A codes.

    ``inputs``: ``{input name: one reading per step}`` (a float64 trace's ports).
    """
    ms = [machine(program, u) for u in (REFERENCE, unit)]
    n = len(next(iter(inputs.values())))
    slots = np.arange(len(program.real_init))
    err = np.zeros(len(slots))
    codes = [{name: np.zeros(n, np.int64) for name in program.outputs} for _ in ms]
    for k in range(n):
        vals = []
        for m, out in zip(ms, codes):
            for name, values in inputs.items():
                m.iv[program.inputs[name]] = int(values[k])
            if k == 0:
                program.power_up(m.iv)
            m.step()
            for name, slot in program.outputs.items():
                out[name][k] = m.iv[slot]
            vals.append(m.reals(slots))
        err = np.maximum(err, np.abs(vals[1] - vals[0]))
    return err, codes[0], codes[1], ms[1]


def open_loop_inputs(trace, program):
    """``{input name: one reading per step}`` of a float64 ``trace``, for
    :func:`open_loop_errors`."""
    names = {"encoder1": trace.counts[:, 0], "encoder2": trace.counts[:, 1], "tick": trace.ticks}
    return {name: names[name] for name in program.inputs}


def logged_ranges(traces):
    """Each real slot's ``(lo, hi)`` over the range-logged runs ``traces``."""
    lo = np.min([t.program.real_range[:, 0] for t in traces], axis=0)
    hi = np.max([t.program.real_range[:, 1] for t in traces], axis=0)
    return lo, hi


def report(cfg, unit, scaling, program, max_abs, traces, analysis=None, bound=None) -> dict:
    """The proposal as JSON: per value its name, ranges, format; after fixed runs its overflows
    (closed loop, per scenario, summed) and its error against float64 on the same readings.

    ``analysis`` (hostsim.proved_scaling.StaticAnalysis) adds each value's proved range
    (or the reason it has none) and the bits between logged and proved magnitude;
    ``bound`` (emulator.analysis.roundoff.RoundoffBound) each value's round-off bound and,
    at the top, the D/A codes' (``dac_error_bound_codes``).
    """
    overflows = np.zeros(len(program.real_init), np.int64)
    runs = []
    for c, ref in zip(scenario_configs(cfg), traces):
        tr = simulate(replace(c, scenario=replace(c.scenario, arith=unit)))
        per_op = tr.op_flags[:, 0]
        for k in np.nonzero(per_op)[0]:
            overflows[int(program.code[k, C_DST])] += int(per_op[k])
        err, c64, cfx, _ = open_loop_errors(program, unit, open_loop_inputs(ref, program))
        dac = max(int(np.abs(cfx[n] - c64[n]).max()) for n in program.outputs)
        runs.append({"payload_kg": c.scenario.payload_kg, "status": tr.status,
                     "overflows": int(tr.op_flags[:, 0].sum()),
                     "max_abs_dac_delta": dac,
                     "tracking_rms_rad": _rms(tr), "float64_tracking_rms_rad": _rms(ref),
                     "max_abs_error_rad": float(np.abs(tr.error).max()),
                     "_err": err})
    err = np.max([r.pop("_err") for r in runs], axis=0)
    lo, hi = logged_ranges(traces)
    rnd, ovf, sat = unit.value_modes(scaling)
    values = []
    for s in range(len(program.real_init)):
        v = {"slot": s, "name": program.slot_name("real", s), "kind": program.real_kind[s],
             "line": program.where(program.real_line[s]),
             "max_abs": float(max_abs[s]), "logged_range": [float(lo[s]), float(hi[s])],
             "word_bits": int(scaling.words[s]), "frac_bits": int(scaling.frac[s]),
             "lsb": 2.0 ** -int(scaling.frac[s]), "rounding": rnd[s], "overflow": ovf[s],
             "saturates": bool(sat[s]), "why": scaling.why[s] if scaling.why else "",
             "overflows": int(overflows[s]), "max_error": float(err[s]),
             "contribution": None}
        if analysis is not None:
            r = analysis.ranges
            if r.proved()[s]:
                v["proved_range"] = [float(r.real_lo[s]), float(r.real_hi[s])]
                v["unproved_reason"] = None
                m = float(max(abs(lo[s]), abs(hi[s])))
                v["margin_bits"] = (float(np.log2(r.max_abs()[s] / m)) if m > 0
                                    and r.max_abs()[s] > 0 else 0.0)
            else:
                v["proved_range"], v["unproved_reason"] = None, r.reason[s]
                v["margin_bits"] = None
        if bound is not None:
            b = float(bound.real[s])
            v["error_bound"] = b if np.isfinite(b) else None
        values.append(v)
    doc = {"format": unit.description, "scaling": scaling.to_json(), "runs": runs,
           "overflows": int(overflows.sum()), "values": values}
    if analysis is not None:
        doc["input_bounds"] = list(analysis.bounds.notes)
        doc["proved_share"] = analysis.proved_share
        doc["logged_inside_proved"] = bool(analysis.ranges.holds(lo, hi).all())
    if bound is not None:
        d = bound.dac_codes
        doc["dac_error_bound_codes"] = int(d) if np.isfinite(d) else None
        doc["dac_error_bound_reason"] = (None if np.isfinite(d) else
                                         next((r for r in bound.reason if r), "unbounded"))
    return doc


def _rms(trace):
    keep = trace.t >= trace.meta["transient_s"]
    e = trace.error[keep] if keep.any() else trace.error
    return [float(x) for x in np.sqrt(np.mean(e ** 2, axis=0))]


def overflows_by_value(trace) -> dict:
    """``{value name: overflow events}`` of a run (the value each overflowing operation writes)."""
    return trace.events_by_value("overflow")
