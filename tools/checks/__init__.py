"""Checks of the models against the instruction-level 68000: the FFP runtime and the compiled step."""
