"""numba's cache folders: which ones :func:`jitcache.prune` keeps, and the compile notice.

The folders are made in a scratch root with modification times set relative to a fixed
``now``, so "most recently used" and "used within the hour" are exact; the notice is
held to a fake terminal (written once) and to a plain stream (never written).
"""
import io
import os
import subprocess
import sys
import time

from numba import njit
from numba.core import event

from smc68k.emulator import jitcache
from smc68k.emulator.jitcache import IN_USE_S, KEEP_CACHES, compile_notice, prune

NOW = 2_000_000_000.0
HOUR = 3600.0


def _version(i: int) -> str:
    """A source version's folder name as :func:`jitcache.source_hash` makes them."""
    return f"{i:016x}"


def _folder(root, name, age_s, is_dir=True):
    path = root / name
    if is_dir:
        path.mkdir()
        (path / "kernel.nbi").write_text("x")
    else:
        path.write_text("x")
    os.utime(path, (NOW - age_s, NOW - age_s))
    return path


def _names(root):
    return sorted(p.name for p in root.iterdir())


def test_prune_keeps_the_most_recent_and_removes_the_rest(tmp_path):
    # ages 1 h + 1 min, 2 h + 1 min, ...: none is in use, the first KEEP_CACHES are kept
    folders = [_folder(tmp_path, _version(i), (i + 1) * HOUR + 60) for i in range(KEEP_CACHES + 3)]
    current = folders[-1]                       # the oldest, but this process's own
    removed = prune(tmp_path, current, now=NOW)
    kept = {p.name for p in folders[:KEEP_CACHES]} | {current.name}
    assert set(_names(tmp_path)) == kept
    assert sorted(removed) == sorted(str(p) for p in folders[KEEP_CACHES:-1])


def test_prune_keeps_every_folder_used_within_the_hour(tmp_path):
    recent = [_folder(tmp_path, _version(i), 60 * (i + 1)) for i in range(KEEP_CACHES + 2)]
    edge = _folder(tmp_path, _version(100), IN_USE_S - 1)      # still in use
    stale = _folder(tmp_path, _version(101), IN_USE_S + 1)
    prune(tmp_path, recent[0], now=NOW)
    assert set(_names(tmp_path)) == {p.name for p in recent} | {edge.name}
    assert not stale.exists()


def test_prune_removes_only_the_source_versions_folders(tmp_path):
    old = 30 * 24 * HOUR
    for i in range(KEEP_CACHES):                 # the kept ones, all more recent
        _folder(tmp_path, _version(i), 2 * HOUR + i)
    others = [_folder(tmp_path, "units", old), _folder(tmp_path, "0123456789abcde", old),
              _folder(tmp_path, "0123456789abcdef0", old), _folder(tmp_path, "0123456789ABCDEF", old),
              _folder(tmp_path, "my-notes", old),
              _folder(tmp_path, "fedcba9876543210", old, is_dir=False)]   # a file, not a folder
    victim = _folder(tmp_path, "0123456789abcdef", old)
    removed = prune(tmp_path, tmp_path / _version(0), now=NOW)
    assert removed == [str(victim)]
    assert all(p.exists() for p in others)


def test_a_new_source_version_prunes_at_import(tmp_path):
    """The import that makes a new version's folder removes the stale ones (a process of
    its own: the cache folder is chosen once, when the package is first imported)."""
    root = tmp_path / "smc68k" / "numba"
    root.mkdir(parents=True)
    month_ago = time.time() - 30 * 24 * HOUR
    stale = [root / _version(i) for i in range(KEEP_CACHES + 2)]
    for i, path in enumerate(stale):
        path.mkdir()
        os.utime(path, (month_ago - i, month_ago - i))
    out = _python("import os, smc68k.emulator; print(os.environ['NUMBA_CACHE_DIR'])",
                  XDG_CACHE_HOME=str(tmp_path))
    current = out.strip()
    assert os.path.dirname(current) == str(root) and os.path.isdir(current)
    assert set(_names(root)) == ({p.name for p in stale[:KEEP_CACHES - 1]}
                                 | {os.path.basename(current)})


def _python(code: str, **env) -> str:
    """``code``'s standard output, run by a fresh interpreter without a NUMBA_CACHE_DIR of
    its own (the package picks its folder when first imported)."""
    env = {**{k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}, **env}
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=120, check=True).stdout


class FakeTerminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self):
        return True


def _fresh_kernel(module: str):
    """A jitted function never compiled before, that reads as defined in ``module``."""
    def kernel(x):
        return x + 1
    kernel.__module__ = module
    return njit(kernel)


def _compile_with(stream, modules):
    listener = compile_notice(lambda: stream)
    with event.install_listener("numba:compile", listener):
        for module in modules:
            _fresh_kernel(module)(1)
    return stream.getvalue()


def test_the_compile_notice_is_written_once_to_a_terminal():
    said = _compile_with(FakeTerminal(), ["smc68k.emulator.a", "smc68k.hostsim.b",
                                          "smc68k.emulator.c"])
    assert said.count("compiling the kernels") == 1
    assert said.endswith("\n") and len(said.splitlines()) == 1


def test_the_compile_notice_waits_for_one_of_the_packages_kernels():
    stream = FakeTerminal()
    assert _compile_with(stream, ["somebody_else"]) == ""
    assert "compiling the kernels" in _compile_with(stream, ["smc68k.emulator.a"])


def test_the_compile_notice_is_not_written_to_a_file_or_pipe():
    assert _compile_with(io.StringIO(), ["smc68k.emulator.a", "smc68k.emulator.b"]) == ""


def test_the_command_line_registers_the_notice_once(tmp_path):
    """announce_compiling twice, then a compile with a terminal for stderr: one notice (a
    process of its own, where no kernel of the package has compiled yet)."""
    said = _python(
        "import io, sys\n"
        "from numba import njit\n"
        "from smc68k.emulator import jitcache\n"
        "class Terminal(io.StringIO):\n"
        "    def isatty(self): return True\n"
        "jitcache.announce_compiling(); jitcache.announce_compiling()\n"
        "out, sys.stderr = sys.stderr, Terminal()\n"
        "def kernel(x): return x + 1\n"
        "kernel.__module__ = 'smc68k.emulator.k'\n"
        "njit(kernel)(1)\n"
        "print(sys.stderr.getvalue().count('compiling the kernels'))\n",
        XDG_CACHE_HOME=str(tmp_path))
    assert said.strip() == "1"
