"""Strategies for the arm: states, payloads, parameter variations within Eq. 37, disturbances."""
from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np
from hypothesis import reject, strategies as st

from smc68k.emulator.errors import nonnegative, require, within
from smc68k.emulator.peripherals import BoardConfig
from smc68k.firmware.config import FirmwareConfig
from smc68k.hostsim.arm_params import ArmParams, rigid_body_parameters

from .ports import port_speed_limit

__all__ = ["JOINT_LIMIT_RAD", "speed_limits", "arm_states", "payloads", "arm_params",
           "eq37_arms", "eq37_firmwares", "disturbances", "VARIED"]

#: |θ_i| the strategies draw within: one turn about 0 (the regressor's trig has period 2π,
#: and the arm of the paper has no other stop the project knows of).
JOINT_LIMIT_RAD = math.pi
#: The ArmParams fields :func:`arm_params` varies: the links' masses, inertias and centres
#: of mass (not the lengths: the firmware's e = g / l1 takes l1 as known).
VARIED = ("I1", "I2", "m1", "m2", "lc1", "lc2")


def speed_limits(arm: ArmParams | None = None, board: BoardConfig | None = None) -> tuple:
    """Per joint the largest |θ'| (rad/s) a state may have: the drive's no-load speed.

    At ``v = dac_volts`` with no torque, Eqs. 43-44 give ``θ' = dac_volts / h2`` (2.9 and
    3.3 rad/s on the paper's board); never more than the port's difference reads
    (:func:`emulator.testing.ports.port_speed_limit`).
    """
    arm = ArmParams() if arm is None else arm
    board = BoardConfig() if board is None else board
    port = port_speed_limit(board)
    return tuple(min(port, board.dac_volts / h2) if h2 > 0 else port for h2 in arm.h2)


def arm_states(arm: ArmParams | None = None, board: BoardConfig | None = None,
               joint_limit: float = JOINT_LIMIT_RAD):
    """Arm states ``[q1, q2, q1', q2']`` (float64 array) within the joint and speed limits.

    Angles in ``±joint_limit``; speeds within :func:`speed_limits` of ``arm`` and ``board``
    (defaults: the paper's); rest (all speeds 0) and the limits themselves are drawn too.

    Parameters
    ----------
    arm : ArmParams, optional
    board : BoardConfig, optional
    joint_limit : float
        rad, > 0 and at most 2π.

    Returns
    -------
    SearchStrategy of numpy.ndarray, shape (4,)

    Examples
    --------
    >>> from hypothesis import given
    >>> import numpy as np
    >>> from smc68k.hostsim.plant import TwoLinkArm
    >>> @given(arm_states())
    ... def test_inertia_is_positive_definite(x):
    ...     assert np.all(np.linalg.eigvalsh(TwoLinkArm().mass_matrix(x[:2])) > 0)
    >>> test_inertia_is_positive_definite()
    """
    within("joint_limit", joint_limit, 1e-9, 2 * math.pi, "rad")
    w1, w2 = speed_limits(arm, board)

    def bounded(lim):
        return st.one_of(st.sampled_from([-lim, 0.0, lim]), st.floats(-lim, lim))

    return st.tuples(bounded(joint_limit), bounded(joint_limit), bounded(w1), bounded(w2)).map(
        lambda t: np.array(t, dtype=np.float64))


def payloads(max_kg: float = 2.0):
    """Tip payloads in kg, 0 .. ``max_kg`` (both ends drawn).

    Parameters
    ----------
    max_kg : float
        >= 0.

    Returns
    -------
    SearchStrategy of float

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(payloads())
    ... def test_in_range(kg):
    ...     assert 0.0 <= kg <= 2.0
    >>> test_in_range()
    """
    max_kg = nonnegative("max_kg", max_kg)
    return st.one_of(st.sampled_from([0.0, max_kg]), st.floats(0.0, max_kg))


def _factors(variation):
    return st.tuples(*[st.floats(1.0 - variation, 1.0 + variation)] * len(VARIED))


def _varied(base: ArmParams, factors) -> ArmParams:
    return replace(base, **{n: getattr(base, n) * f for n, f in zip(VARIED, factors)})


def arm_params(max_payload_kg: float = 2.0, variation: float = 0.1, base: ArmParams | None = None):
    """Arms like ``base`` (the paper's) with each of :data:`VARIED` scaled by a factor in
    ``[1 - variation, 1 + variation]`` and a payload in ``[0, max_payload_kg]``.

    Parameters
    ----------
    max_payload_kg : float
    variation : float
        0 <= variation < 1 (0: the paper's arm, only the payload drawn).
    base : ArmParams, optional

    Returns
    -------
    SearchStrategy of ArmParams

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(arm_params(variation=0.0))
    ... def test_only_the_payload_varies(arm):
    ...     assert arm.m1 == 12.3
    >>> test_only_the_payload_varies()
    """
    base = ArmParams() if base is None else base
    variation = within("variation", variation, 0.0, 0.999)
    return st.builds(lambda f, kg: _varied(base, f).with_payload(kg), _factors(variation),
                     payloads(max_payload_kg))


def _eq37_bounds(cfg: FirmwareConfig) -> np.ndarray:
    """The largest |α_i| Eq. 37 admits for ``cfg``: β̂_i ε_i / (ε_i + δ_i)."""
    return np.array([b * e / (e + d) for b, d, e in zip(cfg.beta_hat, cfg.delta, cfg.epsilon)])


def eq37_arms(firmware: FirmwareConfig | None = None, max_payload_kg: float = 2.0,
              variation: float = 0.1, base: ArmParams | None = None):
    """Arms of :func:`arm_params` whose (α, β, η) with the payload keep Eq. 37 for ``firmware``.

    (α, β, η) grow linearly with the payload, so the payload is drawn below the largest
    that keeps ``FirmwareConfig.eq37_holds`` (and ``max_payload_kg``); a variation that
    breaks Eq. 37 even without payload is rejected.  With Table IV (the default firmware)
    and no variation, payloads up to 2.17 kg keep it (η is the tight one).

    Parameters
    ----------
    firmware : FirmwareConfig, optional
        Default: Table IV.
    max_payload_kg, variation, base
        As :func:`arm_params`.

    Returns
    -------
    SearchStrategy of ArmParams

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.hostsim.arm_params import rigid_body_parameters
    >>> @given(eq37_arms())
    ... def test_table_iv_covers_it(arm):
    ...     assert FirmwareConfig().eq37_holds(rigid_body_parameters(arm))
    >>> test_table_iv_covers_it()
    """
    cfg = FirmwareConfig() if firmware is None else firmware
    require(isinstance(cfg, FirmwareConfig), "firmware", "a FirmwareConfig", type(cfg).__name__)
    base = ArmParams() if base is None else base
    max_payload_kg = nonnegative("max_payload_kg", max_payload_kg)
    variation = within("variation", variation, 0.0, 0.999)
    bound = _eq37_bounds(cfg)

    @st.composite
    def build(draw):
        arm = _varied(base, draw(_factors(variation)))
        empty = np.array(rigid_body_parameters(arm.with_payload(0.0)))
        per_kg = np.array(rigid_body_parameters(arm.with_payload(1.0))) - empty
        # per_kg > 0 for every parameter: each gains mp times a positive length squared
        room = float(np.min((bound - empty) / per_kg)) * (1.0 - 1e-9)
        top = min(max_payload_kg, room)
        if top < 0.0 or not cfg.eq37_holds(empty):
            reject()
        out = arm.with_payload(draw(payloads(top)))
        if not cfg.eq37_holds(rigid_body_parameters(out)):   # float rounding at the edge
            reject()
        return out

    return build()


def eq37_firmwares(arm: ArmParams | None = None, headroom: float = 3.0, **given):
    """Table IV firmwares with δ, ε and β̂ drawn so that Eq. 37 holds for ``arm``.

    δ_i in [0.01, 0.2], ε_i in [0.02, 0.5], then β̂_i from ``(1 + δ_i/ε_i) |α_i|`` (the
    bound itself drawn too) to ``headroom`` times it, with (α, β, η) of ``arm``.

    Parameters
    ----------
    arm : ArmParams, optional
        Default: the paper's with its 2-kg load.
    headroom : float
        >= 1.
    **given
        Other :class:`firmware.config.FirmwareConfig` fields, a value or a strategy each
        (e.g. ``sigma_d=st.floats(0.5, 20.0)``).

    Returns
    -------
    SearchStrategy of FirmwareConfig

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.hostsim.arm_params import rigid_body_parameters
    >>> @given(eq37_firmwares())
    ... def test_eq37(cfg):
    ...     assert cfg.eq37_holds(rigid_body_parameters(ArmParams()))
    >>> test_eq37()
    """
    arm = ArmParams() if arm is None else arm
    within("headroom", headroom, 1.0, 1e6)
    names = {f.name for f in fields(FirmwareConfig)} - {"delta", "epsilon", "beta_hat"}
    unknown = sorted(set(given) - names)
    require(not unknown, ", ".join(unknown), "FirmwareConfig fields other than delta, "
            "epsilon, beta_hat (drawn here)")
    abs_params = [abs(x) for x in rigid_body_parameters(arm)]

    @st.composite
    def build(draw):
        delta = tuple(draw(st.floats(0.01, 0.2)) for _ in range(3))
        eps = tuple(draw(st.floats(0.02, 0.5)) for _ in range(3))
        # the lower end nudged up one part in 1e12 so that rounding cannot break Eq. 37
        lows = [(1.0 + d / e) * a * (1.0 + 1e-12) for d, e, a in zip(delta, eps, abs_params)]
        beta = tuple(draw(st.one_of(st.just(lo), st.floats(lo, headroom * lo))) for lo in lows)
        kw = {k: draw(v) if isinstance(v, st.SearchStrategy) else v for k, v in given.items()}
        return FirmwareConfig(delta=delta, epsilon=eps, beta_hat=beta, **kw)

    return build().filter(lambda cfg: cfg.eq37_holds(rigid_body_parameters(arm)))


def disturbances(max_offset: float = 0.5, max_amplitude: float = 0.5, max_omega: float = 20.0):
    """Torque disturbances u_r of Eq. 21 as :class:`hostsim.config.Scenario` takes them:
    per joint ``(offset N m, amplitude N m, omega rad/s)``, within the given bounds.

    Parameters
    ----------
    max_offset, max_amplitude : float
        N m, >= 0 (offsets are drawn in ``±max_offset``).
    max_omega : float
        rad/s, >= 0.

    Returns
    -------
    SearchStrategy of tuple

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.hostsim.config import Scenario
    >>> @given(disturbances())
    ... def test_scenario_takes_it(d):
    ...     Scenario(disturbance=d)
    >>> test_scenario_takes_it()
    """
    off = st.floats(-nonnegative("max_offset", max_offset), max_offset)
    amp = st.floats(0.0, nonnegative("max_amplitude", max_amplitude))
    omg = st.floats(0.0, nonnegative("max_omega", max_omega))
    row = st.tuples(off, amp, omg)
    return st.tuples(row, row)
