"""What a valid configuration may still get wrong: warnings to show before a run.

:class:`hostsim.config.Config` refuses what cannot run; these are runs that can, but
whose numbers would mean something other than what they seem to (a payload change
that never lands, a summary "after the transient" with no sample after it, a
controller whose guarantee does not hold).  Each check is a small function of the
Config; :func:`config_warnings` runs them all, so every command can show the same lines.
After a run, :func:`overrun_warnings` says by how much a step outgrew the period (the
verdict counts the samples it missed, not the cycles).
"""
from __future__ import annotations

import math

import numpy as np

from smc68k.emulator.peripherals import periods_to_reach
from smc68k.firmware.trajectory import evaluate
from smc68k.hostsim.arm_params import rigid_body_parameters
from smc68k.hostsim.config import Config

__all__ = ["config_warnings", "overrun_warnings", "CHECKS"]



def _payload_changes_after_the_end(cfg: Config) -> list[str]:
    n, period = cfg.n_samples(), cfg.board.period_s
    out = []
    for i, (t, kg) in enumerate(cfg.scenario.payload_changes):
        if periods_to_reach(t, period) >= n:        # the tick it lands at (hostsim.simulate)
            out.append(f"--payload-change {t:g}:{kg:g} comes after the last sample "
                       f"(t = {(n - 1) * period:g} s): it never applies")
    return out


def _no_sample_after_the_transient(cfg: Config) -> list[str]:
    sc = cfg.scenario
    last = (cfg.n_samples() - 1) * cfg.board.period_s
    if last < sc.transient_s:
        return [f"--duration {sc.duration_s:g} s ends before the {sc.transient_s:g}-s transient: "
                f"the 'after the transient' errors are over the whole run"]
    return []


def _encoder_resolution(cfg: Config) -> list[str]:
    """One count, seen as speed over a period, against Eq. 36's boundary layer δ."""
    b, fw = cfg.board, cfg.firmware
    if not hasattr(fw, "delta"):                 # a law without Eq. 36's boundary layer
        return []
    speed_quantum = 1.0 / (b.counts_per_rad * b.period_s)          # rad/s per count
    delta = min(fw.delta)
    if speed_quantum <= delta:
        return []
    need = math.ceil(2 * math.pi / (delta * b.period_s * b.gear))
    return [f"--counts-per-turn {b.counts_per_turn}: one count is {speed_quantum:.3g} rad/s of "
            f"the speed estimate, above the boundary layer δ = {delta:g} of Eq. 36, so the "
            f"switching acts on count noise (use at least {need} at this period)"]


def _encoder_port_wrap(cfg: Config) -> list[str]:
    """The desired path's fastest motion per sample, in counts, against the port's width."""
    b, traj = cfg.board, getattr(cfg.firmware, "trajectory", None)
    if traj is None:                             # a law without the 4-3-4 path
        return []
    _, qd_dot, _ = evaluate(traj, np.linspace(0.0, traj.duration, 2001))
    per_sample = float(np.max(np.abs(qd_dot))) * b.period_s * b.counts_per_rad
    # the port's difference is exact below 2^(bits-1) counts a sample; the warning comes at
    # half that (2^14 on the paper's 16-bit port): the arm may move faster than the path
    if per_sample < b.port_half // 2:
        return []
    return [f"--counts-per-turn {b.counts_per_turn}: the path moves up to {per_sample:,.0f} "
            f"counts a sample, near the {b.encoder_bits}-bit port's wrap-safe {b.port_half:,} "
            f"(--encoder-bits): readings may be taken for a motion the other way"]


def _eq37(cfg: Config) -> list[str]:
    """Eq. 37 for each payload of the run, with the arm's rigid-body (α, β, η)."""
    fw, sc = cfg.firmware, cfg.scenario
    if not hasattr(fw, "eq37_holds"):            # Eq. 37 is the sliding-mode law's condition
        return []
    out = []
    for kg in dict.fromkeys([sc.payload_kg] + [kg for _, kg in sc.payload_changes]):
        abe = rigid_body_parameters(cfg.arm.with_payload(kg))
        if fw.eq37_holds(abe):
            continue
        need = ", ".join(f"{(1 + d / e) * abs(a):.4g}"
                         for d, e, a in zip(fw.delta, fw.epsilon, abe))
        have = ", ".join(f"{b:g}" for b in fw.beta_hat)
        out.append(f"Eq. 37 does not hold with a {kg:g}-kg payload: β̂ must be at least "
                   f"({need}) for δ = {fw.delta}, ε = {fw.epsilon}; it is ({have}): the "
                   f"sliding-mode guarantee does not cover this run")
    return out


def _disturbance(cfg: Config) -> list[str]:
    d = np.asarray(cfg.scenario.disturbance, dtype=float)
    out = []
    nyquist = math.pi / cfg.board.period_s
    for j in range(2):
        offset, amplitude, omega = d[j]
        full_scale = cfg.board.dac_volts / cfg.arm.h3[j]           # N m at ±full D/A (rest)
        if abs(offset) + abs(amplitude) > full_scale:
            out.append(f"--disturbance on joint {j + 1}: up to {abs(offset) + abs(amplitude):g} N m, "
                       f"more than the {full_scale:.0f} N m its drive gives at "
                       f"±{cfg.board.dac_volts:g} V: the run can only show saturation")
        if amplitude and omega > nyquist:
            out.append(f"--disturbance on joint {j + 1}: ω = {omega:g} rad/s is above the "
                       f"sampling's Nyquist rate π/T = {nyquist:.0f} rad/s: the controller "
                       f"sees it aliased")
    return out


CHECKS = (_payload_changes_after_the_end, _no_sample_after_the_transient, _encoder_resolution,
          _encoder_port_wrap, _eq37, _disturbance)


def config_warnings(cfg: Config) -> list[str]:
    """Every warning for ``cfg``, one sentence each (empty for the paper's defaults)."""
    return [text for check in CHECKS for text in check(cfg)]


def overrun_warnings(cfg: Config, summary: dict) -> list[str]:
    """After a run of ``cfg``: its longest step (``summary["cycles"]``, of
    :meth:`hostsim.trace.Trace.summary`) against the cycles of the period, when it does not fit."""
    b, cycles = cfg.board, summary["cycles"]
    if cycles["max"] <= b.budget_cycles:
        return []
    return [f"a step takes {cycles['mean']:,.0f} cycles on average and {cycles['max']:,} at "
            f"most, more than the {b.budget_cycles:,} cycles of the {b.period_s * 1e3:g}-ms "
            f"period at {b.clock_hz / 1e6:g} MHz: {summary['overruns']:,} of "
            f"{summary['steps']:,} samples overran (a longer --period or a faster --clock-hz "
            f"fits it; smc68k budget says where the cycles go)"]
