"""Pieces shared by every front: eps placement, points re-evaluated by formulations, the front dict."""
from __future__ import annotations

import math

import numpy as np

from formulations.problems.pareto import ParetoProblem, nondominated
from formulations.model.quartercar import OUTPUTS

from .adapter import Budget, provenance
from .quality import front_ratios, hypervolume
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


def _point(pp: ParetoProblem, x, eps, status, solver, seed, origin) -> dict:
    """A front point, re-evaluated through formulations (the arbiter), with provenance."""
    x = np.clip(np.asarray(x, dtype=float), pp.lower, pp.upper)
    rms = pp.rms(x)
    feasible = rms is not None and pp.feasible(x)
    ratios = pp.ratios(rms) if rms is not None else None
    return {**provenance(pp), "solver": solver, "seed": seed, "origin": origin,
            "eps_BA": None if eps is None else float(eps), "x": x.tolist(), "values": pp.values(x),
            "rms": None if rms is None else {k: float(rms[k]) for k in OUTPUTS},
            "ratios": ratios, "feasible": bool(feasible), "status": status, "paper_problem": False}


def _finish(pp, points, paper_eps, method, budget, wall_s, extra=None) -> dict:
    """Front dict: feasible, non-dominated points sorted by BA; the eps = BA_pas point marked."""
    feas = [p for p in points if p["feasible"]]
    rejected = len(points) - len(feas)
    if feas:
        objs = np.array([[p["rms"]["BA"], p["rms"]["DTL"]] for p in feas])
        mask = nondominated(objs)
        kept = sorted((p for p, m in zip(feas, mask) if m), key=lambda p: p["rms"]["BA"])
    else:
        kept = []
    paper_point = None
    if paper_eps is not None:
        cands = [p for p in feas if p["eps_BA"] is not None and math.isclose(p["eps_BA"], paper_eps, rel_tol=1e-12)]
        if cands:
            paper_point = dict(min(cands, key=lambda p: p["rms"]["DTL"]))
            base = pp.baseline()
            paper_point["meets_table2_problem"] = bool(paper_point["rms"]["DTL"] <= base["DTL"])
            for p in kept:
                if p["x"] == paper_point["x"]:
                    p["paper_problem"] = True
            paper_point["paper_problem"] = True
    out = {**provenance(pp), "label": pp.label, "method": method, "names": list(pp.names),
           "baseline_rms": {k: float(v) for k, v in pp.baseline().items()},
           "points": kept, "n_dominated": len(feas) - len(kept), "n_infeasible": rejected,
           "paper_point": paper_point, "evaluations": budget.as_dict() if isinstance(budget, Budget) else budget,
           "wall_s": wall_s, "hypervolume": hypervolume(front_ratios(kept)), "reference_point": list(REFERENCE_POINT)}
    if extra:
        out.update(extra)
    return out
