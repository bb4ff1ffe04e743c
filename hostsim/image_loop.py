"""``smc68k run --image FILE``: any EPROM image (ELF or S-records) in the closed loop.

The image runs on the board model (emulator.rom.board.ImageBoard: its own vectors and
start-up, the timer interrupt at vector 64, the ports of emulator/rom/memory_map.py),
closed around the plant by the ISS engine's loop (:func:`hostsim.iss_loop.close_loop`, each
D/A code at the clock of its store).  The encoders read 0 at the configured firmware's home
(the paper's start position).  The image has no tracer, so what the run records of it is
named by ELF symbol (:class:`Probe`: a type and a scale), and the tracking error is the
plant's angles against the paper's 4-3-4 path evaluated on the host
(firmware.trajectory.evaluate), or none (``desired=False``).  A fault stops the run: the
trace keeps the samples before it and its ``status`` is the board's one-line message
(vector and PC).
"""
from __future__ import annotations

import dataclasses
import struct
import time
from dataclasses import asdict

import numpy as np

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.rom import memory_map as M
from smc68k.firmware.trajectory import Trajectory434, evaluate
from smc68k.hostsim import loop
from smc68k.hostsim.config import Config
from smc68k.hostsim.drive import N_STATE_ELECTRIC
from smc68k.hostsim.iss_loop import close_loop
from smc68k.hostsim.simulate import plant_setup
from smc68k.hostsim.trace import Trace

__all__ = ["Probe", "PROBE_TYPES", "HANDLER", "parse_probe", "handler_span", "simulate_image"]

#: the procedure the board support package's timer interrupt calls (emulator/rom/bsp)
HANDLER = "timer_handler"
# type -> (bytes, struct code): how a probed variable sits in the 68000's big-endian memory
PROBE_TYPES = {"int8": (1, ">b"), "uint8": (1, ">B"), "int16": (2, ">h"), "uint16": (2, ">H"),
               "int32": (4, ">i"), "uint32": (4, ">I"), "float32": (4, ">f")}


@dataclasses.dataclass(frozen=True)
class Probe:
    """A value the run records each sample: ``name`` at ``address``, of ``kind`` (one of
    :data:`PROBE_TYPES`), times ``scale`` (the word's unit: 0.001 for a value in
    thousandths)."""
    name: str
    address: int
    kind: str
    scale: float

    def read(self, mem) -> float:
        """The value in memory ``mem`` (machine68k's: ``r_block``), scaled."""
        size, code = PROBE_TYPES[self.kind]
        return struct.unpack(code, bytes(mem.r_block(self.address, size)))[0] * self.scale


def parse_probe(spec: str, image) -> Probe:
    """``NAME:TYPE:SCALE`` (``s1:int16:0.001``; ``NAME[+OFFSET]``, e.g. ``e+2``, a
    member of an array) against the symbols of ``image`` (emulator.rom.image_file.BoardImage).

    Raises
    ------
    ConfigError
        Naming ``probe``: a malformed spec, an unknown type, a scale that is not a finite
        number, a symbol the image does not define (S-records have none), an odd address
        for a word, or a value beyond the symbol's size.
    """
    parts = spec.split(":")
    if len(parts) != 3 or not parts[0]:
        raise ConfigError("probe", "NAME:TYPE:SCALE (e.g. s1:int16:0.001)", spec)
    name, kind, scale_text = parts
    if kind not in PROBE_TYPES:
        raise ConfigError("probe", f"a type of {', '.join(PROBE_TYPES)} in NAME:TYPE:SCALE",
                          spec)
    try:
        scale = float(scale_text)
    except ValueError:
        scale = float("nan")
    if not np.isfinite(scale):
        raise ConfigError("probe", "a finite number as the SCALE of NAME:TYPE:SCALE", spec)
    symbol, _, offset_text = name.partition("+")
    try:
        offset = int(offset_text, 0) if offset_text else 0
    except ValueError:
        raise ConfigError("probe", "NAME or NAME+OFFSET (bytes) in NAME:TYPE:SCALE", spec) from None
    if symbol not in image.symbols:
        where = ("a symbol of an ELF file (S-records have none)" if image.source == "srec"
                 else "a symbol the image defines")
        raise ConfigError("probe", where, spec)
    size = PROBE_TYPES[kind][0]
    address = image.symbols[symbol] + offset
    if size > 1 and address % 2:
        raise ConfigError("probe", f"an even address for a {kind} (the 68000's words); "
                                   f"{symbol}+{offset} is {address:#x}", spec)
    known = image.sizes.get(symbol, 0)
    if known and offset + size > known:
        raise ConfigError("probe", f"a value inside {symbol} ({known} bytes)", spec)
    return Probe(name, address, kind, scale)


def _check_board(board) -> None:
    """The image's board: the memory map's ports, no wait states (as emulator.rom.build)."""
    for field, value, want in (("encoder_bits", board.encoder_bits, M.ENC_BITS),
                               ("dac_bits", board.dac_bits, M.DAC_BITS),
                               ("wait_states", board.wait_states, 0)):
        if value != want:
            raise ConfigError(field, f"{want} for an image on the board model", value)


def _board_for(image, period_clocks: int, procedures):
    """The board for ``image``: clocks per procedure when ``procedures`` names some."""
    from smc68k.emulator.rom.board import ImageBoard, ProcedureBoard

    if not procedures:
        return ImageBoard(image.data, period_clocks)
    for symbol in (HANDLER, *procedures.values()):
        if symbol not in image.symbols:
            raise ConfigError("procedures", "symbols the image defines (an ELF file's)", symbol)
    return ProcedureBoard(image.data, period_clocks, handler_span(image),
                          [image.symbols[s] for s in procedures.values()])


def handler_span(image) -> tuple:
    """``(address, bytes)`` of :data:`HANDLER` in ``image`` (an ELF's symbols); an alias
    (Pascal's ``public name``) has no size of its own, so the symbol it aliases gives it."""
    start = image.symbols[HANDLER]
    return start, max((image.sizes.get(k, 0) for k, a in image.symbols.items() if a == start),
                      default=0)


def simulate_image(image, config: Config | None = None, *, probes=(), desired: bool = True,
                   progress=None, name: str = "image", procedures=None) -> Trace:
    """Run ``image`` in the closed loop on the board model; returns the Trace.

    Parameters
    ----------
    image : emulator.rom.image_file.BoardImage
        The EPROM's contents (and, from an ELF, the symbols the probes name).
    config : Config, optional
        Plant, payload, duration and board (default: the paper's experiment); its
        firmware gives only the home the encoders count from.
    probes : sequence of Probe
        What to record each sample, after the interrupt (:func:`parse_probe`).
    desired : bool
        The tracking error against the paper's path (False: none, NaN).
    progress : callable, optional
        ``progress(samples_done, samples_total)`` after each sample.
    name : str
        The image's name in the trace's metadata (``meta["firmware"]``).
    procedures : dict, optional
        ``{name: symbol}`` of procedures that :data:`HANDLER` calls: each sample's clocks
        in each, callees included, go to ``meta["image"]["procedures"][name]`` (a list per
        sample), the handler's own (its calls, entry and exit) to ``["handler"]``.

    Returns
    -------
    Trace
        ``status``: "ok", the divergence, or the board's fault ("vector 4 (illegal
        instruction) at pc 0x...: ...") with the samples before it.  ``meta["iss"]``: per
        sample the interrupt's clock after the tick (``taken``), the D/A stores'
        (``dac_stores``), RTE's (``end``), as lists (the trace's file keeps its metadata as
        JSON); ``cycles`` the handler's from the interrupt's
        acceptance to RTE.

    Raises
    ------
    emulator.iss.target.CPUFault
        The image faulted in its start-up (no sample ran).
    ConfigError
        A board the image cannot run on (ports, wait states).
    """
    cfg = config if config is not None else Config()
    board = cfg.board
    _check_board(board)
    plant = plant_setup(cfg)
    t0 = time.perf_counter()
    iss = _board_for(image, board.budget_cycles, procedures)
    out = loop.new_outputs(plant.n_samples, 0, 0, np.int64, len(plant.x0))
    values = np.full((plant.n_samples, len(probes)), np.nan)
    spent = np.zeros((plant.n_samples, len(procedures or ()) + 1), np.int64)

    def record(n, tick, r):
        for i, p in enumerate(probes):
            values[n, i] = p.read(iss.mem)
        if procedures:
            spent[n] = r.op

    done = close_loop(iss, plant, board, out, record, "store", progress)
    n = done.n
    q = out.x[:n, :2]
    t = out.t[:n]
    path = getattr(cfg.firmware, "trajectory", Trajectory434())
    qd = evaluate(path, t)[0].T if desired else np.full((n, 2), np.nan)
    codes = out.codes[:n]
    status = "ok"
    if done.fault:
        status = f"fault: {done.fault} (after {n} samples, t = {done.tick * board.period_s:.3f} s)"
    elif done.diverged:
        status = (f"plant diverged at t = {done.tick * board.period_s:.3f} s (after sample "
                  f"{n - 1})")
    meta = {"arith": "image", "profile": "its own", "firmware": name,
            "payload_kg": cfg.scenario.payload_kg,
            "period_s": board.period_s, "clock_hz": board.clock_hz,
            "budget_cycles": board.budget_cycles, "transient_s": cfg.scenario.transient_s,
            "dac_max": board.dac_max, "dac_volts": board.dac_volts,
            "substeps": plant.substeps, "board": asdict(board), "world": cfg.world(),
            "engine": "iss", "desired": "paper" if desired else "none",
            "image": {"bytes": len(image.data), "source": image.source,
                      "startup_clocks": iss.startup_clocks, "rom_intact": iss.rom_intact(),
                      "wall_s": time.perf_counter() - t0, "fault": done.fault,
                      "probes": {p.name: [p.kind, p.scale, p.address] for p in probes}},
            "iss": {"dac_timing": "store", **{k: v.tolist() for k, v in done.log.items()}}}
    if procedures:
        meta["image"]["procedures"] = {k: spent[:n, i].tolist()
                                       for i, k in enumerate([*procedures, "handler"])}
    return Trace(t=t, ticks=out.ticks[:n], q=q, qdot=out.x[:n, 2:4], qd=qd, error=q - qd,
                 counts=out.counts[:n], codes=codes, volts=board.volts(codes),
                 cycles=out.cycles[:n], probes={p.name: values[:n, i]
                                                for i, p in enumerate(probes)},
                 final_state=done.x.copy(), overruns=done.overruns, status=status, meta=meta,
                 current=out.x[:n, 4:] if out.x.shape[1] == N_STATE_ELECTRIC else None)
