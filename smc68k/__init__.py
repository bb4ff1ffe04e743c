"""smc68k: firmware-in-the-loop emulation of a regressor-based sliding-mode controller on an
8 MHz MC68000 without a floating-point unit.

One installed package; its parts are the repository's top-level folders (the mapping is
``setup.py``'s):

- :mod:`smc68k.firmware`: the control law as firmware blocks (Eqs. 10, 36, 37, 45);
- :mod:`smc68k.emulator`: the 68000 board, its number formats and their cycle costs;
- :mod:`smc68k.hostsim`: the two-link arm with its drives, the closed loop, the trace;
- :mod:`smc68k.tools`: the ``smc68k`` command line, its reports, studies and checks.
"""
from importlib.metadata import PackageNotFoundError, version as _installed

__all__ = ["__version__"]

try:
    __version__ = _installed("smc68k")      # pyproject.toml is the one source
except PackageNotFoundError:                # a source tree that was never installed
    __version__ = "unknown"
