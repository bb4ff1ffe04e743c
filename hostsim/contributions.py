"""Each value's share of a fixed-point run's error: one value quantized at a time.

For every value of a scaled program (a copy group of real slots, which share one word:
emulator.formats.fixed.scaling.copy_groups) :func:`contributions` runs the closed loop
with that value alone in its fixed-point word, every other in float64
(:class:`emulator.analysis.quantized.Quantized`), over the scenarios (the experiment with
and without the load), and compares it with the all-float64 run: the growth of the
largest tracking error, the largest D/A code difference sample by sample, and the growth
of the chattering (mean |code change| per sample).  Every run, the reference too, takes
the same computation delay (the fixed run's mean step), so the difference is the value's
rounding alone.  The D/A codes are compared open loop, on the float64 runs' port
readings: in the closed loop a sliding-mode law's chattering makes any perturbation,
however small, change the codes sample by sample by hundreds, so the ranking is by the
open-loop codes, then by the RMS error.  A constant that its word holds exactly is left
out (it costs nothing).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.analysis.quantized import Quantized
from smc68k.emulator.formats.fixed.scaling import copy_groups
from smc68k.hostsim.ranges import scenario_configs
from smc68k.hostsim.scaling import open_loop_errors, open_loop_inputs
from smc68k.hostsim.simulate import simulate

__all__ = ["Contribution", "value_name", "values_of", "contributions", "closed_loop_effect"]


@dataclass(frozen=True)
class Contribution:
    """One value's effect on the closed loop when it alone is quantized.

    ``slots``: the real slots quantized together (a copy group); ``name`` and ``line``:
    the first one's firmware name and line; ``max_error_rad``: the largest |e| of the
    closed-loop runs (both joints, every scenario) minus float64's; ``rms_error_rad``:
    the same of the RMS error after the transient; ``dac_codes``: the largest |D/A code
    difference| from float64's step on the same port readings (open loop);
    ``chattering_codes``: the growth of the mean |code change| per sample.
    """
    slots: tuple
    name: str
    line: str
    word_bits: int
    frac_bits: int
    rounding: str
    max_error_rad: float
    rms_error_rad: float
    dac_codes: int
    chattering_codes: float

    def to_json(self) -> dict:
        return {"slots": list(self.slots), "name": self.name, "line": self.line,
                "word_bits": self.word_bits, "frac_bits": self.frac_bits,
                "rounding": self.rounding, "max_error_rad": self.max_error_rad,
                "rms_error_rad": self.rms_error_rad, "dac_codes": self.dac_codes,
                "chattering_codes": self.chattering_codes}


def value_name(program, s) -> tuple:
    """``(name, firmware line)`` of real slot ``s``: a constant by its value and the line of
    its first use."""
    if not program.real_is_const[s]:
        return program.slot_name("real", s), program.where(program.real_line[s])
    for k in range(program.n_ops):
        op, _, a, b, c = program.code[k, :5].tolist()
        kinds = O.SPECS[op].operands
        if any(kind == O.REAL and x == s for kind, x in zip(kinds, (a, b, c))):
            return (f"constant {program.real_init[s]:.6g}",
                    program.where(program.code[k, 6]))
    return f"constant {program.real_init[s]:.6g}", "-"


def values_of(program, scaling, rounding) -> list:
    """The values to quantize one at a time: ``[(slots, {slot: (w, f, rounding)})]``, one
    per copy group, without constants that their words hold exactly."""
    groups = {}
    for s, g in enumerate(copy_groups(program)):
        groups.setdefault(g, []).append(s)
    out = []
    for slots in groups.values():
        fmts = {s: (int(scaling.words[s]), int(scaling.frac[s]), rounding[s]) for s in slots}
        if all(program.real_is_const[s] for s in slots):
            x = np.asarray([program.real_init[s] for s in slots], float)
            alone = Quantized(fmts)
            q = alone.encode_slots(alone.prepare(program), slots, x)
            if np.array_equal(q, x):
                continue
        out.append((tuple(slots), fmts))
    return out


def _worst(summaries, key):
    return max(max(s[key]) for s in summaries)


def closed_loop_effect(cfgs, formats: dict, delay_s: float, refs, program):
    """The effect of quantizing ``formats`` (``{slot: (w, f, rounding)}``) alone: ``(max |e|
    growth, RMS e growth, chattering growth, D/A codes)``; the first three of closed-loop
    runs of ``cfgs`` with the fixed delay ``delay_s`` against float64's runs ``refs``, the
    last of ``program``'s step on those runs' port readings (open loop: the rounding's own
    effect on the codes, which the closed loop's chattering would hide)."""
    unit = Quantized(formats)
    runs = [simulate(replace(c, scenario=replace(c.scenario, arith=unit)), delay_s=delay_s)
            for c in cfgs]
    got = [t.summary() for t in runs]
    ref = [t.summary() for t in refs]
    codes = 0
    for r in refs:
        _, c64, cq, _ = open_loop_errors(program, unit, open_loop_inputs(r, program))
        codes = max(codes, max(int(np.abs(cq[n] - c64[n]).max()) for n in program.outputs))
    return (_worst(got, "max_error_rad_whole_run") - _worst(ref, "max_error_rad_whole_run"),
            _worst(got, "rms_error_rad") - _worst(ref, "rms_error_rad"),
            _worst(got, "chattering_codes") - _worst(ref, "chattering_codes"), codes)


def contributions(cfg, unit, scaling, program, delay_s: float, extra=(), mapper=map,
                  progress=None) -> list:
    """Every value's :class:`Contribution`, largest growth of max |e| first.

    Parameters
    ----------
    cfg : hostsim.config.Config
    unit : emulator.formats.fixed.unit.FixedFormat
        The fixed format (its rounding per value, with ``scaling``).
    scaling : Scaling
        The word and fraction lengths of ``program``'s values.
    program : Program
    delay_s : float
        The computation delay of every run (the fixed run's mean step, s).
    extra : sequence of dict
        More scenarios (Scenario overrides), as for the scaling's range logs.
    mapper : callable
        ``map`` (default) or a parallel one (a Dask client's, gathered), applied to
        :func:`closed_loop_effect` over the values.
    progress : callable, optional
        Called with (values done, values) as each value's effect arrives.
    """
    cfgs = scenario_configs(cfg, extra)
    rounding, _, _ = unit.value_modes(scaling)
    refs = [simulate(replace(c, scenario=replace(c.scenario, arith="float64")),
                     delay_s=delay_s) for c in cfgs]
    values = values_of(program, scaling, rounding)
    n = len(values)
    effects = []
    for effect in mapper(closed_loop_effect, [cfgs] * n, [f for _, f in values],
                         [delay_s] * n, [refs] * n, [program] * n):
        effects.append(effect)
        if progress is not None:
            progress(len(effects), n)
    out = []
    for (slots, fmts), (err, rms, chat, codes) in zip(values, effects):
        s = slots[0]
        w, f, r = fmts[s]
        name, line = value_name(program, s)
        out.append(Contribution(slots, name, line, w, f, r, float(err),
                                float(rms), int(codes), float(chat)))
    out.sort(key=lambda c: (-c.dac_codes, -c.rms_error_rad))
    return out
