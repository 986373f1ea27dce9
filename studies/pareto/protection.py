"""Dask protection of the front points: multi-start IPOPT solves from scrambled Sobol starts."""
from __future__ import annotations

import contextlib
import os

import numpy as np

from formulations.errors import InputError
from solvers import Result
from solvers.multistart import sobol_starts

from ..cluster import local_client, start_local_cluster
from .adapter import ipopt_solve


def protect_task(problem, starts, budget, seed) -> list[Result]:
    """IPOPT from each start (runs on a Dask worker; module level so that it pickles)."""
    return [ipopt_solve(problem, x, budget, seed) for x in starts]


def sobol(problem, n, seed) -> np.ndarray:
    """``n`` scrambled Sobol starts (log10 values) in the problem's box."""
    return sobol_starts(problem, n, seed) if n > 0 else np.zeros((0, problem.dim))


@contextlib.contextmanager
def dask_client(scheduler=None, n_workers=None):
    """A Dask client for the protection solves: ``None`` (new LocalCluster, closed afterwards),
    ``"tcp://..."`` (connect), ``"sync"`` (no Dask: yields None) or an existing Client."""
    if scheduler == "sync":
        yield None
        return
    from distributed import Client   # heavy: imported only when a cluster is wanted

    if isinstance(scheduler, Client):
        yield scheduler
        return
    if scheduler is None:
        cluster = start_local_cluster(n_workers or max(1, min(os.cpu_count() or 1, 2)))
        client = local_client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
        return
    if isinstance(scheduler, str) and scheduler.startswith("tcp://"):
        client = Client(scheduler)
        try:
            yield client
        finally:
            client.close()
        return
    raise InputError(f"scheduler must be None, 'sync' or 'tcp://HOST:PORT', got {scheduler!r}")


class Protector:
    """Submits protection solves to Dask (or runs them in-process on ``collect``)."""

    def __init__(self, client, budget):
        self.client, self.budget, self.jobs = client, budget, []

    def submit(self, key, problem, starts, seed):
        if self.client is None or not len(starts):
            self.jobs.append((key, None, (problem, starts, seed)))
        else:
            fut = self.client.submit(protect_task, problem, starts, self.budget, seed, pure=False)
            self.jobs.append((key, fut, None))

    def collect(self, on_done=None) -> dict:
        """{key: [Result]} once all are done; ``on_done(n_results)`` after each job."""
        out = {}
        for key, fut, local in self.jobs:
            out[key] = fut.result() if fut is not None else protect_task(local[0], local[1], self.budget, local[2])
            if on_done:
                on_done(len(out[key]))
        self.jobs = []
        return out
