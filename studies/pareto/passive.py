"""The exact front of the conventional suspension: 1-D eps-constraint over log10 c."""
from __future__ import annotations

import math
import time

import numpy as np

from formulations.problems.pareto import ParetoProblem, nondominated
from formulations.model.quartercar import OUTPUTS

from .front import _finish, _point, eps_grid
from .quality import is_monotone
from .settings import DEFAULTS, PASSIVE_GRID


class PassiveCurve:
    """Exact scalarised solutions of the 1-D conventional problem (log10 c)."""

    def __init__(self, pp: ParetoProblem, n_grid: int = PASSIVE_GRID):
        if not pp.passive:
            raise ValueError("PassiveCurve needs the conventional suspension (network=None)")
        self.pp, self.base = pp, pp.baseline()
        self.grid = np.linspace(pp.lower[0], pp.upper[0], n_grid)
        self.n_evals = 0
        self.R = np.array([self._rms_row(x) for x in self.grid])

    def _rms_row(self, x) -> np.ndarray:
        self.n_evals += 1
        r = self.pp.rms([x])
        return np.full(3, np.nan) if r is None else np.array([r[k] for k in OUTPUTS])

    def _violation(self, row, eps):
        """max over constraints, ratio units (<= 0 feasible); +inf where not stable."""
        if not np.all(np.isfinite(row)):
            return np.inf
        v = row[1] / self.base["SWS"] - 1.0
        if eps is not None:
            v = max(v, (row[0] - eps) / self.base["BA"])
        return v

    def solve(self, objective: str, eps: float | None = None) -> float | None:
        """Exact argmin (log10 c) of ``objective`` s.t. SWS <= SWS_pas [and BA <= eps]; None if infeasible."""
        from scipy.optimize import brentq, minimize_scalar

        j = {"BA": 0, "DTL": 2}[objective]
        viol = np.array([self._violation(r, eps) for r in self.R])
        vals = np.where(viol <= 0, self.R[:, j], np.inf)
        cands = []
        if np.isfinite(vals).any():
            i = int(np.argmin(vals))
            cands.append(self.grid[i])
            lo_b, hi_b = self.grid[max(i - 1, 0)], self.grid[min(i + 1, len(self.grid) - 1)]
            for jn in (i - 1, i + 1):
                if 0 <= jn < len(self.grid) and viol[jn] > 0:
                    h = lambda x: min(self._violation(self._rms_row(x), eps), 1e6)  # noqa: E731
                    xb = brentq(h, self.grid[i], self.grid[jn], xtol=1e-13, rtol=1e-14)
                    # step back into the feasible side until the arbiter agrees
                    for _ in range(60):
                        if h(xb) <= 0:
                            break
                        xb += 1e-13 * (self.grid[i] - self.grid[jn]) / abs(self.grid[i] - self.grid[jn])
                    cands.append(xb)
                    if jn < i:
                        lo_b = xb
                    else:
                        hi_b = xb
            if hi_b > lo_b:
                def fun(x):
                    row = self._rms_row(x)
                    v = self._violation(row, eps)
                    return row[j] if v <= 0 else self.R[i, j] * (1 + 1e3 * min(v, 1.0)) + 1.0

                res = minimize_scalar(fun, bounds=(lo_b, hi_b), method="bounded",
                                      options={"xatol": 1e-12, "maxiter": 200})
                cands.append(float(res.x))
        if eps is not None:     # the least-BA damper is feasible for every eps >= its BA
            x_ba = self.least_ba()
            if x_ba is not None:
                cands.append(x_ba)
        best, best_v = None, np.inf
        for x in cands:
            row = self._rms_row(x)
            if self._violation(row, eps) <= 0 and row[j] < best_v:
                best, best_v = float(x), row[j]
        return best

    def least_ba(self) -> float | None:
        """log10 c of the least-BA feasible damper (cached)."""
        if not hasattr(self, "_least_ba"):
            self._least_ba = self.solve("BA")
        return self._least_ba

    def dtl_at(self, ba: float) -> float | None:
        """The least DTL (N) any feasible damper reaches with BA <= ``ba``; None if none does."""
        x = self.solve("DTL", ba)
        return None if x is None else float(self.pp.rms([x])["DTL"])


def passive_front(pp: ParetoProblem, points: int = DEFAULTS["points"], n_grid: int = PASSIVE_GRID,
                  progress=None, curve: PassiveCurve | None = None) -> dict:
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
    ok = np.array([curve._violation(r, None) <= 0 for r in curve.R])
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
        pts.append(_point(pp, [x], float(e), "exact-1d", "grid+brent", None, "exact-1d"))
        if progress is not None:
            progress.update(1)
    out = _finish(pp, pts, paper_eps, "exact-1d", {"solves": len(grid), "n_evals": curve.n_evals - n0,
                                                   "n_grad_evals": 0, "n_hess_evals": 0,
                                                   "total": curve.n_evals - n0},
                  time.perf_counter() - t0,
                  {"eps_grid": [float(e) for e in grid], "settings": {"points": points, "n_grid": len(curve.grid)},
                   "baseline_point": _point(pp, [math.log10(pp.table2.baseline_damping_Ns_per_m)], None,
                                            "baseline", "-", None, "baseline c_pas")})
    out["monotone"] = is_monotone(out["points"])
    return out
