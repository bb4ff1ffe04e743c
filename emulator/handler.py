"""The timer interrupt's handler as the EPROM holds it: its texts and their clocks.

One source for both engines: emulator/rom/build.py writes these texts into ``rom.s``, and
the emulator's loop (emulator.overheads, hostsim/loop_kernel.py) times each D/A write by
their clocks, which ``smc68k bus-counts`` prices with the timing model
(emulator.iss.timing, :func:`tools.calibration.bus_counts.price`) into ``emulator/costs/bus_counts.json``.

The handler, after the interrupt's exception processing (Table 8-14, 44(5/3)):

- ``entry``: emulator.overheads ``ISR_ENTRY`` (saves, the timer's flag cleared), and in a
  structured code profile (pascal) A5 kept and pointed at the globals;
- ``reads``: each encoder register into its input slot, the timer's tick count into the
  tick slot;
- ``latch``: the power-up test; at the first sample (the flag clear: ``BNE.S`` not taken)
  each latch (Program.latches) and the flag set, later the branch taken over them;
- ``JSR step``, the step, its final ``RTS``;
- the D/A stores, D/A1 then D/A2, each landing at the end of its ``MOVE.W``;
- ``exit``: A5 restored (pascal), ``ISR_EXIT``.

The background loop ``rom_idle`` is one ``BRA.S`` to itself (:data:`IDLE`): the 68000
takes the interrupt between two instructions, so at the first ``BRA.S`` boundary at or
after the tick counted from the clock the handler's ``RTE`` returned there (at once when
the tick came before that).  Start-up reaches it :data:`STARTUP_TAIL` after starting the
timer, whose first tick is one period after the start.
"""
from __future__ import annotations

__all__ = ["IDLE", "STARTUP_TAIL", "CALL", "RETURN", "A5_SAVE", "A5_RESTORE", "latch_lines",
           "encoder_read", "tick_read", "dac_store", "LATCH_TEST", "LATCH_DONE", "PIECES",
           "SIGN_BITS"]

IDLE = "bra.s rom_idle"
STARTUP_TAIL = "move.w #0x2000,sr"          # supervisor, interrupts enabled
CALL, RETURN = "jsr step", "rts"
A5_SAVE = ("move.l a5,-(sp)", "lea step_slots_end,a5")
A5_RESTORE = ("move.l (sp)+,a5",)
LATCH_TEST = ("tst.b rom_powered", "bne.s 5f")
LATCH_DONE = ("st rom_powered", "5:")


def encoder_read(port: str, slot: str) -> list[str]:
    """One encoder register (16-bit counter) zero-extended into a 32-bit input slot."""
    return ["moveq #0,d0", f"move.w {port},d0", f"move.l d0,{slot}"]


def tick_read(slot: str) -> list[str]:
    """The timer's tick count into the tick slot."""
    return [f"move.l timer_tcnt,{slot}"]


def dac_store(slot: str, port: str) -> list[str]:
    """The low word of an output slot to a D/A register."""
    return [f"move.w {slot}+2,{port}"]


def latch_lines(src: str, dst: str, bits: int) -> list[str]:
    """State slot ``dst`` = input slot ``src``, sign-extended from ``bits`` (0: a copy)."""
    out = [f"move.l {src},d0"]
    if bits:
        out += [f"moveq #{32 - bits},d1", "lsl.l d1,d0", "asr.l d1,d0"]
    return out + [f"move.l d0,{dst}"]


# the pieces the loop adds up: name -> (lines, (Z flag, D1) the dynamic clocks depend on)
PIECES = {
    "isr_a5_save": (list(A5_SAVE), None),
    "isr_a5_restore": (list(A5_RESTORE), None),
    "encoder_read": (encoder_read("enc1", "slot_a"), None),
    "tick_read": (tick_read("slot_a"), None),
    "latch_first": (list(LATCH_TEST) + list(LATCH_DONE), (1, 0)),     # BNE.S not taken
    "latch_after": (list(LATCH_TEST) + list(LATCH_DONE), (0, 0)),    # taken, over the latches
    "latch_copy": (latch_lines("slot_a", "slot_b", 0), None),
    "call": ([CALL], None),
    "return": ([RETURN], None),
    "dac_store": (dac_store("slot_a", "dac1"), None),
    "idle": (["1: bra.s 1b"], None),
    "startup_tail": ([STARTUP_TAIL], None),
}
SIGN_BITS = range(1, 32)                 # latch_sign_<bits>: the shifts' clocks depend on D1
