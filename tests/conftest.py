"""Import the project first, so numba's cache is keyed to the source before any test imports numba.

Hypothesis profiles (the property suite, tests/test_props_*.py, takes its example counts
from them; tests that set their own ``max_examples`` keep it):

- ``ci`` (the default): 100 examples a property, derandomized (the same examples every run,
  as CI needs), no deadline (the first example of a test may compile numba kernels).
  The whole property suite (24 properties): 8 s on this 2-core machine with
  numba's cache warm (add 10-20 s when the loops' kernels must first compile).
- ``thorough``: ``SMC68K_HYPOTHESIS=thorough python3 -m pytest -q tests/test_props_*.py``;
  1000 examples a property (the closed-loop properties take a quarter of it), random
  seeds, no deadline.  Measured: 96 s on this machine.

Both apply to every hypothesis test of the suite (derandomized in ci), not only to the
property suite.

A test that needs a part of the m68k cross toolchain this machine lacks skips with the
reason the project gives (``ToolMissing``: ieee32's costs run libgcc's code;
``ToolchainMissing``: an assembler or linker), instead of failing.
"""
import os

import pytest
from hypothesis import settings

import emulator  # noqa: F401
from emulator.errors import ToolMissing
from emulator.iss.toolchain import ToolchainMissing


@pytest.hookimpl(hookwrapper=True)
def pytest_pyfunc_call(pyfuncitem):
    outcome = yield
    exc = outcome.excinfo[1] if outcome.excinfo else None
    if isinstance(exc, (ToolMissing, ToolchainMissing)):
        outcome.force_exception(pytest.skip.Exception(f"needs the cross toolchain: {exc}",
                                                      _use_item_location=True))


@pytest.fixture(scope="module")
def scheduler():
    """A two-worker Dask cluster on 127.0.0.1, for the tests that pass ``--scheduler``."""
    dask = pytest.importorskip("distributed", reason="needs the sweep extra (dask.distributed)")
    from tools.sweep_cluster import LOCALHOST
    with dask.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host=LOCALHOST,
                           dashboard_address=None) as cluster:
        yield cluster.scheduler_address


settings.register_profile("ci", max_examples=100, deadline=None, derandomize=True,
                          print_blob=True)
settings.register_profile("thorough", max_examples=1000, deadline=None, print_blob=True)

_PROFILE = os.environ.get("SMC68K_HYPOTHESIS", "ci")
if _PROFILE not in ("ci", "thorough"):
    raise RuntimeError(f"SMC68K_HYPOTHESIS: one of ci, thorough (got {_PROFILE!r})")
settings.load_profile(_PROFILE)
