"""Import the project first, so numba's cache is keyed to the source before any test imports numba.

Hypothesis profiles: every hypothesis test of the suite takes its example count from the
active profile unless it sets its own ``max_examples``.  In the property suite
(tests/test_props_*.py) only the closed-loop properties set one, a quarter of the
profile's (``LOOP`` in tests/test_props_loop.py).

- ``ci`` (the default): 100 examples a property, 25 for the closed-loop ones,
  derandomized (the same examples every run, as CI needs), no deadline (the first
  example of a test may compile numba kernels).
- ``thorough``: ``SMC68K_HYPOTHESIS=thorough python3 -m pytest -q tests/test_props_*.py``;
  1000 examples a property, 250 for the closed-loop ones, random seeds, no deadline.

README.md ("Property tests of quantization") states the same counts and the suite's times.

The m68k cross toolchain.  Off CI, a test that needs a part of it the machine lacks
skips with the reason the project gives (``ToolMissing``: ieee32's costs run libgcc's
code; ``ToolchainMissing``: an assembler or linker; a ``skipif`` on
``emulator.iss.toolchain.missing()``).  On CI (the environment variable ``CI`` set to
1, true, yes or on, as CI services set it) each of these is a failure instead: CI
installs the toolchain, so a skip there means its detection is broken, and a suite that
skipped would pass unchecked.
"""
import os

import pytest
from hypothesis import settings

import smc68k.emulator  # noqa: F401
from smc68k.emulator.errors import ToolMissing
from smc68k.emulator.iss.toolchain import ToolchainMissing

ON_CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes", "on")
# words every skip reason for a missing tool carries (toolchain.missing()'s messages name
# the tool and how to install it; the tests' own reasons name what they need)
_TOOL_WORDS = ("m68k", "machine68k", "libgcc", "lb1sf68", "toolchain", "chromium", "mkdocs",
               "free pascal")


def _for_a_tool(reason: str) -> bool:
    """Whether a skip's reason is a missing part of the cross toolchain."""
    return any(w in reason.lower() for w in _TOOL_WORDS)


def _skip_reason(report) -> str:
    """The reason of a skipped report (its long representation is (path, line, reason))."""
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2]).removeprefix("Skipped: ")
    return str(longrepr)


def _fail_on_ci(report) -> None:
    """On CI, a report skipped for a missing tool (the cross toolchain, Chromium) becomes a
    failure that says why."""
    if not ON_CI or not report.skipped or hasattr(report, "wasxfail"):
        return
    reason = _skip_reason(report)
    if _for_a_tool(reason):
        report.outcome = "failed"
        report.longrepr = f"CI needs the cross toolchain, and this test skipped: {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_pyfunc_call(pyfuncitem):
    outcome = yield
    exc = outcome.excinfo[1] if outcome.excinfo else None
    if isinstance(exc, (ToolMissing, ToolchainMissing)):
        if ON_CI:
            outcome.force_exception(pytest.fail.Exception(
                f"CI needs the cross toolchain: {exc}", pytrace=False))
        else:
            outcome.force_exception(pytest.skip.Exception(f"needs the cross toolchain: {exc}",
                                                          _use_item_location=True))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    _fail_on_ci((yield).get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    _fail_on_ci((yield).get_result())


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """A two-worker Dask cluster on 127.0.0.1, for the tests that pass ``--scheduler``; its
    scratch space (and lock files) in a folder of the session's, not the shared temp dir."""
    distributed = pytest.importorskip("distributed",
                                      reason="needs the sweep extra (dask.distributed)")
    import dask.config
    from smc68k.tools.studies.sweep_cluster import LOCALHOST
    scratch = str(tmp_path_factory.mktemp("dask-scratch"))
    with dask.config.set({"temporary-directory": scratch}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     host=LOCALHOST, dashboard_address=None,
                                     local_directory=scratch) as cluster:
        yield cluster.scheduler_address


settings.register_profile("ci", max_examples=100, deadline=None, derandomize=True,
                          print_blob=True)
settings.register_profile("thorough", max_examples=1000, deadline=None, print_blob=True)

_PROFILE = os.environ.get("SMC68K_HYPOTHESIS", "ci")
if _PROFILE not in ("ci", "thorough"):
    raise RuntimeError(f"SMC68K_HYPOTHESIS: one of ci, thorough (got {_PROFILE!r})")
settings.load_profile(_PROFILE)
