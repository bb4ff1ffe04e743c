"""The 68000 cost of the code around the format's runtime: inline sequences and where tables live.

- ``statements``: the 68000 text of each inline opcode and its branch paths (what is
  measured and what the code generator emits);
- ``inline``: their clocks per branch path (table ``m68000_inline.json``, written by
  ``smc68k calibrate``);
- ``tables``: where every cost table is read from (the package's read-only defaults, or
  a user's calibration).

Each number format's own cost model lives in its folder (emulator/formats/<name>/costs.py);
the measurement machinery in :mod:`emulator.calibration`.
"""
