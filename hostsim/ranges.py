"""The float64 range logs a format may ask for, kept per set of runs they come from.

A fixed-point run needs every real slot's range before it starts: its scaling is proposed
from float64 runs of the same firmware and board over the default scenarios (the
configured experiment with and without the 2-kg load).  :func:`attach` returns the
program with those ranges attached when the format asks for them
(``unit.wants_ranges(program)``), computing them once per set of runs they come from
(the configuration less the payload those runs set: a sweep over payloads logs them
once) with the ``log`` function it is given (:func:`hostsim.simulate.range_logs`, passed in by
``simulate``, so that this module needs nothing above it).
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import replace

import numpy as np

from smc68k.emulator.errors import ConfigError

__all__ = ["DEFAULT_PAYLOADS", "REFERENCE", "CACHE_KEPT", "scenario_configs", "key", "attach"]

#: The paper's experiment with its 2-kg load and without it.
DEFAULT_PAYLOADS = (2.0, 0.0)
REFERENCE = "float64"
# ranges per configuration, the most recently used kept: a sweep of fixed-point runs over
# many boards would otherwise keep every one
_CACHE: OrderedDict = OrderedDict()
CACHE_KEPT = 16


def scenario_configs(cfg, extra=()) -> list:
    """The float64 configurations to log: ``cfg`` with each default payload, then ``extra``
    (dicts of Scenario fields applied to ``cfg``)."""
    base = replace(cfg.scenario, arith=REFERENCE)
    out = [replace(cfg, scenario=replace(base, payload_kg=kg, payload_changes=()))
           for kg in DEFAULT_PAYLOADS]
    for i, fields in enumerate(extra):
        if not isinstance(fields, dict):
            raise ConfigError(f"scenarios[{i}]", "a dict of Scenario fields", fields)
        out.append(replace(cfg, scenario=replace(base, **fields)))
    return out


def key(cfg) -> str:
    """What ``cfg``'s ranges depend on: the runs they come from (:func:`scenario_configs`),
    so that a sweep over payloads (or anything else those runs set themselves) logs them
    once."""
    return repr(scenario_configs(cfg))


def attach(cfg, unit, program, log):
    """``program`` with the default scenarios' ranges, if ``unit`` asks for them; else as is.

    ``log(configs) -> (program, max_abs, traces)`` runs the float64 range logs.
    """
    if not unit.wants_ranges(program):
        return program
    k = key(cfg)
    if k not in _CACHE:
        p, max_abs, _ = log(scenario_configs(cfg))
        _CACHE[k] = (p.fingerprint(), max_abs, {})
        while len(_CACHE) > CACHE_KEPT:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(k)
    fp, max_abs, made = _CACHE[k]
    hit = made.get(id(program))
    if hit is not None and hit[0] is program:   # the same object each run: a format's
        return hit[1]                           # prepared table is kept for it
    if fp != program.fingerprint():
        raise ConfigError("scaling", "a scaling file (smc68k scale): the float64 program "
                                     "differs from this format's", unit.name)
    ranged = program.with_ranges(-max_abs, max_abs, np.zeros(len(program.int_init), np.int64),
                                 np.zeros(len(program.int_init), np.int64))
    made[id(program)] = (program, ranged)
    return ranged
