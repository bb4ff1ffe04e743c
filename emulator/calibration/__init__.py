"""Measuring the cost models on the instruction-level 68000 (what ``smc68k calibrate`` runs).

- ``sampling``: seeded operand samples and directed boundary cases per opcode;
- ``measure``: lb1sf68's routines and their call statements run on the ISS (emulator.iss);
- ``search``: the worst-case search of the ieee32 routines, on their replayed code.

It sits above the formats and the ISS: nothing below imports it.
"""
