"""Dask for the sweep: a client on a local cluster (or the user's), and a warm-up per worker.

The local cluster's scheduler, workers and nannies listen on 127.0.0.1 only, with no
dashboard: the default sweep opens nothing beyond this machine.
"""
from __future__ import annotations

import logging
from contextlib import contextmanager

import dask
from distributed import Client, LocalCluster, WorkerPlugin

from tools.sweep_run import warm_up

__all__ = ["client_for", "WarmUp", "LOCALHOST"]

LOCALHOST = "127.0.0.1"


class WarmUp(WorkerPlugin):
    """Runs a few samples of every format variant of the sweep when a worker starts (and on
    every worker present when it is registered), so numba's loading or compiling is paid
    once per worker process, never inside a task."""

    def __init__(self, base, variants):
        self.base, self.variants = base, variants

    def setup(self, worker):
        warm_up(self.base, self.variants)


@contextmanager
def client_for(scheduler=None, workers: int = 2):
    """A Dask client: on the cluster at ``scheduler`` (an address such as
    ``tcp://10.0.0.5:8786``), else on a local cluster of ``workers`` processes, one thread
    each (the loop holds the GIL), closed at the end."""
    if scheduler:
        with Client(scheduler) as client:
            yield client
        return
    # the workers' statistical profiler samples the task thread every 10 ms and takes the
    # GIL to do it: off, it costs the loop nothing
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               host=LOCALHOST, dashboard_address=None,
                               silence_logs=logging.ERROR)
    try:
        with Client(cluster) as client:
            client.wait_for_workers(workers)   # so that every one is warmed before tasks
            yield client
    finally:
        cluster.close()
