"""The emulated target board: number formats, executor, cost models, ports, the 68000 bridge."""
from smc68k.emulator import jitcache as _jitcache  # noqa: F401  (before numba: keys its cache to the source)
