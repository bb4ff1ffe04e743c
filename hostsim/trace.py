"""The result of a run: declared arrays, the program that ran, a summary, a file without pickle."""
from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field

import numpy as np

from smc68k.emulator import formats
from smc68k.emulator.firmware_api import TRACKING_PROBES
from smc68k.emulator.formats.unit import FLAGS
from smc68k.emulator.program import C_DST, C_OP, Program
from smc68k.hostsim.drive import N_STATE_ELECTRIC

__all__ = ["Trace", "Run", "OpCycles", "ARRAYS", "TraceFileError"]

ARRAYS = ("t", "ticks", "q", "qdot", "qd", "error", "counts", "codes", "volts", "cycles")


class TraceFileError(ValueError):
    """A file that is not a readable trace saved by ``smc68k run --out``."""


@dataclass
class OpCycles:
    """Clocks of each operation of the program over the steps of a run: sum, min, max."""
    sum: np.ndarray
    min: np.ndarray
    max: np.ndarray
    steps: int

    @property
    def mean(self) -> np.ndarray:
        return self.sum / max(self.steps, 1)


@dataclass(frozen=True, eq=False)
class Run:
    """A finished run of the closed loop, as an engine leaves it: what
    :meth:`Trace.from_run` builds the trace from.

    Attributes
    ----------
    out : hostsim.loop.Outputs
        The rows written, one per sample (the first ``n``).
    n : int
        Samples taken.
    tick : int
        The timer tick of the sample that would have come next.
    overruns : int
        Samples whose computation missed the next tick.
    final_state : ndarray
        The plant state after the last sample (the last finite one when it diverged).
    diverged : bool
        The plant left the bound (hostsim.loop.DIVERGENCE_BOUND) and the run stopped.
    acc : emulator.executor.Accumulators or alike
        The clocks of each operation over the samples (``op_sum``, ``op_min``,
        ``op_max``), its exception events (``op_flags``, None: not counted) and, when the
        run logged them, every slot's range (``real_lo``, ``real_hi``, ``int_lo``,
        ``int_hi``).
    meta : dict
        The engine's own entries of ``Trace.meta``.
    """
    out: tuple
    n: int
    tick: int
    overruns: int
    final_state: np.ndarray
    diverged: bool
    acc: object
    meta: dict = field(default_factory=dict)


def _pair(probes, a, b, n):
    if a in probes and b in probes:
        return np.stack([probes[a], probes[b]], axis=1)
    return np.full((n, 2), np.nan)


@dataclass
class Trace:
    """One run, one row per sample.

    ``t`` sample times (s); ``ticks`` their timer ticks; ``q``, ``qdot`` the plant's
    angles/speeds at the sample; ``qd`` desired angles (the firmware's probes
    ``qd1``, ``qd2``; NaN without them); ``error`` = q − q_d (the true tracking
    error); ``counts`` encoder port readings; ``codes`` D/A codes; ``volts`` their
    output; ``cycles`` 68000 cycles of each step; ``probes`` every value the
    firmware probed, decoded from its number format (``s``, ``u``, ``v``,
    ``varphi``, ``theta_fw``, ``omega_fw`` are the paper's law's, as properties).
    ``program``: the traced program that ran; ``op_cycles``: its clocks per
    operation; ``op_wcet``: its static worst case per operation, priced in the
    number format unit that ran (which its name in ``meta["arith"]`` may not
    rebuild: a configured fixed-point unit) at the board's wait states
    (:func:`emulator.overheads.op_wcet`); ``op_flags``: its exception events per
    (operation, flag of :data:`emulator.formats.unit.FLAGS`); ``status`` is "ok" or says why the run
    stopped; ``final_state``: the plant state after the last sample (the last
    finite one when the plant diverged); ``current``: the armature currents (A) at each
    sample when the drive electrics were on (hostsim.drive), else None.
    """
    t: np.ndarray
    ticks: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    qd: np.ndarray
    error: np.ndarray
    counts: np.ndarray
    codes: np.ndarray
    volts: np.ndarray
    cycles: np.ndarray
    probes: dict = field(default_factory=dict)
    program: Program | None = None
    op_cycles: OpCycles | None = None
    op_wcet: np.ndarray | None = None
    op_flags: np.ndarray | None = None
    final_state: np.ndarray | None = None
    overruns: int = 0
    status: str = "ok"
    meta: dict = field(default_factory=dict)
    current: np.ndarray | None = None

    @property
    def steps(self) -> int:
        return int(self.t.shape[0])

    # the paper's law's probes, as arrays per joint
    @property
    def s(self):
        return _pair(self.probes, "s1", "s2", self.steps)

    @property
    def u(self):
        return _pair(self.probes, "u1", "u2", self.steps)

    @property
    def v(self):
        return _pair(self.probes, "v1", "v2", self.steps)

    @property
    def theta_fw(self):
        return _pair(self.probes, "theta1", "theta2", self.steps)

    @property
    def omega_fw(self):
        return _pair(self.probes, "omega1", "omega2", self.steps)

    @property
    def varphi(self):
        names = ("varphi1", "varphi2", "varphi3")
        if all(n in self.probes for n in names):
            return np.stack([self.probes[n] for n in names], axis=1)
        return np.full((self.steps, 3), np.nan)

    def exceptions(self) -> dict:
        """Exception events of the run per name (zero when none)."""
        if self.op_flags is None or not len(self.op_flags):
            return {name: 0 for name in FLAGS}
        totals = self.op_flags.sum(axis=0)
        return {name: int(totals[i]) for i, name in enumerate(FLAGS)}

    def events_by_value(self, event: str = "overflow") -> dict:
        """``{value name: count}`` of one exception event, by the value the operation writes
        (Program.slot_name: the firmware's name, or the kind and line of the value)."""
        if self.op_flags is None or self.program is None:
            return {}
        from smc68k.emulator import ops as O
        bit = FLAGS.index(event)
        p, out = self.program, {}
        for k in np.nonzero(self.op_flags[:, bit])[0]:
            kind = "int" if O.WRITES_INT[int(p.code[k, C_OP])] else "real"
            name = p.slot_name(kind, int(p.code[k, C_DST]))
            out[name] = out.get(name, 0) + int(self.op_flags[k, bit])
        return out

    # -- from a run ----------------------------------------------------------------
    @classmethod
    def from_run(cls, setup, run: Run) -> "Trace":
        """The trace of ``run``, a finished run of ``setup``.

        Parameters
        ----------
        setup : hostsim.simulate.Setup
            What the run was set up from: its configuration, number format, program,
            the machine whose table decodes the probed words, and the program's static
            worst case per operation.
        run : Run
            What the engine left.

        Returns
        -------
        Trace
        """
        cfg, prog, n = setup.config, setup.program, run.n
        board, out, acc = cfg.board, run.out, run.acc
        probes = _probes(setup, run)
        q = out.x[:n, :2]
        qd = np.stack([probes[p] for p in TRACKING_PROBES], axis=1) if all(
            p in probes for p in TRACKING_PROBES) else np.full((n, 2), np.nan)
        codes = out.codes[:n]
        if setup.log_ranges:
            prog = prog.with_ranges(acc.real_lo, acc.real_hi, acc.int_lo, acc.int_hi)
        return cls(
            t=out.t[:n], ticks=out.ticks[:n], q=q, qdot=out.x[:n, 2:4], qd=qd, error=q - qd,
            current=out.x[:n, 4:] if out.x.shape[1] == N_STATE_ELECTRIC else None,
            counts=out.counts[:n], codes=codes, volts=board.volts(codes), cycles=out.cycles[:n],
            probes=probes, program=prog, op_cycles=OpCycles(acc.op_sum, acc.op_min, acc.op_max, n),
            op_wcet=setup.op_wcet.copy(), op_flags=acc.op_flags, final_state=run.final_state,
            overruns=run.overruns, status=_status(setup, run), meta={**_meta(setup), **run.meta})

    # -- file ------------------------------------------------------------------
    def save(self, path) -> None:
        """Write ``path`` (.npz): every declared field as plain arrays, metadata as JSON."""
        meta = dict(self.meta, overruns=self.overruns, status=self.status,
                    probes=sorted(self.probes))
        arrays = {k: getattr(self, k) for k in ARRAYS}
        arrays.update({f"probe.{k}": v for k, v in self.probes.items()})
        if self.program is not None:
            arrays.update(self.program.to_arrays())
        if self.op_cycles is not None:
            arrays.update({"op_cycles.sum": self.op_cycles.sum, "op_cycles.min": self.op_cycles.min,
                           "op_cycles.max": self.op_cycles.max,
                           "op_cycles.steps": np.array(self.op_cycles.steps)})
        if self.op_wcet is not None:
            arrays["op_wcet"] = self.op_wcet
        if self.op_flags is not None:
            arrays["op_flags"] = self.op_flags
        if self.final_state is not None:
            arrays["final_state"] = self.final_state
        if self.current is not None:
            arrays["current"] = self.current
        np.savez(path, meta=np.array(json.dumps(meta, sort_keys=True)), **arrays)

    @classmethod
    def load(cls, path) -> "Trace":
        """The trace saved at ``path``; :class:`TraceFileError` (a ValueError) for a file
        that is not one (missing, truncated, damaged, of another kind)."""
        try:
            z = np.load(path, allow_pickle=False)
        except OSError as exc:
            raise TraceFileError(f"{path}: {exc.strerror or exc}") from None
        except (ValueError, EOFError, zipfile.BadZipFile):
            raise TraceFileError(f"{path}: not a numpy archive (.npz) of a trace") from None
        if not isinstance(z, np.lib.npyio.NpzFile):
            raise TraceFileError(f"{path}: a single numpy array, not a trace archive (.npz)")
        try:
            with z:
                arrays = {k: z[k] for k in z.files}
            return cls._from_arrays(arrays)
        except (zipfile.BadZipFile, EOFError, OSError, KeyError, ValueError, TypeError) as exc:
            raise TraceFileError(f"{path}: a damaged or incomplete trace "
                                 f"({type(exc).__name__}: {exc})") from None

    @classmethod
    def _from_arrays(cls, arrays) -> "Trace":
        meta = json.loads(str(arrays.pop("meta")))
        probes = {k: arrays[f"probe.{k}"] for k in meta.pop("probes", [])}
        program = Program.from_arrays(arrays) if "program.code" in arrays else None
        op_cycles = None
        if "op_cycles.sum" in arrays:
            op_cycles = OpCycles(arrays["op_cycles.sum"], arrays["op_cycles.min"],
                                 arrays["op_cycles.max"], int(arrays["op_cycles.steps"]))
        return cls(**{k: arrays[k] for k in ARRAYS}, probes=probes, program=program,
                   op_cycles=op_cycles, op_wcet=arrays.get("op_wcet"),
                   op_flags=arrays.get("op_flags"),
                   final_state=arrays.get("final_state"), overruns=meta.pop("overruns"),
                   status=meta.pop("status"), meta=meta, current=arrays.get("current"))

    # -- figures -----------------------------------------------------------------
    def summary(self, transient_s: float | None = None) -> dict:
        """The figures of ``smc68k run``; per-joint lists are [joint 1, joint 2]."""
        if transient_s is None:
            transient_s = self.meta.get("transient_s", 0.5)
        after = self.t >= transient_s
        if not after.any():
            after = np.ones_like(self.t, dtype=bool)
        err = np.abs(self.error)

        def per_joint(f, mask):
            return [float(f(err[mask, j])) for j in range(2)] if mask.any() else [float("nan")] * 2

        full = np.ones_like(after)
        dac_max = self.meta.get("dac_max", 4095)
        dcode = np.abs(np.diff(self.codes.astype(np.int64), axis=0))
        dvolts = np.abs(np.diff(self.volts, axis=0))
        cyc = self.cycles
        return {
            "arith": self.meta.get("arith"),
            "firmware": self.meta.get("firmware"),
            "payload_kg": self.meta.get("payload_kg"),
            "board": self.meta.get("board"),
            "speed_estimate": self.meta.get("speed_estimate"),
            "steps": self.steps,
            "status": self.status,
            "transient_s": transient_s,
            "max_error_rad": per_joint(np.max, after),
            "rms_error_rad": per_joint(lambda e: np.sqrt(np.mean(e * e)), after),
            "max_error_rad_whole_run": per_joint(np.max, full),
            "rms_error_rad_whole_run": per_joint(lambda e: np.sqrt(np.mean(e * e)), full),
            "max_abs_volts": [float(np.max(np.abs(self.volts[:, j]))) if self.steps else 0.0
                              for j in range(2)],
            "dac_saturations": [int(np.sum((self.codes[:, j] <= 0) | (self.codes[:, j] >= dac_max)))
                                for j in range(2)],
            "chattering_codes": [float(dcode[:, j].mean()) if len(dcode) else 0.0 for j in range(2)],
            "chattering_volts": [float(dvolts[:, j].mean()) if len(dvolts) else 0.0
                                 for j in range(2)],
            "cycles": {"min": int(cyc.min()) if self.steps else 0,
                       "mean": float(cyc.mean()) if self.steps else 0.0,
                       "max": int(cyc.max()) if self.steps else 0},
            "overruns": self.overruns,
            "exceptions": self.exceptions(),
            "overflows": self.exceptions()["overflow"],
            "overflows_by_value": self.events_by_value("overflow"),
            "world": self.meta.get("world"),
        }


def _status(setup, run: Run) -> str:
    """"ok", or when and where the plant diverged (and why, if the step size was the cause)."""
    if not run.diverged:
        return "ok"
    x, n, period = run.final_state, run.n, setup.config.board.period_s
    text = (f"plant diverged at t = {run.tick * period:.3f} s (after sample {n - 1} at t = "
            f"{run.out.t[n - 1]:.3f} s); last finite state, at that sample: q = ({x[0]:.4g}, "
            f"{x[1]:.4g}) rad, q' = ({x[2]:.4g}, {x[3]:.4g}) rad/s")
    numerical = setup.numerical_instability()
    return f"{text}; {numerical}" if numerical else text


def _probes(setup, run: Run) -> dict:
    """Every probe of the run per name, decoded from its number format (integers as floats)."""
    out, n, prog = run.out, run.n, setup.program
    names = setup.real_probes
    # one decode for every probe (a format's decode costs more per call than per word),
    # probe by probe in memory so that each probe's row is contiguous
    slots = np.repeat(np.array([prog.probes[name][1] for name in names], np.int64), n)
    words = np.ascontiguousarray(out.real_probes[:n].T).reshape(-1)
    decoded = np.asarray(setup.unit.decode_slots(setup.machine.table, slots, words),
                         dtype=float).reshape(len(names), n)
    probes = {name: decoded[i] for i, name in enumerate(names)}
    probes.update({name: out.int_probes[:n, i].astype(float)
                   for i, name in enumerate(setup.int_probes)})
    return probes


def _meta(setup) -> dict:
    """What a trace records of its configuration (the engine adds its own entries)."""
    cfg, unit = setup.config, setup.unit
    board, sc, fw = cfg.board, cfg.scenario, cfg.firmware
    speed_estimate = getattr(fw, "speed_estimate", None)
    return {"arith": unit.name, "arith_description": unit.description,
            "arith_registered": formats.is_registered(unit),
            "firmware": fw.name, "payload_kg": sc.payload_kg,
            "period_s": board.period_s, "clock_hz": board.clock_hz,
            "budget_cycles": board.budget_cycles, "transient_s": sc.transient_s,
            "dac_max": board.dac_max, "dac_volts": board.dac_volts,
            "switching": getattr(fw, "switching", None), "factored": getattr(fw, "factored", None),
            "profile": setup.program.code_profile, "range_checks": sc.code_profile.range_checks,
            "substeps": setup.plant.substeps, "board": dict(setup.board_fields),
            "speed_estimate": speed_estimate,
            "speed_filter_s": fw.speed_filter_s if speed_estimate == "filtered" else None,
            "world": setup.world,
            "value_formats": None if setup.value_formats is None else
            [f.copy() for f in setup.value_formats]}
