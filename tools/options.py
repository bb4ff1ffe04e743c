"""Command-line options shared by the commands, turned into one :class:`hostsim.config.Config`."""
from __future__ import annotations

from dataclasses import replace

from emulator.errors import ConfigError
from emulator import formats
from emulator.peripherals import BoardConfig
from firmware.config import SWITCHING_LAWS, FirmwareConfig, Trajectory434
from hostsim.arm_params import ArmParams
from hostsim.config import DEFAULT_ARITH, Config, Scenario


def _triple(text):
    parts = [float(x) for x in text.split(",")]
    if len(parts) == 1:
        parts = parts * 3
    return tuple(parts)


def _pair(text):
    return tuple(float(x) for x in text.split(","))


def _six(text):
    v = [float(x) for x in text.split(",")]
    if len(v) != 6:
        raise ValueError("six numbers")
    return (tuple(v[:3]), tuple(v[3:]))


def _change(text):
    t, kg = text.split(":")
    return float(t), float(kg)


# argparse names the type in its error line: say what is expected
_triple.__name__ = "list of one or three comma-separated numbers"
_six.__name__ = "list of six comma-separated numbers (O1,A1,W1,O2,A2,W2)"
_change.__name__ = "T:KG pair"


def add_config_args(p, arith_default=DEFAULT_ARITH, duration=True):
    g = p.add_argument_group("scenario")
    g.add_argument("--arith", default=arith_default, choices=formats.names(),
                   help=f"number format the firmware computes in (default {arith_default})")
    load = g.add_mutually_exclusive_group()
    load.add_argument("--no-load", action="store_true", help="run without the 2-kg payload")
    load.add_argument("--payload", type=float, metavar="KG", help="payload at the tip (default 2)")
    g.add_argument("--payload-change", type=_change, action="append", default=[], metavar="T:KG",
                   help="change the payload to KG at time T (repeatable)")
    g.add_argument("--disturbance", type=_six, metavar="O1,A1,W1,O2,A2,W2",
                   default=Scenario.disturbance,
                   help="torque disturbance u_r (Eq. 21) per joint: offset N m, amplitude N m, "
                        "omega rad/s")
    if duration:
        g.add_argument("--duration", type=float, default=Scenario.duration_s, metavar="S",
                       help="simulated time (default %(default)s s)")
    g.add_argument("--substeps", type=int, default=Scenario.substeps,
                   help="RK4 steps per sample period (default %(default)s)")
    b = p.add_argument_group("board")
    b.add_argument("--period", type=float, default=BoardConfig.period_s, metavar="S",
                   help="sample period (default %(default)s s)")
    b.add_argument("--clock-hz", type=float, default=BoardConfig.clock_hz,
                   help="CPU clock (default %(default)g Hz)")
    b.add_argument("--counts-per-turn", type=int, default=BoardConfig.counts_per_turn,
                   help="encoder counts per motor turn (default %(default)s)")
    f = p.add_argument_group("controller (Table IV)")
    f.add_argument("--sigma-s", type=float, default=FirmwareConfig.sigma_s, help="Λ = σs I")
    f.add_argument("--sigma-d", type=float, default=FirmwareConfig.sigma_d, help="Kd = σd I")
    f.add_argument("--delta", type=_triple, default=FirmwareConfig.delta, metavar="D[,D,D]",
                   help="δ of Eq. 36")
    f.add_argument("--beta", type=_triple, default=FirmwareConfig.beta_hat, metavar="B,B,B",
                   help="β̂ of Eq. 36/37")
    f.add_argument("--switching", choices=SWITCHING_LAWS, default=FirmwareConfig.switching,
                   help="smooth (Eq. 36) or sign (Eq. 16)")
    f.add_argument("--factored", action="store_true",
                   help="one sin/cos call per angle and cos(θ1+θ2) by the addition theorem")
    f.add_argument("--trajectory-table", action="store_true",
                   help="desired path from per-tick ROM tables instead of the 4-3-4 polynomials")
    f.add_argument("--speed-from-ticks", action="store_true",
                   help="speed over the timer ticks since the last sample (not one period)")
    f.add_argument("--segment-times", type=_triple, default=Trajectory434.times, metavar="T1,T2,T3",
                   help="4-3-4 segment durations (s)")


def config_from_args(args) -> Config:
    try:
        payload = 0.0 if args.no_load else (2.0 if args.payload is None else args.payload)
        scenario = Scenario(duration_s=getattr(args, "duration", Scenario.duration_s),
                            payload_kg=payload,
                            payload_changes=tuple(args.payload_change), substeps=args.substeps,
                            disturbance=args.disturbance,
                            arith=args.arith)
        board = BoardConfig(clock_hz=args.clock_hz, period_s=args.period,
                            counts_per_turn=args.counts_per_turn)
        firmware = FirmwareConfig(sigma_s=args.sigma_s, sigma_d=args.sigma_d, delta=args.delta,
                                  beta_hat=args.beta, switching=args.switching,
                                  factored=args.factored,
                                  trajectory_table=args.trajectory_table,
                                  speed_from_ticks=args.speed_from_ticks,
                                  trajectory=replace(Trajectory434(), times=args.segment_times))
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError("option", "well-formed numbers", str(exc)) from None
    return Config(arm=ArmParams(), board=board, firmware=firmware, scenario=scenario)
