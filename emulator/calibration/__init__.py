"""Measuring the cost models on the instruction-level 68000 (what ``smc68k calibrate`` runs).

- ``harness``: the stubs that run one 68000 text each, the stub's own ``RTS``
  (``STUB_RTS``) taken off, and the provenance a table records;
- ``inline``: the inline integer statements per branch path, and the step's frame;
- ``ffp``, ``ieee32``, ``fixed``: the tables each format's model reads (the call
  statements, lb1sf68's routines, the fixed-point instruction forms);
- ``sampling``: seeded operand samples and directed boundary cases per opcode;
- ``measure``: lb1sf68's routines and their call statements run on the ISS (emulator.iss);
- ``search``: the worst-case search of the ieee32 routines, on their replayed code.

It sits above the formats and the ISS: nothing below imports it.  A format's unit names
the functions here that measure what it owns (``NumberFormat.calibrations``,
``NumberFormat.bus_calibrations``: ``"module:function"``), and the tool that measures
imports them (emulator.formats.unit.resolve).
"""
