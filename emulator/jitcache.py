"""Numba's on-disk cache, keyed by the project's source.

Numba's ``cache=True`` checks only the file of the function it loads: a kernel
whose callee in another module changed would be loaded stale.  So the cache
lives in a folder named by a hash of every source file of the four packages and
of the data tables under ``emulator/`` (a kernel can freeze a table's content at
import: the FFP models pack ``ffp_bus.json``'s bus counts into their block
constants): any edit starts a fresh cache, and the same source always reuses it.
Imported first by each package (before numba reads its configuration).
A user's own ``NUMBA_CACHE_DIR`` is respected (and never pruned).

The folders live under :data:`CACHE_ROOT` (``~/.cache/smc68k/numba``, or under
``$XDG_CACHE_HOME``), one per source version, 5 to 80 MB each.  Each import marks its
folder used (its modification time); when a source version makes a new folder,
:func:`prune` removes the others but the :data:`KEEP_CACHES` most recently used and
any used within :data:`IN_USE_S` (a process that may still be running from it).
:func:`announce_compiling` lets the command line say once, on a terminal, that the
kernels are being compiled (numba reports a compile only when its cache missed).
"""
import hashlib
import os
import re
import shutil
import sys
import time

__all__ = ["source_hash", "specialize", "prune", "announce_compiling", "compile_notice",
           "CACHE_ROOT", "KEEP_CACHES", "IN_USE_S", "COMPILE_NOTICE"]

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_PACKAGES = ("emulator", "firmware", "hostsim", "tools")
_DATA = ("emulator",)        # packages whose .json tables are hashed too


def source_hash() -> str:
    h = hashlib.sha256()
    for pkg in _PACKAGES:
        for folder, dirs, files in sorted(os.walk(os.path.join(_ROOT, pkg))):
            dirs.sort()
            for name in sorted(files):
                if name.endswith(".py") or (pkg in _DATA and name.endswith(".json")):
                    path = os.path.join(folder, name)
                    h.update(os.path.relpath(path, _ROOT).encode())
                    with open(path, "rb") as f:
                        h.update(f.read())
    return h.hexdigest()[:16]


#: Cache folders kept however old: the most recently used (a few versions to go back to).
KEEP_CACHES = 8
#: A folder used this recently (seconds) is kept too: a process may still compile into it.
IN_USE_S = 3600
_VERSION_FOLDER = re.compile(r"^[0-9a-f]{16}$")      # source_hash()'s names; nothing else


def prune(root, current, keep: int = KEEP_CACHES, in_use_s: float = IN_USE_S,
          now: float | None = None) -> list:
    """Remove the source versions' cache folders under ``root`` that are neither
    ``current``, nor among the ``keep`` most recently used, nor used within ``in_use_s``
    seconds of ``now``.

    Parameters
    ----------
    root : str or path
        The folder of the versions' folders (:data:`CACHE_ROOT`).
    current : str or path
        This process's folder: kept whatever its age.
    keep : int
        How many of the most recently used (modified) folders are kept, ``current`` among
        them when it is one of them.
    in_use_s : float
        A folder used this recently is kept too.
    now : float, optional
        The time to measure ages from (default: the clock's).

    Returns
    -------
    list of str
        The paths removed.  Only folders named as :func:`source_hash` names them (16
        lowercase hex digits) are candidates; anything else under ``root`` is left.
    """
    now = time.time() if now is None else now
    folders = []
    for entry in os.scandir(root):
        if entry.is_dir(follow_symlinks=False) and _VERSION_FOLDER.match(entry.name):
            folders.append((entry.stat().st_mtime, entry.path))
    folders.sort(reverse=True)
    current = os.path.abspath(current)
    removed = []
    for mtime, path in folders[keep:]:
        if os.path.abspath(path) != current and now - mtime > in_use_s:
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


def _mark_used(root: str, folder: str) -> None:
    """Make ``folder`` if need be and mark it used; a new one prunes the others."""
    try:
        new = not os.path.isdir(folder)
        os.makedirs(folder, exist_ok=True)
        os.utime(folder)
        if new:
            prune(root, folder)
    except OSError:      # a read-only home: numba then finds no cache either, as before
        pass


CACHE_ROOT = None
if "NUMBA_CACHE_DIR" not in os.environ:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    CACHE_ROOT = os.path.join(base, "smc68k", "numba")
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(CACHE_ROOT, source_hash())
    _mark_used(CACHE_ROOT, os.environ["NUMBA_CACHE_DIR"])
    if "numba" in sys.modules:   # numba read its configuration already: tell it too
        sys.modules["numba"].config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]

#: What the command line says when the first kernel compiles (the cache missed).
COMPILE_NOTICE = ("smc68k: compiling the kernels, once per installation (about 20 s, and "
                  "3 to 4 minutes more for ieee32's compiled lb1sf68; numba's cache: {cache}) "
                  "...")


def compile_notice(stream=None):
    """A numba event listener that writes :data:`COMPILE_NOTICE` once, at the first compile
    of one of this package's functions, to ``stream()`` (default: the current
    ``sys.stderr``) when that is a terminal.

    Quiet on a warm cache (numba loads cached code without a compile event) and when
    stderr is a file or a pipe: a script or a test that reads stderr sees only the
    command's own lines.
    """
    from numba.core import event

    class Notice(event.Listener):
        said = False

        def on_start(self, ev):
            func = getattr(ev.data.get("dispatcher"), "py_func", None)
            if self.said or not getattr(func, "__module__", "").startswith("smc68k."):
                return
            self.said = True
            out = sys.stderr if stream is None else stream()
            if getattr(out, "isatty", lambda: False)():
                out.write(COMPILE_NOTICE.format(cache=os.environ.get("NUMBA_CACHE_DIR"))
                          + "\n")
                out.flush()

        def on_end(self, ev):
            pass

    return Notice()


_NOTICE = []


def announce_compiling() -> None:
    """Register :func:`compile_notice`'s listener with numba, once per process."""
    if not _NOTICE:
        from numba.core import event
        _NOTICE.append(compile_notice())
        event.register("numba:compile", _NOTICE[0])


def specialize(module_name: str, bindings: dict, key: str):
    """A private copy of module ``module_name`` whose globals ``bindings`` are set before its
    jitted functions compile, with its own numba cache folder ``key``.

    Numba freezes a global into the compiled code and caches the result by source file
    and signature; a generic kernel that calls a format's kernel through a global (the
    executor calling ``real_op``) therefore needs one compiled copy per format, kept in a
    folder of its own so that copies of the same source never share a cache entry.  The
    copy is registered in ``sys.modules`` under ``<module_name>__<key>`` (numba's cache
    reloads a function's environment by its module name).
    """
    import importlib.util

    import numba

    name = f"{module_name}__{key.replace('-', '_').replace('.', '_')}"
    if name in sys.modules:
        return sys.modules[name]
    origin = importlib.util.find_spec(module_name).origin
    spec = importlib.util.spec_from_file_location(name, origin)
    module = importlib.util.module_from_spec(spec)
    module.__dict__.update(bindings)
    sys.modules[name] = module
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = os.path.join(saved or os.environ["NUMBA_CACHE_DIR"], "units", key)
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    finally:
        numba.config.CACHE_DIR = saved
    return module
