"""The board's memory map: a plausible 1980s MC68000 single-board computer.

======================  ==========================================================
``0x000000-0x00FFFF``   EPROM, 64 KiB (two 27256, 32K x 8, on the even and odd
                        bytes of the 16-bit bus): the vectors, start-up, handler,
                        step, runtime, and the initial RAM contents (``.data``)
``0x010000-0x01FFFF``   static RAM, 64 KiB: ``.data`` (copied from EPROM at reset),
                        ``.bss`` (cleared at reset), the supervisor stack at the top
``0xFFF000``            ENC1, 16-bit read-only: joint 1's quadrature counter
``0xFFF002``            ENC2, 16-bit read-only: joint 2's counter (both latched on
                        the timer's tick, so the handler reads the tick instant)
``0xFFF010``            DAC1, 16-bit write-only: joint 1's 12-bit D/A code, right-
                        justified (bits 15-12 ignored)
``0xFFF012``            DAC2, 16-bit write-only: joint 2's D/A code
``0xFFF020``            TCR, byte: timer control (bit 0 starts the sample timer)
``0xFFF021``            TSR, byte: timer status (bit 0: a tick is pending; writing a
                        1 clears it and withdraws the interrupt request)
``0xFFF024``            TPR, 32-bit: the timer's period in CPU clocks
``0xFFF028``            TCNT, 32-bit read-only: ticks since the timer started (the
                        tick being served: the sample's number, overruns included)
``0xFFF030``            LED, byte write-only: the fault display (the number of the
                        unexpected exception; the board then stops)
======================  ==========================================================

The I/O page is at the top of the 24-bit space, where 16-bit absolute addresses reach it
(``$F000.W`` sign-extends to ``$FFF000``) as boards of the time decoded it; the handler
addresses the ports absolute long, as emulator.overheads' ``ISR_ENTRY`` was priced.  The timer raises level-6 interrupts and supplies vector 64 (a vectored
interrupt, Table 8-14's 44(5/3); an autovector through VPA* would add the E-clock
synchronisation).
"""
from __future__ import annotations

from types import MappingProxyType

__all__ = ["MAP", "EPROM", "EPROM_BYTES", "RAM", "RAM_BYTES", "IO_PAGE", "ENC", "DAC", "TCR",
           "TSR", "TPR", "TCNT", "LED", "TIMER_LEVEL", "TIMER_VECTOR", "STACK_TOP", "ENC_BITS",
           "DAC_BITS", "EXCEPTIONS", "exception_name"]

EPROM, EPROM_BYTES = 0x000000, 0x10000
RAM, RAM_BYTES = 0x010000, 0x10000
STACK_TOP = RAM + RAM_BYTES
IO_PAGE = 0xFF0000            # the 64 KiB page the port models answer
ENC = (0xFFF000, 0xFFF002)
DAC = (0xFFF010, 0xFFF012)
TCR, TSR, TPR, TCNT = 0xFFF020, 0xFFF021, 0xFFF024, 0xFFF028
LED = 0xFFF030
TIMER_LEVEL, TIMER_VECTOR = 6, 64
ENC_BITS, DAC_BITS = 16, 12     # the counter registers' and the D/A converters' widths
# the MC68000's exception vectors below the interrupts (M68000 UM, Table 6-2)
EXCEPTIONS = MappingProxyType({2: "bus error", 3: "address error", 4: "illegal instruction",
                               5: "zero divide", 6: "CHK", 7: "TRAPV",
                               8: "privilege violation", 9: "trace", 10: "line-A",
                               11: "line-F", 15: "uninitialised interrupt",
                               24: "spurious interrupt"})


def exception_name(vector: int) -> str:
    """What raised exception ``vector`` (TRAP #n, an autovector, the timer's, ...)."""
    if vector in EXCEPTIONS:
        return EXCEPTIONS[vector]
    if 25 <= vector <= 31:
        return f"level-{vector - 24} autovector"
    if 32 <= vector <= 47:
        return f"TRAP #{vector - 32}"
    if vector == TIMER_VECTOR:
        return "the timer's interrupt"
    return "a reserved or user vector" if vector < 64 else "a user interrupt vector"


MAP = MappingProxyType({"eprom": EPROM, "eprom_bytes": EPROM_BYTES, "ram": RAM,
                        "ram_bytes": RAM_BYTES, "stack_top": STACK_TOP, "enc1": ENC[0],
                        "enc2": ENC[1], "dac1": DAC[0], "dac2": DAC[1], "timer_tcr": TCR,
                        "timer_tsr": TSR, "timer_tpr": TPR, "timer_tcnt": TCNT, "led": LED,
                        "timer_level": TIMER_LEVEL, "timer_vector": TIMER_VECTOR,
                        "enc_bits": ENC_BITS, "dac_bits": DAC_BITS})
