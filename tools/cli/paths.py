"""Output paths checked before the work starts: a bad one is a ConfigError, not a late traceback.

A command that writes files checks each of them first (``writable_dir`` for a folder it
fills, ``writable_file`` for one file), so a run of minutes is not lost to a typo.
"""
from __future__ import annotations

import os
import tempfile

from smc68k.emulator.errors import ConfigError

__all__ = ["writable_dir", "writable_file", "readable_file"]


def writable_dir(path, option: str) -> str:
    """Create the folder ``path`` if need be and prove a file can be made in it.

    Returns the path as a string; raises :class:`ConfigError` naming ``option`` otherwise.
    The folder is created now because the command would create it anyway; the probe
    file is removed at once.  A file where the folder (or one of its parents) should be
    is named as such: the errno text ("File exists", "Not a directory") says neither.
    """
    path = os.fspath(path)
    blocker = _existing_file_on(path)
    if blocker is not None:
        where = "" if blocker == path else f" (in the way of {path!r})"
        raise ConfigError(option, f"a folder to write into, not the existing file "
                                  f"{blocker!r}{where}")
    try:
        os.makedirs(path, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise ConfigError(option, "a folder that can be created and written",
                          f"{path}: {exc.strerror or exc}") from None
    return path


def _existing_file_on(path: str):
    """``path`` or its nearest existing parent when that is not a folder, else None."""
    probe = path
    while probe and not os.path.exists(probe):
        parent = os.path.dirname(probe)
        if parent == probe:
            return None
        probe = parent
    return probe if probe and not os.path.isdir(probe) else None


def writable_file(path, option: str) -> str:
    """Check that the file ``path`` can be written: its folder (created if need be) takes
    a new file, and ``path`` is not a folder nor a read-only file.  Nothing is written to
    ``path`` itself."""
    path = os.fspath(path)
    if os.path.isdir(path):
        raise ConfigError(option, "a file path, not a folder", path)
    writable_dir(os.path.dirname(os.path.abspath(path)), option)
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise ConfigError(option, "a file that can be written", f"{path}: read-only")
    return path


def readable_file(path, option: str) -> str:
    """Check that ``path`` is a file this user can read (an input of a command)."""
    path = os.fspath(path)
    if not os.path.isfile(path) or not os.access(path, os.R_OK):
        raise ConfigError(option, "a file that exists and can be read", path)
    return path
