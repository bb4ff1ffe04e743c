"""Measuring the cost tables on the instruction-level 68000 (``smc68k calibrate`` and its parts)."""
