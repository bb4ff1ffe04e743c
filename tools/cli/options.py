"""Command-line options, in groups a command takes only if it uses them, turned into one
:class:`hostsim.config.Config`.

Groups: ``--arith``; the payload (``--no-load``, ``--payload``, ``--payload-change``);
the rest of the scenario; the board; the controller (Table IV).  A command that does not
use an option either does not offer it or refuses it with one line saying why
(:func:`refuse`).  A :class:`ConfigError` raised by the configuration names the field;
:func:`for_the_command_line` renames it to the option.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
from dataclasses import replace

import smc68k.firmware as laws
from smc68k.emulator import formats
from smc68k.emulator.costs import profiles, tables
from smc68k.emulator.errors import ConfigError, within
from smc68k.emulator.peripherals import (DAC_BITS, ENCODER_BITS, MAX_LOGGED, MAX_WAIT_STATES,
                                         MIN_COUNTS_PER_TURN, BoardConfig, max_counts_per_turn)
from smc68k.firmware.config import (SPEED_ESTIMATES, SWITCHING_LAWS, FirmwareConfig, ModelMismatch,
                                    Trajectory434)
from smc68k.hostsim.arm_params import ArmParams
from smc68k.hostsim.config import DEFAULT_ARITH, SUBSTEPS, Config, Scenario
from smc68k.hostsim.drive import DriveParams

__all__ = ["OneLineParser", "integer_range", "SEEDS", "summary", "add_arith_arg", "add_format_options", "add_code_args", "add_payload_args", "add_scenario_args", "add_board_args",
           "add_firmware_args", "add_world_args", "world_from_args", "add_config_args", "add_delay_args", "delay_from_args", "refuse",
           "config_from_args",
           "join_negative_values", "option_name", "for_the_command_line", "FIRMWARE_RANGES"]

# Ranges of the controller's numbers (firmware.config checks only that they are > 0).
# σs = Λ (1/s) and σd = Kd: a time constant of 1000 s to 0.1 ms, far past the sample rate
# either way; δ, β̂: from a millionth to a million of Table IV's order of magnitude (1),
# inside the 68000 formats' range with room for the products the law forms.
FIRMWARE_RANGES = {"sigma_s": (1e-3, 1e4), "sigma_d": (1e-3, 1e4), "delta": (1e-6, 1e6),
                   "beta_hat": (1e-6, 1e6), "epsilon": (1e-6, 1e6),
                   "segment_times": (1e-3, 1e4)}

# config field (before any [i] or .sub) -> the option that sets it
_OPTIONS = {"arith": "--arith", "code": "--code", "range_checks": "--range-checks", "payload_kg": "--payload", "payload_changes": "--payload-change",
            "disturbance": "--disturbance", "duration_s": "--duration", "substeps": "--substeps",
            "period_s": "--period", "clock_hz": "--clock-hz", "counts_per_turn": "--counts-per-turn",
            "encoder_bits": "--encoder-bits", "dac_bits": "--dac-bits", "dac_volts": "--dac-volts",
            "dac_offset_lsb": "--dac-offset-lsb", "dac_gain_error": "--dac-gain-error",
            "wait_states": "--wait-states", "logging": "--logging",
            "speed_estimate": "--speed-estimate", "speed_filter_s": "--speed-filter-s",
            "speed_from_ticks": "--speed-from-ticks",
            "sigma_s": "--sigma-s", "sigma_d": "--sigma-d", "delta": "--delta",
            "epsilon": "--epsilon",
            "beta_hat": "--beta", "switching": "--switching", "trajectory.times": "--segment-times",
            "max_error_rad": "--max-error", "max_saturation_share": "--max-saturation",
            "max_overruns": "--max-overruns", "firmware": "--firmware"}


def _triple(text):
    parts = [float(x) for x in text.split(",")]
    if len(parts) == 1:
        parts = parts * 3
    return tuple(parts)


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

#: The seeds of the seeded commands (``--seed``): what numpy's generators take.
SEEDS = (0, 2**32 - 1)

_VALUE = re.compile(r"-(\d|\.\d|inf|nan)", re.IGNORECASE)


def integer_range(lo: int, hi: int):
    """An argparse type: an integer from ``lo`` to ``hi``, else the one-line error naming both."""
    def parse(text):
        try:
            n = int(text)
        except ValueError:
            n = None
        if n is None or not lo <= n <= hi:
            raise argparse.ArgumentTypeError(f"must be an integer from {lo:,} to {hi:,} "
                                             f"(got {text!r})")
        return n
    return parse


def summary(doc: str) -> str:
    """A module docstring's first line as a command's ``--help`` shows it: the
    reStructuredText literals (````smc68k scale````) as plain text."""
    return re.sub(r"``([^`]+)``", r"\1", doc.strip().splitlines()[0])


def join_negative_values(argv):
    """``["--clock-hz", "-8e6"]`` -> ``["--clock-hz=-8e6"]``.

    argparse takes a word that starts with ``-`` for an option unless it looks like a
    plain negative integer or decimal, so ``-8e6``, ``-inf`` or ``-1,2,3`` would get
    "expected one argument"; joined to their option they reach the range checks.
    """
    out = []
    for word in argv:
        if out and _VALUE.match(word) and out[-1].startswith("--") and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={word}"
        else:
            out.append(word)
    return out


def option_name(name: str) -> str:
    """The option for a config field name such as ``delta[0]`` or ``payload_changes[1].kg``."""
    parts = [p.strip() for p in name.split("/")]
    named = []
    for part in parts:
        base = re.split(r"\[", part)[0]
        named.append(_OPTIONS.get(base, _OPTIONS.get(base.split(".")[0])))
    if any(n is None for n in named):
        return name
    return f"{' / '.join(named)} ({name})"


def for_the_command_line(exc: ConfigError) -> ConfigError:
    """The same error, its parameter named as the option that sets it."""
    return ConfigError(option_name(exc.name), exc.allowed, exc.got)


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad option in one line (no usage block), exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


class _Refused(argparse.Action):
    """An option the command does not use: one line saying why, exit status 2."""

    def __init__(self, option_strings, dest, reason="", **kwargs):
        self.reason = reason
        super().__init__(option_strings, dest, nargs="?", help=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        parser.error(f"{option_string}: not used by this command: {self.reason}")


def refuse(p, options, reason: str) -> None:
    """Make ``p`` refuse each of ``options`` with ``reason`` (hidden from its help)."""
    for option in options:
        p.add_argument(option, action=_Refused, reason=reason, dest=f"refused_{option}")


def add_arith_arg(p, default=DEFAULT_ARITH):
    p.add_argument("--arith", default=default, choices=formats.names(),
                   help=f"number format the firmware computes in (default {default})")
    p.add_argument("--costs", metavar="DIR",
                   help="read the cost tables from DIR (written by `smc68k calibrate`) "
                        "instead of the package's")
    add_code_args(p)


def add_format_options(p):
    """Each registered format's own options (``NumberFormat.add_options``: fixed point's
    ``--word-bits`` and the like), read back by :func:`config_from_args`."""
    for name in formats.names():
        formats.get(name).add_options(p)


def add_code_args(p):
    """``--code PROFILE`` and ``--range-checks on|off`` (emulator.costs.profiles)."""
    p.add_argument("--code", default=profiles.DEFAULT, metavar="PROFILE",
                   help=f"the code profile the step is priced and compiled as: "
                        f"{' or '.join(profiles.PROFILES)} (default %(default)s; pascal: a "
                        f"one-pass Pascal compiler's code shape)")
    p.add_argument("--range-checks", default=None, metavar="on|off",
                   help="pascal's {$R+}/{$R-}: CHK on every ROM table index (default: on "
                        "with --code pascal, off with gcc)")


def add_payload_args(p):
    g = p.add_argument_group("payload")
    load = g.add_mutually_exclusive_group()
    load.add_argument("--no-load", action="store_true", help="run without the 2-kg payload")
    load.add_argument("--payload", type=float, metavar="KG", help="payload at the tip (default 2)")
    g.add_argument("--payload-change", type=_change, action="append", default=[], metavar="T:KG",
                   help="change the payload to KG at time T (repeatable)")


def add_scenario_args(p, duration=True):
    g = p.add_argument_group("scenario")
    g.add_argument("--disturbance", type=_six, metavar="O1,A1,W1,O2,A2,W2",
                   default=Scenario.disturbance,
                   help="torque disturbance u_r (Eq. 21) per joint: offset N m, amplitude N m, "
                        "omega rad/s")
    if duration:
        g.add_argument("--duration", type=float, default=Scenario.duration_s, metavar="S",
                       help="simulated time (default %(default)s s)")
    g.add_argument("--substeps", type=integer_range(*SUBSTEPS), default=Scenario.substeps,
                   help=f"RK4 steps per sample period, {SUBSTEPS[0]} to {SUBSTEPS[1]:,} "
                        f"(default %(default)s)")


def add_board_args(p):
    b = p.add_argument_group("board")
    b.add_argument("--period", type=float, default=BoardConfig.period_s, metavar="S",
                   help="sample period (default %(default)s s)")
    b.add_argument("--clock-hz", type=float, default=BoardConfig.clock_hz,
                   help="CPU clock (default %(default)g Hz)")
    most = max_counts_per_turn(BoardConfig.gear)
    b.add_argument("--counts-per-turn", type=integer_range(MIN_COUNTS_PER_TURN, most),
                   default=BoardConfig.counts_per_turn,
                   help=f"encoder counts per motor turn, {MIN_COUNTS_PER_TURN} to {most:,} "
                        f"(default %(default)s)")
    b.add_argument("--encoder-bits", type=integer_range(*ENCODER_BITS),
                   default=BoardConfig.encoder_bits, metavar="N",
                   help=f"encoder port width, {ENCODER_BITS[0]}-{ENCODER_BITS[1]} bits (default "
                        f"%(default)s; the firmware's wrap-safe difference follows it)")
    b.add_argument("--dac-bits", type=integer_range(DAC_BITS[0], DAC_BITS[-1]),
                   default=BoardConfig.dac_bits, metavar="N",
                   help=f"D/A width, {DAC_BITS[0]}-{DAC_BITS[-1]} bits (default %(default)s)")
    b.add_argument("--dac-volts", type=float, default=BoardConfig.dac_volts, metavar="V",
                   help="D/A full scale ±V (default %(default)s)")
    b.add_argument("--dac-offset-lsb", type=float, default=BoardConfig.dac_offset_lsb,
                   metavar="CODES", help="the converter's offset error, in codes, in the "
                                         "voltage the plant receives (default 0)")
    b.add_argument("--dac-gain-error", type=float, default=BoardConfig.dac_gain_error,
                   metavar="G", help="the converter's relative gain error (0.01: 1 %% high; "
                                     "default 0)")
    b.add_argument("--wait-states", type=integer_range(0, MAX_WAIT_STATES), default=0,
                   metavar="N",
                   help=f"bus wait states, 0-{MAX_WAIT_STATES} (default 0; emulator.overheads)")
    b.add_argument("--interrupt", choices=("on", "off"), default="off",
                   help="the step runs in the timer interrupt handler (default off)")
    b.add_argument("--logging", type=integer_range(0, MAX_LOGGED), default=0, metavar="N",
                   help=f"values logged to RAM per sample, 0-{MAX_LOGGED} (default 0: off)")


def add_firmware_args(p):
    law = p.add_argument_group("firmware")
    law.add_argument("--firmware", default="smc", metavar="LAW",
                     help="the control law: smc (the paper's, default), pd (PD with gravity "
                          "compensation), or MODULE:FUNCTION of your own (emulator.firmware_api)")
    f = p.add_argument_group("controller (Table IV; --firmware smc)")
    f.add_argument("--sigma-s", type=float, default=FirmwareConfig.sigma_s, help="Λ = σs I")
    f.add_argument("--sigma-d", type=float, default=FirmwareConfig.sigma_d, help="Kd = σd I")
    f.add_argument("--delta", type=_triple, default=FirmwareConfig.delta, metavar="D[,D,D]",
                   help="δ of Eq. 36")
    f.add_argument("--beta", type=_triple, default=FirmwareConfig.beta_hat, metavar="B,B,B",
                   help="β̂ of Eq. 36/37")
    f.add_argument("--epsilon", type=_triple, default=FirmwareConfig.epsilon,
                   metavar="E[,E,E]", help="ε of Eq. 37 (enters only the check of Eq. 37: "
                                           "β̂ ≥ (1 + δ/ε)|α|; the law does not use it)")
    f.add_argument("--switching", choices=SWITCHING_LAWS, default=FirmwareConfig.switching,
                   help="smooth (Eq. 36) or sign (Eq. 16)")
    f.add_argument("--factored", action="store_true",
                   help="one sin/cos call per angle and cos(θ1+θ2) by the addition theorem")
    f.add_argument("--trajectory-table", action="store_true",
                   help="desired path from per-tick ROM tables instead of the 4-3-4 polynomials")
    f.add_argument("--speed-estimate", choices=SPEED_ESTIMATES, default=None,
                   help="backward: difference over one period (default); filtered: through a "
                        "first-order low-pass (--speed-filter-s); ticks: over the timer ticks "
                        "since the last sample")
    f.add_argument("--speed-filter-s", type=float, default=None, metavar="TAU",
                   help=f"time constant of --speed-estimate filtered (default "
                        f"{FirmwareConfig.speed_filter_s:g} s: a = T / (TAU + T))")
    f.add_argument("--speed-from-ticks", action="store_true",
                   help="the same as --speed-estimate ticks")
    f.add_argument("--segment-times", type=_triple, default=Trajectory434.times, metavar="T1,T2,T3",
                   help="4-3-4 segment durations (s)")


_WORLD_OPTIONS = {"current_limit_a": "--current-limit", "amp_volts": "--amp-volts",
                  "tau_e_s": "--tau-e", "electrics": "--electrics"}
_WORLD_OPTIONS.update({f"model.{f}_scale": f"--model-{f}-scale" for f in ("h2", "h3", "l1", "g")})
_OPTIONS.update(_WORLD_OPTIONS)


def add_world_args(p):
    """The world the controller meets: the drives' electrics, and its model apart from the plant."""
    w = p.add_argument_group("world (drive electrics, Table II; the controller's model)")
    w.add_argument("--electrics", action="store_true",
                   help="armature current as a first-order lag (L/R of Table II) with the "
                        "amplifier's voltage and current limits (hostsim.drive)")
    w.add_argument("--tau-e", type=float, metavar="S",
                   help=f"armature L/R with --electrics (default {DriveParams.tau_e_s:g} s)")
    w.add_argument("--amp-volts", type=float, metavar="V",
                   help=f"amplifier output limit with --electrics (default the rated "
                        f"{DriveParams.amp_volts:g} V)")
    w.add_argument("--current-limit", type=float, metavar="A",
                   help=f"amplifier current limit with --electrics (default "
                        f"{DriveParams.current_limit_a:.3g} A, Table II's stall current at "
                        f"rated voltage)")
    for name in ("h2", "h3", "l1", "g"):
        w.add_argument(f"--model-{name}-scale", type=float, default=1.0, metavar="S",
                       help=f"the controller's {name} is S times the plant's (default 1)")


def world_from_args(args) -> dict:
    """``{"drive": DriveParams, "model": ModelMismatch}`` of :func:`add_world_args` (empty
    when the command does not offer the group)."""
    if not hasattr(args, "electrics"):
        return {}
    limits = {"tau_e_s": args.tau_e, "amp_volts": args.amp_volts,
              "current_limit_a": args.current_limit}
    given = {k: v for k, v in limits.items() if v is not None}
    if given and not args.electrics:
        raise ConfigError(_WORLD_OPTIONS[next(iter(given))], "given with --electrics (it sets "
                          "the drive electrics, off without it)", next(iter(given.values())))
    model = ModelMismatch(**{f"{n}_scale": getattr(args, f"model_{n}_scale")
                             for n in ("h2", "h3", "l1", "g")})
    return {"drive": DriveParams(electrics=args.electrics, **given), "model": model}


def add_delay_args(p):
    """``--delay-of FORMAT`` / ``--delay-s S``: the computation delay apart from the arithmetic."""
    g = p.add_argument_group("computation delay (arithmetic apart from time)")
    d = g.add_mutually_exclusive_group()
    d.add_argument("--delay-of", choices=formats.names(), metavar="FORMAT",
                   help="write the D/A codes after another format's computation time (its "
                        "program run on the same readings), e.g. float64 with ffp's delay")
    d.add_argument("--delay-s", type=float, metavar="S",
                   help="write the D/A codes S seconds after each sample (0: no delay)")


def delay_from_args(args) -> dict:
    """The ``simulate`` keywords of :func:`add_delay_args` (empty when neither was given)."""
    out = {}
    if getattr(args, "delay_of", None) is not None:
        out["delay_of"] = args.delay_of
    if getattr(args, "delay_s", None) is not None:
        out["delay_s"] = args.delay_s
    return out


def add_config_args(p, arith_default=DEFAULT_ARITH, duration=True, *, arith=True, payload=True):
    """Every group; ``arith``, ``payload``, ``duration`` False leave that part out."""
    if arith:
        add_arith_arg(p.add_argument_group("number format"), arith_default)
        add_format_options(p)
    if payload:
        add_payload_args(p)
    add_scenario_args(p, duration)
    add_board_args(p)
    add_firmware_args(p)
    add_world_args(p)


def _firmware_in_range(args) -> None:
    for name in ("sigma_s", "sigma_d"):
        within(name, getattr(args, name), *FIRMWARE_RANGES[name])
    for name, values in (("delta", args.delta), ("beta_hat", args.beta),
                         ("epsilon", args.epsilon), ("trajectory.times", args.segment_times)):
        lo, hi = FIRMWARE_RANGES["segment_times" if name.startswith("traj") else name]
        for i, x in enumerate(values):
            within(f"{name}[{i}]", x, lo, hi)


def _speed_estimate(args) -> dict:
    """The FirmwareConfig keywords of ``--speed-estimate`` and ``--speed-filter-s``."""
    out = {}
    estimate = getattr(args, "speed_estimate", None)
    if estimate is not None:
        if args.speed_from_ticks and estimate != "ticks":
            raise ConfigError("--speed-from-ticks", f"not given with --speed-estimate {estimate} "
                                                    f"(it is --speed-estimate ticks)", True)
        out["speed_estimate"] = estimate
    tau = getattr(args, "speed_filter_s", None)
    if tau is not None:
        if (estimate or "backward") != "filtered":
            raise ConfigError("--speed-filter-s", "given with --speed-estimate filtered only "
                                                  "(the other estimates have no filter)", tau)
        out["speed_filter_s"] = tau
    return out


def _chosen_firmware(name, smc):
    """The firmware of ``--firmware``; the Table IV options belong to ``smc`` only."""
    if name == "smc":
        return smc
    if smc != FirmwareConfig():
        changed = [f"--{f.replace('_', '-')}" for f in ("sigma_s", "sigma_d", "delta", "beta_hat",
                                                       "epsilon",
                                                       "switching", "factored", "trajectory_table",
                                                       "speed_from_ticks", "speed_estimate",
                                                       "speed_filter_s", "trajectory")
                   if getattr(smc, f) != getattr(FirmwareConfig(), f)]
        raise ConfigError("--firmware", f"smc for the controller options {', '.join(changed)} "
                                        f"(they set the paper's law)", name)
    return laws.get(name)


def _arith(args):
    """The format of ``--arith``: its name, or the unit its own options configure when
    any is given (``NumberFormat.from_options``); a format's options given with another
    ``--arith`` are a ConfigError."""
    if not hasattr(args, "arith"):
        return DEFAULT_ARITH
    for name in formats.names():
        unit = formats.get(name)
        given = unit.options_given(args)
        if given:
            if name != args.arith:
                raise ConfigError("--arith", f"{name} for the options {', '.join(given)}",
                                  args.arith)
            return unit.from_options(args)
    return args.arith


def _use_costs(directory):

    if not os.path.isdir(directory):
        raise ConfigError("--costs", "a directory of cost tables (smc68k calibrate --out DIR)",
                          directory)
    os.environ[tables.ENV] = str(directory)


def config_from_args(args) -> Config:
    """The Config of the options a command took; the ones it does not offer keep the defaults."""
    opt = lambda name, default: getattr(args, name, default)  # noqa: E731
    try:
        payload = 0.0 if opt("no_load", False) else opt("payload", None)
        scenario = Scenario(duration_s=opt("duration", Scenario.duration_s),
                            payload_kg=Scenario.payload_kg if payload is None else payload,
                            payload_changes=tuple(opt("payload_change", ())),
                            substeps=opt("substeps", Scenario.substeps),
                            disturbance=opt("disturbance", Scenario.disturbance),
                            arith=_arith(args), code=opt("code", Scenario.code),
                            range_checks=opt("range_checks", Scenario.range_checks))
        board = BoardConfig(clock_hz=args.clock_hz, period_s=args.period,
                            counts_per_turn=args.counts_per_turn,
                            encoder_bits=opt("encoder_bits", BoardConfig.encoder_bits),
                            dac_bits=opt("dac_bits", BoardConfig.dac_bits),
                            dac_volts=opt("dac_volts", BoardConfig.dac_volts),
                            dac_offset_lsb=opt("dac_offset_lsb", BoardConfig.dac_offset_lsb),
                            dac_gain_error=opt("dac_gain_error", BoardConfig.dac_gain_error),
                            wait_states=opt("wait_states", 0),
                            interrupt=opt("interrupt", "off") == "on",
                            logging=opt("logging", 0))
        _firmware_in_range(args)
        firmware = FirmwareConfig(sigma_s=args.sigma_s, sigma_d=args.sigma_d, delta=args.delta,
                                  beta_hat=args.beta, epsilon=args.epsilon,
                                  switching=args.switching,
                                  factored=args.factored,
                                  trajectory_table=args.trajectory_table,
                                  speed_from_ticks=args.speed_from_ticks,
                                  **_speed_estimate(args),
                                  trajectory=replace(Trajectory434(), times=args.segment_times))
        firmware = _chosen_firmware(opt("firmware", "smc"), firmware)
        if opt("costs", None):
            _use_costs(args.costs)
        world = world_from_args(args)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError("option", "well-formed numbers", str(exc)) from None
    return Config(arm=ArmParams(), board=board, firmware=firmware, scenario=scenario, **world)
