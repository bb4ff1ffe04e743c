"""Where the cost tables are read from: the package's defaults, or a user's calibration.

The tables shipped in the package (``emulator/costs/m68000_inline.json``,
``emulator/formats/ffp/ffp_calls.json``, ``emulator/formats/ieee32/lb1sf68.json``)
are read-only defaults (with, per code profile other than gcc, its own
``<name>.<profile>.json`` beside each: emulator.costs.profiles).  ``smc68k calibrate`` writes its tables to a user directory
(:func:`user_dir`, or ``--out``); a run reads them from there only when told to:
``SMC68K_COSTS=DIR`` in the environment or ``--costs DIR`` on the command line
(which sets it).  A table missing from that directory falls back to the default.
"""
from __future__ import annotations

import functools
import json
import os
from pathlib import Path

__all__ = ["ENV", "user_dir", "override_dir", "locate", "load"]

ENV = "SMC68K_COSTS"


def user_dir() -> Path:
    """``$XDG_DATA_HOME/smc68k/costs`` (default ``~/.local/share/smc68k/costs``)."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local",
                                                           "share")
    return Path(base) / "smc68k" / "costs"


def override_dir() -> Path | None:
    """The directory named by ``SMC68K_COSTS``, if set."""
    d = os.environ.get(ENV)
    return Path(d) if d else None


def locate(default: Path) -> Path:
    """The file to read for the table whose package copy is ``default``."""
    d = override_dir()
    if d is not None and (d / default.name).exists():
        return d / default.name
    return default


@functools.lru_cache(maxsize=16)
def _read(path: str, mtime: float) -> dict:
    return json.loads(Path(path).read_text())


def load(default: Path, what: str) -> dict:
    """The JSON document of a cost table (``what`` names it in the error)."""
    p = locate(Path(default))
    if not p.exists():
        raise FileNotFoundError(f"{p}: no {what} table; run `smc68k calibrate`")
    return _read(str(p), p.stat().st_mtime)
