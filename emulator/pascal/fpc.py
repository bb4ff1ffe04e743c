"""Free Pascal 3.2.2 as a 68000 cross compiler, built from Debian's packages into a cache.

Debian ships Free Pascal for the host (``fp-compiler-3.2.2``) and the compiler's and run-time
library's sources (``fpc-source-3.2.2``), not a 68000 compiler.  :func:`setup` builds one:

1. the source tree (``compiler/`` and ``rtl/``) copied from the package into the cache, with
   the message files the source package lacks taken from the host compiler's package;
2. ``fpcmake -Tall -r`` and ``make m68k PP=ppcx64`` in ``compiler/``: ``ppc68k``;
3. the ``system`` unit for the target, soft float, 68000 code (``rtl/linux``); the RTL's own
   make files are not used (they miss the m68k parts, and a unit needs none of them).

Idempotent: a finished build is found by its stamp file and not redone.  The cache is
``$XDG_CACHE_HOME/smc68k/fpc-3.2.2-m68k`` (default ``~/.cache``), or ``SMC68K_FPC_DIR``.
"""
from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
from pathlib import Path

from smc68k.emulator.iss import toolchain

__all__ = ["GLUE", "VERSION", "PACKAGES", "INSTALL", "FpcMissing", "FpcError", "Compiler", "cache_dir",
           "missing", "found", "setup", "UNIT_FLAGS"]

VERSION = "3.2.2"
PACKAGES = (f"fp-compiler-{VERSION}", f"fp-units-rtl-{VERSION}", f"fpc-source-{VERSION}")
INSTALL = "apt-get install " + " ".join(PACKAGES)
_SOURCE = Path(f"/usr/share/fpcsrc/{VERSION}")
_MESSAGES = Path(f"/usr/lib/x86_64-linux-gnu/fpc/{VERSION}/msg")
_STAMP = "smc68k-built"
#: what Free Pascal's program start-up would define, for units linked with the BSP
GLUE = Path(__file__).resolve().parent / "glue.s"
# -Tlinux: the one m68k target whose RTL is complete enough for the system unit; the code
# is position-dependent 68000 code either way.  -CfSOFT: no FPU (the RTL's soft float).
UNIT_FLAGS = ("-Tlinux", "-Cp68000", "-CfSOFT", f"-XP{toolchain.PREFIX}")


class FpcError(RuntimeError):
    """Building the compiler or compiling a unit failed; the message carries the output."""


class FpcMissing(FpcError):
    """A package the build needs is not installed (the message says which, and how)."""


@dataclasses.dataclass(frozen=True)
class Compiler:
    """The built cross compiler: ``ppc68k`` and the folder of the compiled ``system`` unit."""
    ppc68k: Path
    rtl_units: Path

    def command(self, *args) -> list:
        """``ppc68k`` with the target's flags, the system unit's folder and ``args``."""
        return [str(self.ppc68k), *UNIT_FLAGS, f"-Fu{self.rtl_units}", *args]


def cache_dir() -> Path:
    """Where the compiler is built (``SMC68K_FPC_DIR``, else the user cache)."""
    own = os.environ.get("SMC68K_FPC_DIR")
    if own:
        return Path(own)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "smc68k" / f"fpc-{VERSION}-m68k"


def missing() -> str | None:
    """Why the compiler cannot be built here (a missing package or tool), or None."""
    lacking = []
    if shutil.which("ppcx64") is None or shutil.which("fpcmake") is None \
            or not _MESSAGES.is_dir():
        lacking += [PACKAGES[0], PACKAGES[1]]
    if not (_SOURCE / "compiler").is_dir() or not (_SOURCE / "rtl").is_dir():
        lacking.append(PACKAGES[2])
    if lacking:
        return (f"Free Pascal {VERSION}'s Debian packages are missing ({', '.join(lacking)}): "
                f"{INSTALL}")
    return toolchain.missing(machine=False, libgcc=False)


def found() -> Compiler | None:
    """The compiler if :func:`setup` has built it, else None."""
    root = cache_dir()
    if not (root / _STAMP).is_file():
        return None
    return Compiler(root / "compiler" / "ppc68k", root / "rtl" / "linux")


def _run(cmd, cwd, what) -> None:
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-15:])
        raise FpcError(f"{what} failed (exit {proc.returncode}) in {cwd}:\n{tail}")


def setup(progress=None) -> Compiler:
    """Build ``ppc68k`` and the target's ``system`` unit into :func:`cache_dir` (once).

    Parameters
    ----------
    progress : callable, optional
        ``progress(message)`` before each step.

    Returns
    -------
    Compiler

    Raises
    ------
    FpcMissing
        A Debian package (or the m68k binutils) is missing: the message names it.
    FpcError
        A step failed: its last lines of output.
    """
    done = found()
    if done is not None:
        return done
    why = missing()
    if why:
        raise FpcMissing(why)
    say = progress or (lambda message: None)
    root = cache_dir()
    work = root.with_name(root.name + ".partial")
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    say(f"copying Free Pascal {VERSION}'s sources to {root}")
    for part in ("compiler", "rtl"):
        shutil.copytree(_SOURCE / part, work / part, symlinks=True)
    (work / "compiler" / "msg").mkdir(exist_ok=True)
    for msg in _MESSAGES.glob("*.msg"):
        shutil.copy2(msg, work / "compiler" / "msg" / msg.name)
    say("building the 68000 compiler ppc68k (make m68k)")
    _run(["fpcmake", "-Tall", "-r"], work / "compiler", "fpcmake")
    _run(["make", "m68k", "PP=ppcx64"], work / "compiler", "make m68k")
    say("compiling the system unit for the 68000 (soft float)")
    rtl = work / "rtl" / "linux"
    _run([str(work / "compiler" / "ppc68k"), *UNIT_FLAGS, "-Us", "-Sg", "-Fi../inc",
          "-Fi../m68k", "-Fi../unix", "-Fim68k", "-Fi.", "system.pp"], rtl, "the system unit")
    shutil.rmtree(root, ignore_errors=True)
    work.rename(root)
    (root / _STAMP).write_text(f"Free Pascal {VERSION} for the 68000, built by smc68k\n")
    return found()
