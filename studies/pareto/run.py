"""Drivers: one front, the fronts of several networks with their quality, and the study's all-networks entry point."""
from __future__ import annotations

import contextlib
import os
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from formulations.errors import InputError
from formulations.operating_point import OperatingPoint
from formulations.paper import data as paper
from formulations.paper.presets import PRESETS
from formulations.problems.pareto import ParetoProblem, pareto_problem

from .curve import PassiveCurve
from .dominance import dominance
from .network import network_front
from .output import markdown, summary_rows, write_outputs
from .passive import passive_front
from .protection import dask_client
from .results import Front, FrontSet
from .settings import DEFAULTS, NETWORKS, REFERENCE_POINT


def preset_hints(pp: ParetoProblem, network) -> list:
    """Anchor hints: the paper's Table 2 values (presets) and the box centre."""
    hints = [0.5 * (pp.lower + pp.upper)]
    if network in paper.TABLE2_SI:
        v = paper.TABLE2_SI[network]
        hints.append(np.log10([v[n] for n in pp.names]))
    return hints


def _bar(total, desc, progress):
    return tqdm(total=total, desc=desc, unit="solve", file=sys.stderr, disable=not progress, leave=False)


def compute_front(network: str | None, points: int = DEFAULTS["points"], point: OperatingPoint | None = None,
                  client=None, n_starts: int = DEFAULTS["n_starts"], seed: int = DEFAULTS["seed"],
                  progress: bool = True, budget: int = DEFAULTS["budget"],
                  anchor_starts: int = DEFAULTS["anchor_starts"]) -> Front:
    """Front of one network (preset or netlist text) or, with ``network=None``, the conventional one."""
    pp = pareto_problem(network, point)
    if network is None:
        with contextlib.closing(_bar(points, "Z0", progress)) as bar:
            return passive_front(pp, points, progress=bar)
    hints = preset_hints(pp, network)
    total = (len(hints) + anchor_starts) * 2 + max(6, points // 3) + points * (1 + n_starts)
    with contextlib.closing(_bar(total, str(network)[:20], progress)) as bar:
        return network_front(pp, points, client, n_starts, anchor_starts, budget, seed, hints=hints, progress=bar)


def analyse(fronts: dict, curve: PassiveCurve) -> dict:
    """Every network front of ``fronts`` with its dominance over the conventional one (``fronts["Z0"]``)."""
    conv = fronts["Z0"]
    return {name: f if name == "Z0" else f.with_dominance(dominance(f, curve, conv)) for name, f in fronts.items()}


def run_fronts(networks, points: int = DEFAULTS["points"], point: OperatingPoint | None = None,
               n_starts: int = DEFAULTS["n_starts"], seed: int = DEFAULTS["seed"], progress: bool = True,
               scheduler=None, budget: int = DEFAULTS["budget"],
               anchor_starts: int = DEFAULTS["anchor_starts"]) -> FrontSet:
    """Fronts of ``networks`` (preset names or netlists) plus the conventional one, and their quality.

    One Dask cluster (``scheduler``, see :func:`~studies.pareto.protection.dask_client`) serves all
    networks. Every network front of the returned :class:`FrontSet` (``"Z0"`` the conventional
    one) carries its ``dominance`` against the conventional one.

    Parameters
    ----------
    networks : iterable of str
        Preset names or netlist texts (``None`` entries are skipped: the conventional front is
        always computed).
    points : int, default 30
        Points per front (at least 2).
    point : OperatingPoint, optional
        Default :meth:`OperatingPoint.at`.
    n_starts : int, default 2
        Scrambled-Sobol IPOPT starts protecting each point.
    seed : int, default 0
        Seed of the starts.
    progress : bool, default True
        tqdm bars on stderr.
    scheduler : None, str or distributed.Client, optional
        ``None`` a new local Dask cluster (closed afterwards), ``"tcp://HOST:PORT"`` an existing
        one, ``"sync"`` no Dask (every solve in this process), or a ``Client``.
    budget : int, default 300
        IPOPT iteration limit per solve.
    anchor_starts : int, default 8
        Extra starts of each of the two anchor solves.

    Returns
    -------
    FrontSet

    Raises
    ------
    InputError
        For ``points`` < 2, an unknown preset or a malformed netlist (before any cluster starts).

    Examples
    --------
    The conventional front alone (the damper's exact 1-D problem; no Dask):

    >>> fronts = run_fronts([], points=4, progress=False)
    >>> list(fronts.fronts), len(fronts.fronts["Z0"].points)
    (['Z0'], 4)
    """
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise InputError(f"points must be an integer >= 2, got {points!r}")
    point = OperatingPoint.at() if point is None else point
    t0 = time.perf_counter()
    nets = [n for n in networks if n is not None]
    pp0 = pareto_problem(None, point)
    for n in nets:      # bad netlists fail here, before any cluster starts
        pareto_problem(n, point)
    with contextlib.closing(tqdm(total=len(nets) + 1, desc="pareto", unit="front", file=sys.stderr,
                                 disable=not progress)) as bar:
        bar.set_postfix_str("Z0")
        curve = PassiveCurve(pp0)
        fronts = {"Z0": passive_front(pp0, points, curve=curve)}
        bar.update(1)
        t_c = 0.0
        if nets:
            with dask_client(scheduler) as client:
                t_c = time.perf_counter() - t0
                for n in nets:
                    bar.set_postfix_str(str(n)[:24])
                    fronts[n] = compute_front(n, points, point, client, n_starts, seed, progress, budget,
                                              anchor_starts)
                    bar.update(1)
    return FrontSet(fronts=analyse(fronts, curve), point=point, wall_s=time.perf_counter() - t0,
                    cluster_startup_s=t_c, reference_point=tuple(REFERENCE_POINT))


def all_fronts(out_dir, points: int = DEFAULTS["points"], point: OperatingPoint | None = None,
               n_starts: int = DEFAULTS["n_starts"], seed: int = DEFAULTS["seed"], progress: bool = True,
               scheduler=None, networks=NETWORKS, run: FrontSet | None = None) -> dict:
    """All nine networks and the conventional front in one run and one figure (the study's entry point).

    Writes ``pareto_all.{csv,png,json}`` and ``pareto_all_summary.md`` to ``out_dir`` and returns a
    JSON-able summary: ``markdown``, ``figures`` (paths relative to the parent of ``out_dir``,
    where the study report lives), ``files``, per-front ``summary`` rows, ``hypervolume`` per front,
    ``wall_s``, ``operating_point``. ``run`` (from :func:`run_fronts`) skips the computation.
    """
    networks = list(networks)
    bad = [n for n in networks if n not in PRESETS]
    if bad:
        raise InputError(f"unknown preset(s) {', '.join(bad)}; known: {', '.join(PRESETS)}")
    if run is None:
        run = run_fronts(networks, points, point, n_starts, seed, progress, scheduler)
    files = write_outputs(out_dir, run, "pareto_all", f"Comfort vs tyre load, all networks, {run.speed_m_s:g} m/s "
                                                     "(SWS <= SWS_pas; dotted: BA_pas)")
    rel = os.path.relpath(files["png"], Path(out_dir).parent)
    return {"markdown": markdown(run), "figures": {"Pareto fronts, all networks": rel},
            "files": files, "summary": summary_rows(run),
            "hypervolume": {k: f.hypervolume for k, f in run.fronts.items()},
            "wall_s": run.wall_s, "cluster_startup_s": run.cluster_startup_s,
            "reference_point": list(REFERENCE_POINT), "speed_m_s": run.speed_m_s, "points": points,
            "operating_point": run.point.to_dict()}
