"""The atlas on Dask: one task per network, checkpointed per network, resumed after an interruption.

Where the tasks run (``scheduler``: ``None`` for a local cluster, ``"tcp://HOST:PORT"``, ``"sync"``)
is :class:`studies.cluster.TaskRunner`'s business. Results are appended to ``OUT/atlas.jsonl`` as
they arrive; the store writes a network at most once, even when a task ran twice.
"""
from __future__ import annotations

import time
from pathlib import Path

from tqdm import tqdm

from formulations.atlas import enumerate_networks
from formulations.operating_point import OperatingPoint
from formulations.problems.retuned import best_damper

from ..cluster import LOCAL_WORKERS, TaskRunner
from .families import families
from .output import write_outputs
from .record import result_key
from .result import AtlasResult
from .solve import DEFAULT_SEED, DEFAULT_STARTS, EXPLORE_ROUTE, MAX_ITER, solve_network
from .store import AtlasStore

DEFAULT_OUT = "results/atlas"
CORNERS = "kind-wise (all inductors, all capacitors and the resistor each on one bound)"


def run_atlas(max_reactive: int = 4, starts: int = DEFAULT_STARTS, point: OperatingPoint | None = None,
              scheduler: str | None = None, out_dir=DEFAULT_OUT, progress: bool = True, seed: int = DEFAULT_SEED,
              max_iter: int = MAX_ITER, write: bool = True, explore_route: str = EXPLORE_ROUTE) -> AtlasResult:
    """Optimise, verify, reduce and rank every network with one resistor and up to ``max_reactive``
    reactive elements.

    Parameters
    ----------
    max_reactive
        0..4 (:func:`formulations.atlas.enumerate_networks`).
    starts, seed, max_iter
        Sobol starts per network (the kind-wise corners are added), their seed, and IPOPT's
        iteration limit per start.
    explore_route
        CasADi route of the starts; the best start is polished on the accurate route
        (:mod:`studies.atlas.solve`).
    point
        Operating point (default :meth:`OperatingPoint.at`).
    scheduler
        ``None`` (a local cluster), ``"tcp://HOST:PORT"`` or ``"sync"`` (module docstring).
    out_dir
        Checkpoint ``atlas.jsonl`` and, with ``write``, ``atlas.md``, ``.csv``, ``.json``, ``.png``.
    progress
        tqdm bar on stderr.

    Returns
    -------
    AtlasResult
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
    with TaskRunner(scheduler) as run:
        yield from run.completed(solve_network, [(net, *args) for net in todo])
        timing["cluster_startup_s"] = run.startup_s


__all__ = ["DEFAULT_OUT", "LOCAL_WORKERS", "run_atlas"]
