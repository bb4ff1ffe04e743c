"""A bare MC68000 board on machine68k (Musashi), for calling routines and counting cycles.

Memory map (RAM from 0, ``ram_kib`` KiB, all of it writable):

======================  ===============================================
``0x000000-0x0003FF``   exception vectors; every vector from 2 on points
                        at a fault stub, so any exception ends the call
                        with :class:`CPUFault`
``0x000400-0x0005FF``   fault stubs (one A-line word per vector)
``0x000600``            the return stub: the A-line word that ends a call
``image.base`` ...      the loaded :class:`~emulator.iss.toolchain.Image`
top of RAM              the supervisor stack (grows down)
======================  ===============================================

:meth:`Board.call` reloads the image (so every call starts from the image's
initial data), sets the registers, pushes the ``stack`` longs and the return
address (the return stub) exactly as a ``JSR`` would, and runs from the routine's
first instruction.  ``cycles`` is the sum, under :mod:`emulator.iss.timing`, of
every instruction from that first instruction through the routine's final
``RTS`` inclusive; the caller's ``JSR`` is not executed and not counted.
``musashi_cycles`` is Musashi's own count of the same instructions.

``Board(image, wait_states=n)`` is a board whose memory answers every bus cycle
``n`` clocks late (DTACK* delayed): each instruction costs its clocks plus ``n``
per bus read and write cycle, the manual's ``n(r/w)`` (:mod:`emulator.iss.timing`).
``CallResult.reads``/``writes`` count the call's bus cycles; Musashi's count
knows no wait states.
"""

from __future__ import annotations

import dataclasses
from typing import Mapping, Sequence

from smc68k.emulator.errors import integer_within
from smc68k.emulator.peripherals import MAX_WAIT_STATES

from . import timing
from .toolchain import INSTALL_MACHINE68K, Image

__all__ = ["Board", "CallResult", "CPUFault", "CPUState", "SharedMachine"]

FAULT_STUBS = 0x400
RETURN_STUB = 0x600
LOW_END = 0x800          # first address an image may use
_SR_START = 0x2700        # supervisor, interrupts masked, CCR clear

_VECTOR_NAMES = {2: "bus error", 3: "address error", 4: "illegal instruction",
                 5: "zero divide", 6: "CHK", 7: "TRAPV", 8: "privilege violation", 9: "trace",
                 10: "line-A", 11: "line-F"}


class CPUFault(RuntimeError):
    """The routine raised a 68000 exception (illegal instruction, address error, ...)."""


@dataclasses.dataclass(frozen=True)
class CallResult:
    """Registers after the routine returned, and what it cost.

    ``d`` and ``a``: D0-D7 and A0-A7 (unsigned 32-bit); ``sr``: the status register
    (``ccr`` its low byte); ``cycles``: exact clocks by the project's timing model,
    the board's wait states included; ``musashi_cycles``: Musashi's count of the same
    span (no wait states); ``instructions``: how many ran; ``trace``: (pc, clocks) per
    instruction when asked for; ``reads``/``writes``: the span's bus read and write
    cycles (so ``cycles`` = clocks at 0 wait states + ``wait_states * bus_cycles``).
    """

    d: tuple[int, ...]
    a: tuple[int, ...]
    sr: int
    cycles: int
    musashi_cycles: int
    instructions: int
    trace: tuple[tuple[int, int], ...] | None = None
    reads: int = 0
    writes: int = 0
    wait_states: int = 0

    @property
    def bus_cycles(self) -> int:
        """Bus read plus write cycles of the span."""
        return self.reads + self.writes

    @property
    def ccr(self) -> int:
        return self.sr & 0xFF

    @property
    def d0(self) -> int:
        return self.d[0]

    def d0_signed(self) -> int:
        """D0 read as a signed 32-bit integer."""
        return self.d[0] - (1 << 32) if self.d[0] & 0x80000000 else self.d[0]


class CPUState:
    """timing.State over the live machine."""

    __slots__ = ("_r", "_sr", "r16")

    def __init__(self, cpu, mem):
        self._r = cpu.r_reg
        self._sr = cpu.r_sr
        self.r16 = mem.r16

    def reg(self, n):
        return self._r(n) & 0xFFFFFFFF

    def sr(self):
        return self._sr()


class SharedMachine:
    """The process's one machine68k Machine (its C state is global) and its two traps."""

    _instance: "SharedMachine | None" = None

    def __init__(self, ram_kib: int):
        try:
            import machine68k
        except ImportError:
            raise ImportError(f"machine68k is not installed ({INSTALL_MACHINE68K})") from None
        self.ram_kib = ram_kib
        self.machine = machine68k.Machine(machine68k.CPUType.M68000, ram_kib)
        self.cpu, self.mem = self.machine.cpu, self.machine.mem
        self.end = self.machine.create_execute_end("return")
        self.return_op = 0xA000 | self.machine.traps.alloc(self._on_return)
        self.fault_op = 0xA000 | self.machine.traps.alloc(self._on_fault)
        self.owner: "Board | None" = None
        self.stub_cycles: int | None = None

    @classmethod
    def get(cls, ram_kib: int) -> "SharedMachine":
        inst = cls._instance
        if inst is None or inst.ram_kib != ram_kib:
            if inst is not None:
                inst.machine.cleanup()
            inst = cls._instance = cls(ram_kib)
        return inst

    def _on_return(self, opcode, pc):
        return self.end

    def _on_fault(self, opcode, pc):
        if self.owner is not None:
            self.owner._on_fault(pc)
        return self.end


class Board:
    """An MC68000 with ``ram_kib`` KiB of RAM running one :class:`Image`.

    ``strict``: also fault on word/long accesses at odd addresses (Musashi as built
    by machine68k does not raise 68000 address errors); it traces every data
    access, so it is slower.  ``wait_states``: clocks the memory adds to every bus
    cycle (0..15; 0, the default, is the zero-wait-state board of the manual's tables).
    Any number of boards may exist; they take turns on the process's one machine68k
    machine (see :meth:`_activate`).

    >>> board = Board(image)                      # doctest: +SKIP
    >>> r = board.call("__addsf3", stack=[a, b])  # doctest: +SKIP
    >>> r.d0, r.cycles, r.musashi_cycles          # doctest: +SKIP
    """

    def __init__(self, image: Image, ram_kib: int = 256, strict: bool = False,
                 wait_states: int = 0):
        if image.base < LOW_END or image.base % 2:
            raise ValueError(f"image.base: must be an even address >= {LOW_END:#x} "
                             f"(got {image.base:#x})")
        self.ram_bytes = ram_kib * 1024
        if image.end + 0x1000 > self.ram_bytes:
            raise ValueError(f"ram_kib: {ram_kib} KiB is too small for an image ending at "
                             f"{image.end:#x} plus a 4 KiB stack")
        self.image = image
        self.ram_kib = ram_kib
        self.strict = strict
        self.wait_states = integer_within("wait_states", wait_states, 0, MAX_WAIT_STATES)
        self.stack_top = self.ram_bytes
        self._faulted: list[tuple[int, int]] = []
        self._decoded: dict[int, timing.Timed] = {}
        self._activate()

    @property
    def executed(self) -> frozenset:
        """Addresses of every instruction this board has executed in any call so far
        (the timing model decodes each address once; instruction coverage,
        :mod:`emulator.iss.coverage`)."""
        return frozenset(self._decoded)

    def _activate(self) -> None:
        """Make this board the owner of the process's one machine68k machine.

        machine68k keeps the CPU, the RAM and the traps in process-wide C state, so two
        live Machine objects would share (and free) the same memory.  All boards share
        one machine; a board that was not the last one used sets it up again (vectors,
        stubs, its image) before it runs: memory contents do not survive a switch.
        """
        sh = SharedMachine.get(self.ram_kib)
        self._shared = sh
        if sh.owner is self:
            return
        self.machine, self.cpu, self.mem = sh.machine, sh.cpu, sh.mem
        self._end = sh.end
        mem = self.mem
        mem.w32(0, self.stack_top)
        mem.w32(4, RETURN_STUB)
        for v in range(2, 256):
            mem.w32(4 * v, FAULT_STUBS + 2 * v)
            mem.w16(FAULT_STUBS + 2 * v, sh.fault_op)
        mem.w16(RETURN_STUB, sh.return_op)
        self.cpu.pulse_reset()
        mem.set_invalid_func(self._on_invalid)
        # Musashi (as machine68k builds it) has no address errors: in strict mode trace
        # every data access and fault on odd word/long addresses as a 68000 would.
        mem.set_trace_mode(bool(self.strict))
        mem.set_trace_func(self._on_access if self.strict else None)
        self._state = CPUState(self.cpu, mem)
        sh.owner = self
        self._load()
        if sh.stub_cycles is None:
            sh.stub_cycles = self._measure_stub()
        self._stub_cycles = sh.stub_cycles

    # --- machine68k callbacks -------------------------------------------------------------
    def _on_fault(self, pc):
        self._faulted.append((pc, self.cpu.r_reg(15)))

    def _on_invalid(self, mode, width, addr):
        raise CPUFault(f"{'read' if mode == 'R' else 'write'} of {1 << width} byte(s) at "
                       f"{addr:#x}, outside the {self.ram_bytes // 1024} KiB of RAM "
                       f"(pc {self.cpu.r_pc():#x})")

    def _on_access(self, mode, width, addr, value):
        if width and addr & 1:
            raise CPUFault(f"address error: {1 << width}-byte {'read' if mode == 'R' else 'write'}"
                           f" at odd address {addr:#x} (pc {self.cpu.r_pc():#x})")

    # --- memory ---------------------------------------------------------------------------
    def _load(self) -> None:
        self.mem.w_block(self.image.base, self.image.data)

    def r32(self, addr: int) -> int:
        self._activate()
        return self.mem.r32(addr)

    def w32(self, addr: int, value: int) -> None:
        self._activate()
        self.mem.w32(addr, value & 0xFFFFFFFF)

    def r16(self, addr: int) -> int:
        self._activate()
        return self.mem.r16(addr)

    def read(self, addr: int, n: int) -> bytes:
        self._activate()
        return bytes(self.mem.r_block(addr, n))

    def write(self, addr: int, data: bytes) -> None:
        self._activate()
        self.mem.w_block(addr, bytes(data))

    def _measure_stub(self) -> int:
        """Musashi's clocks for the return stub itself (subtracted from every call)."""
        self.cpu.w_sr(_SR_START)
        self.cpu.w_reg(15, self.stack_top)
        self.cpu.w_pc(RETURN_STUB)
        res = self.machine.execute(1000)
        if res.result is not self._end:
            raise RuntimeError("machine68k: the return stub did not end execution")
        return res.cycles

    # --- calling --------------------------------------------------------------------------
    def entry(self, target: str | int) -> int:
        return self.image.address(target) if isinstance(target, str) else int(target)

    def call(self, target: str | int, d: Sequence[int] = (), a: Sequence[int] = (),
             stack: Sequence[int] = (), memory: Mapping[str | int, int] | None = None,
             trace: bool = False, max_cycles: int = 2_000_000) -> CallResult:
        """Run the routine at ``target`` (symbol or address) until it returns.

        ``d``/``a``: initial D0.. and A0.. (others zero; A7 is the stack pointer and
        cannot be given); ``stack``: 32-bit longs the caller pushed, ``stack[0]`` at
        4(SP) on entry (C order); ``memory``: 32-bit longs to store (symbol or
        address -> value) after the image is reloaded.  Raises :class:`CPUFault` on
        a 68000 exception, :class:`~emulator.iss.timing.UnknownInstruction` if the
        timing model meets an instruction it does not know, RuntimeError if the
        routine does not return within ``max_cycles``.
        """
        if len(d) > 8 or len(a) > 7:
            raise ValueError("d: at most 8 values; a: at most 7 (A7 is the stack pointer)")
        pc0 = self.entry(target)
        self._activate()
        cpu, mem = self.cpu, self.mem
        self._load()
        for where, v in (memory or {}).items():
            mem.w32(self.entry(where), int(v) & 0xFFFFFFFF)
        sp = self.stack_top
        for v in reversed(list(stack)):
            sp -= 4
            mem.w32(sp, int(v) & 0xFFFFFFFF)
        sp -= 4
        mem.w32(sp, RETURN_STUB)
        regs = [0] * 16
        for i, v in enumerate(d):
            regs[i] = int(v) & 0xFFFFFFFF
        for i, v in enumerate(a):
            regs[8 + i] = int(v) & 0xFFFFFFFF
        regs[15] = sp
        for i, v in enumerate(regs):
            cpu.w_reg(i, v)
        cpu.w_sr(_SR_START)
        cpu.w_pc(pc0)

        decoded = self._decoded
        state = self._state
        read16 = mem.r16
        counts = [0, 0, 0, 0]   # clocks, instructions, bus reads, bus writes
        ws = self.wait_states
        steps: list[tuple[int, int]] | None = [] if trace else None
        stop = RETURN_STUB

        def hook(pc):
            if pc == stop or FAULT_STUBS <= pc < RETURN_STUB:
                return
            t = decoded.get(pc)
            if t is None:
                t = decoded[pc] = timing.decode(read16, pc)
            c = t.cycles if t.dynamic is None else t.dynamic(state)
            r, w = (t.reads, t.writes) if t.bus_dynamic is None else t.bus_dynamic(state)
            c += ws * (r + w)
            counts[0] += c
            counts[1] += 1
            counts[2] += r
            counts[3] += w
            if steps is not None:
                steps.append((pc, c))

        self._faulted.clear()
        cpu.set_instr_hook_callback(hook)
        musashi = 0
        try:
            while True:
                res = self.machine.execute(min(max_cycles, 1_000_000))
                musashi += res.cycles
                if res.result is self._end:
                    break
                if musashi >= max_cycles:
                    raise RuntimeError(f"{self.image.symbol_at(pc0)}: no return within "
                                       f"{max_cycles} cycles (pc {cpu.r_pc():#x})")
        finally:
            cpu.set_instr_hook_callback(None)
        if self._faulted:
            fpc, fsp = self._faulted[0]
            vec = (fpc - FAULT_STUBS) // 2
            try:
                at = mem.r32(fsp + (10 if vec in (2, 3) else 2))
            except Exception:
                at = cpu.r_pc()
            raise CPUFault(f"{self.image.symbol_at(pc0)}: 68000 exception vector {vec} "
                           f"({_VECTOR_NAMES.get(vec, 'trap/interrupt')}) near pc {at:#x} "
                           f"({self.image.symbol_at(at)})")
        return CallResult(d=tuple(cpu.r_reg(i) & 0xFFFFFFFF for i in range(8)),
                          a=tuple(cpu.r_reg(8 + i) & 0xFFFFFFFF for i in range(8)),
                          sr=cpu.r_sr(), cycles=counts[0],
                          musashi_cycles=musashi - self._stub_cycles,
                          instructions=counts[1], trace=tuple(steps) if trace else None,
                          reads=counts[2], writes=counts[3], wait_states=ws)
