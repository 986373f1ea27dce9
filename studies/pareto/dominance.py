"""Dominance of a network front over the exact conventional front."""
from __future__ import annotations

import numpy as np

from .curve import PassiveCurve
from .results import AtBAPas, Dominance, Front, PointMark
from .settings import DOMINANCE_RTOL


def dominance(front: Front, curve: PassiveCurve, conventional: Front) -> Dominance:
    """The part of ``front`` that dominates the conventional front, and DTL reductions at equal BA.

    With DTL_conv(b) the exact least DTL of a feasible damper with BA <= b (1-D solve) and
    [BA_c_lo, BA_c_hi] the BA range of the conventional front, a point p dominates some
    conventional point iff BA_p <= BA_c_hi and DTL_p < DTL_conv(max(BA_p, BA_c_lo)); its margin
    is DTL_conv(max(BA_p, BA_c_lo)) - DTL_p. ``ba_range`` runs from the first to the last
    dominating point, each end moved to where the margin, interpolated linearly to the
    neighbouring point, changes sign (and capped at BA_c_hi). The DTL reduction at equal BA,
    ``DTL_conv(BA_p) - DTL_p``, is given for points inside the conventional BA range (N and %).
    Attach it with :meth:`Front.with_dominance`.
    """
    pts = front.points
    cb = [p.ba for p in conventional.points]
    c_lo, c_hi = min(cb), max(cb)
    ba = np.array([p.ba for p in pts], dtype=float)
    dtl = np.array([p.dtl for p in pts], dtype=float)
    conv = np.array([np.nan if b > c_hi else (curve.dtl_at(max(b, c_lo)) or np.nan) for b in ba])
    margin = np.where(np.isfinite(conv), conv - dtl, -np.inf)
    dom = margin > DOMINANCE_RTOL * np.where(np.isfinite(conv), conv, 0.0)
    inside = [bool(c_lo <= ba[i] <= c_hi and np.isfinite(conv[i])) for i in range(len(pts))]
    marks = tuple(PointMark(bool(dom[i]), float(margin[i]) if inside[i] else None,
                            float(100 * margin[i] / conv[i]) if inside[i] else None) for i in range(len(pts)))
    ba_range = contiguous = max_n = max_pct = at_ba = None
    idx = np.flatnonzero(dom)
    if len(idx):
        def end(i, j):
            """BA where the margin changes sign between dominating point i and its neighbour j."""
            if not (0 <= j < len(pts)):
                return ba[i]
            if not np.isfinite(margin[j]):     # j lies beyond the conventional range
                if ba[j] <= c_hi:
                    return ba[i]
                # front interpolated at BA_c_hi against the conventional end point
                d_hi = np.interp(c_hi, [ba[i], ba[j]], [dtl[i], dtl[j]])
                return c_hi if d_hi < (curve.dtl_at(c_hi) or -np.inf) else ba[i]
            t = margin[i] / (margin[i] - margin[j])
            return float(ba[i] + t * (ba[j] - ba[i]))

        lo, hi = end(idx[0], idx[0] - 1), end(idx[-1], idx[-1] + 1)
        ba_range = (float(lo), float(min(hi, c_hi)))
        contiguous = bool(np.all(np.diff(idx) == 1))
        within = [i for i in idx if inside[i]]
        if within:
            k = max(within, key=lambda i: margin[i])
            max_n, max_pct, at_ba = float(margin[k]), float(100 * margin[k] / conv[k]), float(ba[k])
    at_pas = None
    if front.paper_point is not None:
        q = front.paper_point
        at_pas = AtBAPas(q.ba, q.dtl, curve.dtl_at(q.ba))
    return Dominance(conventional_BA_range=(c_lo, c_hi), ba_range=ba_range, n_dominating=int(dom.sum()),
                     contiguous=contiguous, max_dtl_reduction_N=max_n, max_dtl_reduction_pct=max_pct, at_BA=at_ba,
                     reaches_below_conventional_BA=bool(len(ba)) and bool(ba.min() < c_lo),
                     at_BA_pas=at_pas, marks=marks)
