"""The ``smc68k`` command line and what it runs, one room per job: ``cli`` (the entry, the
table of subcommands, the options), ``reports``, ``studies`` (sweeps), ``checks`` (against
the instruction-level 68000), ``calibration`` (the cost tables), ``design`` (fixed-point
scaling), ``board`` (the EPROM image) and ``bench``."""
import smc68k.emulator  # noqa: F401  (keys numba's cache to the source first)
