"""The exact scalarised solutions of the 1-D conventional problem (log10 c of the damper)."""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from formulations.model.quartercar import OUTPUTS
from formulations.problems.pareto import ParetoProblem

from .settings import PASSIVE_GRID


#: marks the least-BA damper as not computed yet (None means "no feasible damper")
_UNSET = object()


class PassiveCurve:
    """Exact scalarised solutions of the 1-D conventional problem (log10 c)."""

    def __init__(self, pp: ParetoProblem, n_grid: int = PASSIVE_GRID):
        if not pp.passive:
            raise ValueError("PassiveCurve needs the conventional suspension (network=None)")
        self.pp, self.base = pp, pp.baseline()
        self.grid = np.linspace(pp.lower[0], pp.upper[0], n_grid)
        self.n_evals = 0
        self.R = np.array([self._rms_row(x) for x in self.grid])
        self._least_ba = _UNSET

    def _rms_row(self, x) -> np.ndarray:
        self.n_evals += 1
        r = self.pp.rms([x])
        return np.full(3, np.nan) if r is None else np.array([r[k] for k in OUTPUTS])

    def violation(self, row, eps) -> float:
        """max over constraints, ratio units (<= 0 feasible); +inf where not stable."""
        if not np.all(np.isfinite(row)):
            return np.inf
        v = row[1] / self.base["SWS"] - 1.0
        if eps is not None:
            v = max(v, (row[0] - eps) / self.base["BA"])
        return v

    def solve(self, objective: str, eps: float | None = None) -> float | None:
        """Exact argmin (log10 c) of ``objective`` s.t. SWS <= SWS_pas [and BA <= eps]; None if infeasible."""
        j = {"BA": 0, "DTL": 2}[objective]
        viol = np.array([self.violation(r, eps) for r in self.R])
        vals = np.where(viol <= 0, self.R[:, j], np.inf)
        cands = []
        if np.isfinite(vals).any():
            i = int(np.argmin(vals))
            cands.append(self.grid[i])
            lo_b, hi_b = self.grid[max(i - 1, 0)], self.grid[min(i + 1, len(self.grid) - 1)]
            for jn in (i - 1, i + 1):
                if 0 <= jn < len(self.grid) and viol[jn] > 0:
                    h = lambda x: min(self.violation(self._rms_row(x), eps), 1e6)  # noqa: E731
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
                    v = self.violation(row, eps)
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
            if self.violation(row, eps) <= 0 and row[j] < best_v:
                best, best_v = float(x), row[j]
        return best

    def least_ba(self) -> float | None:
        """log10 c of the least-BA feasible damper (cached)."""
        if self._least_ba is _UNSET:
            self._least_ba = self.solve("BA")
        return self._least_ba

    def dtl_at(self, ba: float) -> float | None:
        """The least DTL (N) any feasible damper reaches with BA <= ``ba``; None if none does."""
        x = self.solve("DTL", ba)
        return None if x is None else float(self.pp.rms([x])["DTL"])
