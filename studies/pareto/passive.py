"""The exact front of the conventional suspension: 1-D eps-constraint over log10 c."""
from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from formulations.problems.pareto import ParetoProblem, nondominated

from .curve import PassiveCurve
from .front import eps_grid, finish, make_point
from .quality import is_monotone
from .results import Evaluations, Front
from .settings import DEFAULTS, PASSIVE_GRID


def passive_front(pp: ParetoProblem, points: int = DEFAULTS["points"], n_grid: int = PASSIVE_GRID,
                  progress=None, curve: PassiveCurve | None = None) -> Front:
    """The exact conventional front (sweeping c): eps-constraint in 1-D (see :mod:`studies.pareto`)."""
    if points < 2:
        raise ValueError(f"a front needs at least 2 points, got {points}")
    t0 = time.perf_counter()
    curve = curve or PassiveCurve(pp, n_grid)
    n0 = curve.n_evals
    base = pp.baseline()
    x_ba, x_dtl = curve.least_ba(), curve.solve("DTL")
    if x_ba is None or x_dtl is None:
        raise ValueError("no damper in the range meets SWS <= SWS_pas")
    ba_lo, ba_hi = pp.rms([x_ba])["BA"], pp.rms([x_dtl])["BA"]
    ok = np.array([curve.violation(r, None) <= 0 for r in curve.R])
    pts_grid = curve.R[ok][:, [0, 2]]
    nd = nondominated(pts_grid)
    paper_eps = base["BA"] if ba_lo < base["BA"] < ba_hi else None
    pilot = np.vstack([pts_grid[nd], [[ba_lo, pp.rms([x_ba])["DTL"]], [ba_hi, pp.rms([x_dtl])["DTL"]]]])
    pilot = pilot[(pilot[:, 0] >= ba_lo) & (pilot[:, 0] <= ba_hi)]
    grid = eps_grid(pilot[:, 0], pilot[:, 1], points, snap_to=paper_eps)
    grid[0], grid[-1] = ba_lo, ba_hi
    pts = []
    for e in grid:
        x = x_ba if e == ba_lo else curve.solve("DTL", float(e))
        if x is None:
            x = x_ba
        pts.append(make_point(pp, [x], float(e), "exact-1d", "grid+brent", None, "exact-1d"))
        if progress is not None:
            progress.update(1)
    n = curve.n_evals - n0
    front = finish(pp, pts, paper_eps, "exact-1d", Evaluations(solves=len(grid), n_evals=n),
                   time.perf_counter() - t0, eps_grid=tuple(float(e) for e in grid),
                   settings={"points": points, "n_grid": len(curve.grid)},
                   baseline_point=make_point(pp, [math.log10(pp.table2.baseline_damping_Ns_per_m)], None,
                                             "baseline", "-", None, "baseline c_pas"))
    return replace(front, monotone=is_monotone(front.points))
