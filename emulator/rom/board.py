"""An EPROM image on the instruction-level 68000, with the board's ports as models.

machine68k (Musashi) runs the code; every instruction is priced by the project's timing
model (emulator.iss.timing) in an instruction hook, which keeps the board's clock.  The
I/O page (emulator/rom/memory_map.py) is a machine68k special range whose reads and
writes call the port models: the encoder registers return the counts the closed loop
latched at the tick; a store to a D/A register is recorded with the clock at the end of
the storing instruction; the timer's status write clears its flag.  A fault stops the run
with :class:`~emulator.iss.target.CPUFault` naming the vector and the PC: a write to the
LED port (the fault stubs: the vector the stub shows, the PC the exception stacked), an
access where no memory is (a bus error), a CPU write into the EPROM (its page's writes
are trapped; a real EPROM ignores them, and the firmware would then be wrong unseen).

machine68k has no interrupt input, so the board takes the timer interrupt itself, as
the 68000 does between two instructions: at the first boundary of the background loop's
``BRA.S`` (10 clocks) at or after the tick (at once when a tick came while the handler
ran: its flag is still set), it stacks PC and SR, raises the mask to the timer's level,
loads vector 64 and charges Table 8-14's 44 clocks; the interrupt ends when the handler's
``RTE`` is back in the background loop.  ``clock`` counts from the timer's first tick
(clock 0); start-up runs before it.

:class:`ImageBoard` runs any image: its background loop is the first branch to itself
(``BRA.S *``, $60FE) start-up reaches (emulator/rom/bsp's ``bsp_idle``, the ROM's
``rom_idle``).  :class:`RomBoard` runs emulator.rom.build's image and also attributes
clocks to the step's operations (as verify-step does).
"""
from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np

from smc68k.emulator.iss import timing
from smc68k.emulator.iss.target import CPUFault, CPUState, SharedMachine

from . import memory_map as M

__all__ = ["ImageBoard", "RomBoard", "ProcedureBoard", "Interrupt", "BRA_SELF"]

_RAM_KIB = (M.RAM + M.RAM_BYTES) // 1024
_SLICE = 4000            # Musashi cycles per execute call (the idle loop past RTE is spun)
_FILL = 0xA5             # RAM at power-up: not zero, so start-up must initialise it
BRA_SELF = 0x60FE        # BRA.S to itself: the background loop
_BUS_ERROR = 2           # what a board without DTACK* there raises
_NEXT_PC = (5, 6, 7)     # zero divide, CHK, TRAPV (and TRAP #n) stack the next PC
# a word that is no 68000 instruction: the illegal-instruction exception's clocks
_ILLEGAL = SimpleNamespace(cycles=timing.EXCEPTIONS["illegal instruction"].clocks, dynamic=None)
_GROUP0 = (2, 3)         # bus and address errors stack 14 bytes, the PC at +10 (else +2)


@dataclasses.dataclass
class Interrupt:
    """One timer interrupt: ``taken`` the clock of exception processing's start,
    ``dac`` the D/A stores ``[(clock, channel, code)]``, ``step_start``/``step_end`` the
    clocks at the step's first instruction and at its final RTS (the body between; None
    on an :class:`ImageBoard`, which knows no step), ``op`` the clocks of each operation
    (as verify-step attributes them; empty without a step), ``end`` the clock back in the
    background loop, ``cleared`` the clock of the timer flag's clear."""
    taken: int
    dac: list
    step_start: int
    step_end: int
    op: np.ndarray
    end: int
    cleared: int

    @property
    def body(self) -> int:
        return self.step_end - self.step_start


class ImageBoard:
    """The board with EPROM image ``data`` (its bytes from address 0), after a reset.

    Parameters
    ----------
    data : bytes
        The EPROM's contents from address 0 (vectors first).
    period_clocks : int
        The board's sample period in clocks (a different period programmed into the
        timer is a fault).
    idle : int, optional
        The background loop's address (default: the first ``BRA.S *`` start-up reaches).

    Raises
    ------
    CPUFault
        Start-up faulted, never reached a background loop, or did not start the timer.
    """

    _starts: dict = {}               # no step: no operation to attribute clocks to
    _n_ops = 0
    step_pc = step_end_pc = -1

    def __init__(self, data: bytes, period_clocks: int, idle: int | None = None):
        self.data, self.idle, self.period = bytes(data), idle, int(period_clocks)
        self.encoders = [0, 0]
        self.clock = 0
        self._pc = 0
        self._sh = SharedMachine.get(_RAM_KIB)
        self._sh.owner = self                  # other Boards reload themselves after this
        m = self._sh.machine
        self.machine, self.cpu, self.mem = m, m.cpu, m.mem
        self.mem.set_trace_mode(False)
        self.mem.set_trace_func(None)
        self.mem.set_invalid_func(self._invalid)
        self.mem.set_special_range_read_funcs(M.IO_PAGE, 1, self._r8, self._r16, self._r32)
        self.mem.set_special_range_write_funcs(M.IO_PAGE, 1, self._w8, self._w16, self._w32)
        # the CPU's writes to the EPROM's page trapped (the host's own writes bypass them)
        self.mem.set_special_range_write_funcs(
            M.EPROM, 1, *(self._eprom_write(f) for f in (self.mem.w8, self.mem.w16,
                                                         self.mem.w32)))
        self._decoded: dict = {}
        self._state = CPUState(self.cpu, self.mem)
        self.fault = None
        self.timer_started = None
        self.startup_clocks = self._reset()
        self._bra = timing.decode(self.mem.r16, self.idle).cycles

    # --- the port models ------------------------------------------------------------------
    def _io_fault(self, what, vector=_BUS_ERROR, pc=None):
        """Stop at the end of this slice: the vector (None: no exception), the
        instruction's PC and what happened."""
        if self.fault is None:
            pc = self._pc if pc is None else pc
            raised = f"vector {vector} ({M.exception_name(vector)}) " if vector else ""
            self.fault = f"{raised}at pc {pc:#x}: {what}"

    def _invalid(self, mode, width, addr):
        self._io_fault(f"{'read' if mode == 'R' else 'write'} at {addr:#x}, no memory there")

    def _eprom_write(self, write):
        def trapped(addr, value):
            if self._sh.owner is not self:        # another board's RAM from 0: write it
                write(addr, value)
            else:
                self._io_fault(f"write of {value:#x} to {addr:#x}, in the EPROM")
        return trapped

    def _stub_fault(self, vector):
        """A fault stub showed ``vector`` on the LED: the PC is the one its frame stacked
        (after the instruction for the trap-like ones: TRAP, TRAPV, CHK, zero divide)."""
        sp = self.cpu.r_reg(15) & 0xFFFFFFFF
        pc = self.mem.r32(sp + (10 if vector in _GROUP0 else 2)) & 0xFFFFFF
        what = "the board stopped (the fault stub wrote the LED)"
        if vector in _NEXT_PC or 32 <= vector <= 47:
            what = f"the stacked pc, after the instruction; {what}"
        self._io_fault(what, vector, pc)

    def _r16(self, addr):
        if addr in M.ENC:
            return self.encoders[M.ENC.index(addr)] & 0xFFFF
        self._io_fault(f"read of {addr:#x}: no 16-bit register there")
        return 0

    def _r8(self, addr):
        if addr == M.TSR:
            return int(self._pending)
        self._io_fault(f"byte read of {addr:#x}: no register there")
        return 0

    def _r32(self, addr):
        if addr == M.TCNT:
            return max(0, self.clock // self.period) & 0xFFFFFFFF
        return (self._r16(addr) << 16) | self._r16(addr + 2)

    def _w16(self, addr, value):
        if addr in M.DAC:
            self._dac.append((self.clock, M.DAC.index(addr), value & 0xFFF))
        else:
            self._io_fault(f"write of {value:#x} to {addr:#x}: no 16-bit register there")

    def _w8(self, addr, value):
        if addr == M.TSR:
            if value & 1:
                self._pending, self._cleared = False, self.clock
        elif addr == M.TCR:
            self.timer_started = self.clock if value & 1 else None
        elif addr == M.LED:
            self._stub_fault(value)
        else:
            self._io_fault(f"byte write of {value:#x} to {addr:#x}: no register there")

    def _w32(self, addr, value):
        if addr == M.TPR:
            if value != self.period:
                self._io_fault(f"timer period {value} clocks, the board's is {self.period}",
                               vector=None)
        else:
            self._io_fault(f"long write to {addr:#x}: no 32-bit register there")

    # --- running ----------------------------------------------------------------------------
    def _run_until_idle(self) -> None:
        """Execute, pricing each instruction, until the PC is back in the background loop
        (without one yet: until the first ``BRA.S *``, which becomes it)."""
        decoded, state, read16 = self._decoded, self._state, self.mem.r16
        starts, op = self._starts, self._op
        idle, first, last = self.idle, self.step_pc, self.step_end_pc
        seek = idle is None
        me = self
        cur = [-1]
        back = [False]

        def hook(pc):
            if pc == idle or (seek and read16(pc) == BRA_SELF):
                me.idle = pc
                back[0] = True
                return
            me._pc = pc
            t = decoded.get(pc)
            if t is None:
                try:
                    t = decoded[pc] = timing.decode(read16, pc)
                except timing.UnknownInstruction:   # the CPU raises vector 4 (10, 11) on it
                    t = decoded[pc] = _ILLEGAL
            c = t.cycles if t.dynamic is None else t.dynamic(state)
            k = starts.get(pc)
            if k is not None:
                cur[0] = k
                if pc == first:
                    me._step_start = me.clock
                elif pc == last:
                    me._step_end = me.clock
            me.clock += c
            if cur[0] >= 0:
                op[cur[0]] += c

        self.cpu.set_instr_hook_callback(hook)
        try:
            spun = 0
            while not back[0]:
                self.machine.execute(_SLICE)
                if self.fault:
                    raise CPUFault(self.fault)
                spun += 1
                if spun * _SLICE > 50 * self.period:
                    where = "reach a background loop (BRA.S *)" if seek else "return"
                    raise CPUFault(f"at pc {self.cpu.r_pc():#x}: the "
                                   f"{'start-up' if seek else 'handler'} did not {where} "
                                   f"within 50 periods")
        finally:
            self.cpu.set_instr_hook_callback(None)
        if self.fault:              # a fault in the last instructions before the loop
            raise CPUFault(self.fault)

    def _reset(self) -> int:
        """Power-up: EPROM loaded, RAM filled with a pattern, RESET; start-up runs to the
        background loop.  Returns its clocks (the reset exception's 40 included)."""
        mem = self.mem
        mem.w_block(M.RAM, bytes([_FILL]) * M.RAM_BYTES)
        mem.w_block(M.EPROM, bytes(M.EPROM_BYTES))
        mem.w_block(M.EPROM, self.data)
        self._dac, self._pending, self._cleared = [], False, 0
        self._op = np.zeros(self._n_ops, np.int64)
        self.cpu.pulse_reset()
        self.clock = timing.EXCEPTIONS["RESET"].clocks
        self._run_until_idle()
        if self.timer_started is None:
            raise CPUFault(f"at pc {self.idle:#x}: start-up reached the background loop "
                           f"without starting the timer")
        startup = self.clock
        # clock 0 = the timer's first tick, one period after it was started
        self.clock -= self.timer_started + self.period
        self._idle_since = self.clock
        return startup

    def interrupt(self, tick_clock: int) -> Interrupt:
        """The timer's interrupt for the tick at ``tick_clock``, through the handler's RTE."""
        if SharedMachine._instance is not self._sh or self._sh.owner is not self:
            raise RuntimeError("RomBoard: another board used the process's machine68k since")
        bra = self._bra      # the background loop's BRA.S: interrupts are taken between them
        if self._idle_since < tick_clock:
            taken = self._idle_since + -(-(tick_clock - self._idle_since) // bra) * bra
        else:           # the tick came before RTE (its flag still set): taken at once
            taken = self._idle_since
        self._pending = True
        cpu, mem = self.cpu, self.mem
        sr, sp = cpu.r_sr(), cpu.r_reg(15) & 0xFFFFFFFF
        sp -= 6
        mem.w16(sp, sr)
        mem.w32(sp + 2, cpu.r_pc())
        cpu.w_reg(15, sp)
        cpu.w_sr((sr & 0x00FF) | 0x2000 | (M.TIMER_LEVEL << 8))
        cpu.w_pc(mem.r32(4 * M.TIMER_VECTOR))
        self.clock = taken + timing.INTERRUPT.clocks
        self._dac, self._op = [], np.zeros(self._n_ops, np.int64)
        self._step_start = self._step_end = None
        self._run_until_idle()
        if self._n_ops and (self._step_start is None or self._step_end is None):
            raise CPUFault("the timer handler did not run the step")
        # a tick after the flag was cleared leaves it set: the next interrupt at once
        next_tick = (self._cleared // self.period + 1) * self.period
        self._pending = next_tick <= self.clock
        self._idle_since = self.clock
        return Interrupt(taken, self._dac, self._step_start, self._step_end, self._op,
                         self.clock, self._cleared)

    def next_tick(self) -> int:
        """The tick whose interrupt comes next: the one left pending in the handler, or the
        first after it returned."""
        last = self.clock // self.period
        return last if self._pending else last + 1

    def read_long(self, addr: int) -> int:
        return self.mem.r32(addr)

    def rom_intact(self) -> bool:
        """The EPROM's bytes unchanged (the 68000 cannot write an EPROM; a store there is
        a firmware bug the model would otherwise hide)."""
        return bytes(self.mem.r_block(M.EPROM, len(self.data))) == self.data


class RomBoard(ImageBoard):
    """The board with ``rom`` (emulator.rom.RomImage) in its EPROM, after a reset: each
    interrupt also gives the step's start, end and clocks per operation."""

    def __init__(self, rom):
        self.rom = rom
        step = rom.step
        self.step_pc, self.step_end_pc = rom.image.symbols["step"], step.end
        # region starts inside the step's code -> operation (runtime code keeps the caller's)
        self._starts = {int(a): int(k) for a, k in zip(step.region_start, step.region_op)}
        self._n_ops = step.program.n_ops
        super().__init__(rom.image.data, rom.period_clocks, idle=rom.image.symbols["rom_idle"])


class ProcedureBoard(ImageBoard):
    """The board with an image whose timer handler calls procedures: each interrupt also
    gives the clocks spent in each procedure and in each span of code (``Interrupt.op``:
    ``procedures`` first, then ``spans``, the handler's own code from its entry to its
    final return last).

    A procedure's clocks run from its entry until code the board attributes elsewhere
    runs (the handler's, a span's, another procedure's entry): what it calls outside the
    spans counts as its own.  A span's clocks are those of the instructions inside it,
    wherever they are called from (the runtime's routines, say).

    Parameters
    ----------
    data : bytes
        The EPROM's contents from address 0.
    period_clocks : int
        The board's sample period in clocks.
    handler : tuple
        ``(address, bytes)`` of the procedure the timer's vector reaches the step through
        (e.g. the BSP's ``timer_handler``); it must end in its one ``RTS``.
    procedures : sequence of int
        The entry addresses of the procedures the handler calls.
    spans : sequence of tuple
        ``(address, bytes)`` ranges of code counted apart.

    Raises
    ------
    ValueError
        The handler's last word is not ``RTS``.
    """

    def __init__(self, data: bytes, period_clocks: int, handler: tuple, procedures=(),
                 spans=()):
        start, size = (int(v) for v in handler)
        end = start + size - 2
        if int.from_bytes(bytes(data[end:end + 2]), "big") != 0x4E75:
            raise ValueError(f"the handler at {start:#x} ({size} bytes) does not end in RTS")
        n_proc, n_span = len(procedures), len(spans)
        own = n_proc + n_span
        # the handler's code is its own (the calls and what comes back to it)
        self._starts = {pc: own for pc in range(start, start + size, 2)}
        for i, (a, n) in enumerate(spans):
            self._starts.update({pc: n_proc + i for pc in range(int(a), int(a) + int(n), 2)})
        self._starts.update({int(a): i for i, a in enumerate(procedures)})
        self._n_ops = own + 1
        self.step_pc, self.step_end_pc = start, end
        super().__init__(data, period_clocks)
