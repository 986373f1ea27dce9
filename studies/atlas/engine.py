"""The atlas on Dask: one task per network, checkpointed per network, resumed after an interruption.

Where the tasks run (``scheduler``):

* ``None`` (default): a new ``distributed.LocalCluster`` of :data:`LOCAL_WORKERS` worker processes
  with one thread each, closed afterwards;
* ``"tcp://HOST:PORT"``: an existing cluster, left running (it may span machines: the workers
  need the project installed, nothing else -- they return results and only this client writes);
* ``"sync"``: in this process, no Dask (tests, debugging).

Results are collected with ``distributed.as_completed`` and appended to ``OUT/atlas.jsonl`` as
they arrive. If a worker dies mid-task the scheduler runs the task again elsewhere; its future
still completes once, and the store writes a network at most once.
"""
from __future__ import annotations

import logging
import time
from pathlib import Path

from tqdm import tqdm

from formulations.atlas import enumerate_networks
from formulations.operating_point import OperatingPoint
from formulations.problems.retuned import best_damper

from .families import families
from .output import write_outputs
from .record import result_key
from .result import AtlasResult
from .solve import DEFAULT_SEED, DEFAULT_STARTS, EXPLORE_ROUTE, MAX_ITER, solve_network
from .store import AtlasStore

LOCAL_WORKERS = 2
DEFAULT_OUT = "results/atlas"
CORNERS = "kind-wise (all inductors, all capacitors and the resistor each on one bound)"


def run_atlas(max_reactive: int = 4, starts: int = DEFAULT_STARTS, point: OperatingPoint | None = None,
              scheduler: str | None = None, out_dir=DEFAULT_OUT, progress: bool = True, seed: int = DEFAULT_SEED,
              max_iter: int = MAX_ITER, write: bool = True, explore_route: str = EXPLORE_ROUTE) -> AtlasResult:
    """Optimise, verify, reduce and rank every network with one resistor and up to ``max_reactive``
    reactive elements.

    Parameters
    ----------
    max_reactive : int, default 4
        0..4 (:func:`formulations.atlas.enumerate_networks`).
    starts : int
        Sobol starts per network (the kind-wise corners are added).
    point : OperatingPoint, optional
        Operating point (default :meth:`OperatingPoint.at`).
    scheduler : str, optional
        ``None`` (a local cluster), ``"tcp://HOST:PORT"`` or ``"sync"`` (module docstring).
    out_dir : str or pathlib.Path, default "results/atlas"
        Checkpoint ``atlas.jsonl`` (a rerun resumes from it) and, with ``write``, ``atlas.md``,
        ``.csv``, ``.json``, ``.png``.
    progress : bool, default True
        tqdm bar on stderr.
    seed, max_iter : int
        Seed of the starts, and IPOPT's iteration limit per start.
    write : bool, default True
        Write the report files besides the checkpoint.
    explore_route : str
        CasADi route of the starts; the best start is polished on the accurate route
        (:mod:`studies.atlas.solve`).

    Returns
    -------
    AtlasResult

    Raises
    ------
    InputError
        For ``max_reactive`` outside 0..4.

    Examples
    --------
    The five networks of one resistor and at most one reactive element, in this process:

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = run_atlas(max_reactive=1, starts=2, scheduler="sync", out_dir=d, progress=False, write=False)
    >>> len(res.networks), res.ranked()[0].name
    (5, 'R | C1')
    """
    t0 = time.perf_counter()
    point = point if point is not None else OperatingPoint.at()
    networks = enumerate_networks(max_reactive)
    out = Path(out_dir)
    store = AtlasStore(out / "atlas.jsonl")
    key = {net.name: result_key(net.name, point, starts, seed, max_iter, explore_route) for net in networks}
    todo = [net for net in networks if key[net.name] not in store]
    bar = tqdm(total=len(networks), initial=len(networks) - len(todo), desc="atlas", unit="network",
               disable=not progress, leave=False)
    timing: dict = {}
    try:
        # the largest networks first: they take longest, so the last tasks are short ones
        todo.sort(key=lambda n: -(n.n_L + n.n_C))
        for res in _results(todo, (point, starts, seed, max_iter, explore_route), scheduler, timing):
            store.add(res)
            bar.set_postfix_str(res.name, refresh=False)
            bar.update(1)
    finally:
        bar.close()
    results = tuple(store.get(key[net.name]) for net in networks)
    fams, z0_star = families(results), best_damper(point)
    result = AtlasResult(point=point, networks=results, families=fams, z0_star=z0_star,
                         settings={"max_reactive": int(max_reactive), "starts": int(starts), "seed": int(seed),
                                   "max_iter": int(max_iter), "corners": CORNERS, "explore_route": explore_route},
                         n_solved=len(todo), n_resumed=len(networks) - len(todo),
                         wall_s=time.perf_counter() - t0, cluster_startup_s=timing.get("cluster_startup_s", 0.0),
                         scheduler=("none: every network resumed" if not todo
                                    else scheduler or f"LocalCluster({LOCAL_WORKERS} workers)"))
    if write:
        write_outputs(result, out)
    return result


def _results(todo, args, scheduler, timing):
    """Yield each network's result as it finishes (any order)."""
    if not todo:
        return
    if scheduler == "sync":
        for net in todo:
            yield solve_network(net, *args)
        return
    from distributed import Client, LocalCluster, as_completed  # heavy: only a distributed run needs it

    t0 = time.perf_counter()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=LOCAL_WORKERS, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
    client = Client(cluster if cluster is not None else scheduler)
    timing["cluster_startup_s"] = time.perf_counter() - t0
    try:
        futures = [client.submit(solve_network, net, *args, pure=False) for net in todo]
        for fut in as_completed(futures):
            yield fut.result()
            fut.release()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


__all__ = ["DEFAULT_OUT", "LOCAL_WORKERS", "run_atlas"]
