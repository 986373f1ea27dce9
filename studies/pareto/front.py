"""Pieces shared by every front: eps placement, points re-evaluated by formulations, the :class:`Front`."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from formulations.model.quartercar import OUTPUTS
from formulations.problems.pareto import ParetoProblem, nondominated

from .adapter import provenance
from .quality import front_ratios, hypervolume
from .results import Evaluations, Front, FrontPoint
from .settings import REFERENCE_POINT


def eps_grid(pilot_ba, pilot_dtl, n: int, snap_to: float | None = None) -> np.ndarray:
    """``n`` BA bounds, equally spaced in arc length along the piecewise-linear pilot front
    (objectives normalised by their ranges), ascending; the one nearest ``snap_to`` is moved
    onto it when ``snap_to`` lies strictly inside."""
    ba, dtl = np.asarray(pilot_ba, float), np.asarray(pilot_dtl, float)
    order = np.argsort(ba)
    ba, dtl = ba[order], dtl[order]
    lo, hi = ba[0], ba[-1]
    if n < 2 or hi <= lo:
        grid = np.full(max(n, 1), hi)
    else:
        span_d = max(np.ptp(dtl), 1e-300)
        seg = np.hypot(np.diff(ba) / (hi - lo), np.diff(dtl) / span_d)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        grid = np.interp(np.linspace(0.0, s[-1], n), s, ba)
        grid[0], grid[-1] = lo, hi
    if snap_to is not None and n > 2 and grid[0] < snap_to < grid[-1]:
        i = int(np.argmin(np.abs(grid[1:-1] - snap_to))) + 1
        grid[i] = snap_to
        grid = np.sort(grid)
    return grid


def make_point(pp: ParetoProblem, x, eps, status, solver, seed, origin) -> FrontPoint:
    """A front point, re-evaluated through formulations (the arbiter), with provenance."""
    x = np.clip(np.asarray(x, dtype=float), pp.lower, pp.upper)
    rms = pp.rms(x)
    feasible = rms is not None and pp.feasible(x)
    return FrontPoint(provenance=provenance(pp), solver=solver, seed=seed, origin=origin,
                      eps_BA=None if eps is None else float(eps), x=tuple(x.tolist()), values=pp.values(x),
                      rms=None if rms is None else {k: float(rms[k]) for k in OUTPUTS},
                      ratios=pp.ratios(rms) if rms is not None else None, feasible=bool(feasible), status=status)


def finish(pp: ParetoProblem, points, paper_eps, method: str, evaluations: Evaluations, wall_s: float,
           **extra) -> Front:
    """The :class:`Front`: feasible, non-dominated points sorted by BA; the eps = BA_pas point marked.

    ``extra`` are the method's own fields of :class:`Front` (``settings``, ``eps_grid``, ...).
    """
    feas = [p for p in points if p.feasible]
    if feas:
        mask = nondominated(np.array([[p.ba, p.dtl] for p in feas]))
        kept = sorted((p for p, m in zip(feas, mask) if m), key=lambda p: p.ba)
    else:
        kept = []
    paper_point = None
    if paper_eps is not None:
        cands = [p for p in feas if p.eps_BA is not None and math.isclose(p.eps_BA, paper_eps, rel_tol=1e-12)]
        if cands:
            best = min(cands, key=lambda p: p.dtl)
            paper_point = replace(best, paper_problem=True, meets_table2_problem=bool(best.dtl <= pp.baseline()["DTL"]))
            kept = [replace(p, paper_problem=True) if p.x == best.x else p for p in kept]
    return Front(label=pp.label, method=method, names=tuple(pp.names), provenance=provenance(pp),
                 baseline_rms={k: float(v) for k, v in pp.baseline().items()}, points=tuple(kept),
                 n_dominated=len(feas) - len(kept), n_infeasible=len(points) - len(feas), paper_point=paper_point,
                 evaluations=evaluations, wall_s=wall_s, hypervolume=hypervolume(front_ratios(kept)),
                 reference_point=tuple(REFERENCE_POINT), **extra)
