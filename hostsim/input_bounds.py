"""The declared bounds a static range proof of the firmware rests on, for a configuration.

What the firmware reads (emulator.analysis.static_ranges.InputBounds):

- the tick: ``0 .. samples`` of the run (the trajectory is evaluated over its own range);
- each encoder port: any reading of its width;
- the count from home of each joint: within the joint's travel (``±travel_rad`` about
  0: one turn, the arm having no other stop the project knows of) plus ``margin``; or,
  with ``envelope_rad``, within that distance of the desired trajectory at each sample
  (a tracking envelope: the proof then holds while the run's tracking error stays
  inside it, which the run's max |e| shows);
- two readings one sample apart: at most the arm's speed limit times the period, plus
  one count of quantization.  The limit is each drive's no-load speed at full D/A
  voltage (``v = h2 θ'`` with no torque, Eqs. 43-44) times ``1 + margin``: the
  controller drives no faster, and a margin covers gravity and disturbances helping.
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator.errors import ConfigError
from smc68k.firmware.trajectory import evaluate
from smc68k.emulator.analysis.static_ranges import InputBounds
from smc68k.emulator.errors import within

__all__ = ["input_bounds", "speed_limits", "TRAVEL_RAD", "MARGIN"]

#: The joints' travel about 0 (rad).
TRAVEL_RAD = math.pi
#: The share added to the travel and to the speed limit.
MARGIN = 0.25


def speed_limits(cfg) -> tuple:
    """Per joint the drive's no-load speed at full D/A voltage, ``dac_volts / h2`` (rad/s)."""
    return tuple(cfg.board.dac_volts / h2 if h2 > 0 else math.inf for h2 in cfg.arm.h2)


def input_bounds(cfg, travel_rad: float = TRAVEL_RAD, margin: float = MARGIN,
                 envelope_rad: float | None = None,
                 speed_envelope: float | None = None) -> InputBounds:
    """The :class:`InputBounds` of ``cfg``'s board, arm and run.

    Parameters
    ----------
    cfg : hostsim.config.Config
    travel_rad : float
        Each joint's travel about 0, rad (0 < travel <= 2π).
    margin : float
        The share added to travel and speed (0 .. 10).
    envelope_rad : float, optional
        Bound the joints within this distance of the desired trajectory at each sample
        instead of the travel (0 < envelope <= 2π; the firmware must have a
        ``trajectory``).
    speed_envelope : float, optional
        Bound the speed estimates within this many rad/s of the desired speed at each
        sample instead of the speed limit (0 < envelope <= 1000; needs a trajectory).
    """
    within("travel_rad", travel_rad, 1e-6, 2 * math.pi, "rad")
    within("margin", margin, 0.0, 10.0)
    board = cfg.board
    cpr = board.counts_per_rad
    port = (0, (1 << board.encoder_bits) - 1)
    home = cfg.firmware.home
    reach = travel_rad * (1 + margin)
    counters = {f"encoder{j + 1}": (math.floor((-reach - home[j]) * cpr),
                                    math.ceil((reach - home[j]) * cpr)) for j in range(2)}
    where = (f"joints within ±{reach:.4g} rad of 0 (travel ±{travel_rad:.4g} rad, margin "
             f"{margin:g})")
    if envelope_rad is not None:
        within("envelope_rad", envelope_rad, 1e-6, 2 * math.pi, "rad")
        qd, _, _ = _desired(cfg, "envelope_rad", envelope_rad)
        counters = {f"encoder{j + 1}": (np.floor((qd[j] - envelope_rad - home[j]) * cpr),
                                        np.ceil((qd[j] + envelope_rad - home[j]) * cpr))
                    for j in range(2)}
        where = f"joints within {envelope_rad:g} rad of the desired trajectory at each sample"
    half = (1 << (board.encoder_bits - 1)) - 1
    steps = {}
    for j, w in enumerate(speed_limits(cfg)):
        n = w * (1 + margin) * board.period_s * cpr + 1
        steps[f"encoder{j + 1}"] = half if not math.isfinite(n) else min(half, math.ceil(n))
    speeds = ", ".join(f"{s / (board.period_s * cpr):.3g}" for s in steps.values())
    speed_note = (f"speed estimates within ±({speeds}) rad/s (no-load speeds × {1 + margin:g}, "
                  f"plus one count)")
    if speed_envelope is not None:
        within("speed_envelope", speed_envelope, 1e-6, 1000.0, "rad/s")
        _, qd_dot, _ = _desired(cfg, "speed_envelope", speed_envelope)
        per = board.period_s * cpr
        steps = {f"encoder{j + 1}": (np.maximum(np.floor((qd_dot[j] - speed_envelope) * per) - 1,
                                                -half),
                                     np.minimum(np.ceil((qd_dot[j] + speed_envelope) * per) + 1,
                                                half)) for j in range(2)}
        speed_note = (f"speed estimates within {speed_envelope:g} rad/s of the desired speed "
                      f"at each sample, plus one count")
    notes = (f"tick 0 .. {cfg.n_samples()} (the run's samples)",
             f"encoder ports 0 .. {port[1]}",
             where,
             speed_note)
    return InputBounds(inputs={"tick": (0, cfg.n_samples()), "encoder1": port,
                               "encoder2": port},
                       counters=counters, steps=steps, notes=notes)


def _desired(cfg, name, value):
    """``(q_d, q_d', q_d'')`` of ``cfg``'s trajectory at every tick of the run."""
    traj = getattr(cfg.firmware, "trajectory", None)
    if traj is None:
        raise ConfigError(name, "a firmware with a desired trajectory (firmware.trajectory)",
                          value)
    return evaluate(traj, np.arange(cfg.n_samples() + 1) * cfg.board.period_s)
