"""Dask for the sweep: a client on a local cluster (or the user's), and a warm-up per worker.

The local cluster's scheduler, workers and nannies listen on 127.0.0.1 only, with no
dashboard: the default sweep opens nothing beyond this machine; their scratch space is a
folder of the sweep's own, removed when it ends.
"""
from __future__ import annotations

import logging
import re
import tempfile
from contextlib import contextmanager

import dask
from distributed import Client, LocalCluster, WorkerPlugin

from smc68k.emulator.errors import ConfigError
from smc68k.tools.studies.sweep_run import warm_up

__all__ = ["client_for", "scheduler_address", "WarmUp", "LOCALHOST", "CONNECT_TIMEOUT_S"]

LOCALHOST = "127.0.0.1"


class WarmUp(WorkerPlugin):
    """Runs a few samples of every format variant of the sweep when a worker starts (and on
    every worker present when it is registered), so numba's loading or compiling is paid
    once per worker process, never inside a task."""

    def __init__(self, base, variants):
        self.base, self.variants = base, variants

    def setup(self, worker):
        warm_up(self.base, self.variants)


#: Seconds to wait for an existing scheduler to answer.
CONNECT_TIMEOUT_S = 10
_ADDRESS = re.compile(r"^(?:tcp://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.-]+):(\d+)$")


def scheduler_address(text: str) -> str:
    """``text`` as a scheduler address ``tcp://HOST:PORT``, or a ConfigError naming
    ``--scheduler`` and the form."""
    m = _ADDRESS.match(str(text).strip())
    if not m or not 1 <= int(m.group(2)) <= 65535:
        raise ConfigError("--scheduler", "an address tcp://HOST:PORT (PORT 1 to 65535)", text)
    return f"tcp://{m.group(1)}:{m.group(2)}"


@contextmanager
def client_for(scheduler=None, workers: int = 2):
    """A Dask client: on the cluster at ``scheduler`` (an address such as
    ``tcp://10.0.0.5:8786``), else on a local cluster of ``workers`` processes, one thread
    each (the loop holds the GIL), closed at the end.  A scheduler that does not answer
    within :data:`CONNECT_TIMEOUT_S` is a ConfigError naming it."""
    if scheduler:
        address = scheduler_address(scheduler)
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            raise ConfigError("--scheduler", f"a Dask scheduler answering within "
                                             f"{CONNECT_TIMEOUT_S} s",
                              f"{address}: {type(exc).__name__}: {exc}") from None
        with client:
            yield client
        return
    # the workers' statistical profiler samples the task thread every 10 ms and takes the
    # GIL to do it: off, it costs the loop nothing.  The scheduler's, nannies' and workers'
    # scratch folders (and their lock files) go to a folder of this sweep, removed at the
    # end, not to the temporary directory's shared dask-scratch-space.
    with tempfile.TemporaryDirectory(prefix="smc68k-dask-", ignore_cleanup_errors=True) as scratch:
        with dask.config.set({"distributed.worker.profile.enabled": False,
                              "temporary-directory": scratch}):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host=LOCALHOST, dashboard_address=None,
                                   silence_logs=logging.ERROR, local_directory=scratch)
        try:
            with Client(cluster) as client:
                client.wait_for_workers(workers)   # so that every one is warmed before tasks
                yield client
        finally:
            cluster.close()
