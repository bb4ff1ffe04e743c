"""One timer interrupt of the controller: the Pascal program's main step.

sensors -> trajectory -> errors -> regressor -> switching -> law -> output.
Written once over the emulator's traced values (the firmware interface of
:mod:`emulator.firmware_api`); :func:`build` traces it into a
:class:`emulator.program.Program` for a given runtime.
"""
from __future__ import annotations

from smc68k.emulator import firmware_api
from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.program import Program
from smc68k.firmware import law, output, regressor, sensors, trajectory

__all__ = ["control_step", "build"]


def control_step(fw, cfg, board: BoardConfig) -> None:
    """Eqs. 5, 8, 10, 36 (or 16), 43-45 for both joints, one sample (``cfg``: a
    :class:`firmware.config.FirmwareConfig`)."""
    traj = cfg.trajectory
    with fw.block("sensors"):
        (th1, om1), (th2, om2) = sensors.joint_angles_and_speeds(
            fw, board, traj.start, cfg.speed_from_ticks, cfg.speed_estimate, cfg.speed_filter_s)
    with fw.block("trajectory"):
        tick = fw.input("tick")
        if cfg.trajectory_table:
            path = trajectory.desired_from_rom(fw, tick, traj, board.period_s)
        else:
            path = trajectory.desired(fw, fw.to_real(tick) * board.period_s, traj)
        (qd1, qd1_dot, qd1_ddot), (qd2, qd2_dot, qd2_ddot) = path
    with fw.block("errors"):
        lam = cfg.sigma_s
        e1, e2 = th1 - qd1, th2 - qd2                      # q~ = q - q_d
        e1_dot, e2_dot = om1 - qd1_dot, om2 - qd2_dot
        qr_dot = (qd1_dot - lam * e1, qd2_dot - lam * e2)           # Eq. 5
        qr_ddot = (qd1_ddot - lam * e1_dot, qd2_ddot - lam * e2_dot)
        s = (e1_dot + lam * e1, e2_dot + lam * e2)                  # Eq. 8
    with fw.block("regressor"):
        phi = regressor.regressor(fw, (th1, th2), (om1, om2), qr_dot, qr_ddot,
                                  cfg.g / cfg.l1, cfg.factored)
    with fw.block("switching"):
        varphi = law.phi_transpose_s(phi, s)
        psi = law.switching(fw, varphi, cfg.beta_hat, cfg.delta, cfg.switching)
    with fw.block("law"):
        u = law.control(phi, psi, s, cfg.sigma_d)
        v = law.drive_voltage(u, (om1, om2), cfg.h2, cfg.h3)
    with fw.block("output"):
        for j in range(2):
            fw.output(f"dac{j + 1}", output.dac_code(fw, v[j], board))
    for name, value in (("theta1", th1), ("theta2", th2), ("omega1", om1), ("omega2", om2),
                        ("qd1", qd1), ("qd2", qd2), ("e1", e1), ("e2", e2),
                        ("s1", s[0]), ("s2", s[1]), ("u1", u[0]), ("u2", u[1]),
                        ("v1", v[0]), ("v2", v[1]),
                        ("varphi1", varphi[0]), ("varphi2", varphi[1]), ("varphi3", varphi[2])):
        fw.probe(name, value)


def build(cfg, board: BoardConfig, capabilities=frozenset()) -> Program:
    """Trace :func:`control_step` once into a program (``capabilities``: the format's)."""
    return firmware_api.build(cfg, board, capabilities)
