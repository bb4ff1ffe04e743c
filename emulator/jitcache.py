"""Numba's on-disk cache, keyed by the project's source.

Numba's ``cache=True`` checks only the file of the function it loads: a kernel
whose callee in another module changed would be loaded stale.  So the cache
lives in a folder named by a hash of every source file of the four packages and
of the data tables under ``emulator/`` (a kernel can freeze a table's content at
import: the FFP models pack ``ffp_bus.json``'s bus counts into their block
constants): any edit starts a fresh cache, and the same source always reuses it.
Imported first by each package (before numba reads its configuration).
A user's own ``NUMBA_CACHE_DIR`` is respected.
"""
import hashlib
import os
import sys

__all__ = ["source_hash", "specialize"]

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


if "NUMBA_CACHE_DIR" not in os.environ:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, "smc68k", "numba", source_hash())
    if "numba" in sys.modules:   # numba read its configuration already: tell it too
        sys.modules["numba"].config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]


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
