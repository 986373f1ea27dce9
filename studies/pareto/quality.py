"""Quality of fronts: normalised objectives, hypervolume, monotonicity, dominance over the conventional front."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .settings import DOMINANCE_RTOL, REFERENCE_POINT

if TYPE_CHECKING:
    from .passive import PassiveCurve


def front_ratios(points) -> np.ndarray:
    """(n, 2) array of (BA / BA_pas, DTL / DTL_pas) of front points."""
    return np.array([[p["ratios"]["BA"], p["ratios"]["DTL"]] for p in points]).reshape(-1, 2)


def hypervolume(ratios, reference=REFERENCE_POINT) -> float:
    """Hypervolume of (BA/BA_pas, DTL/DTL_pas) points against ``reference`` (minimisation).

    Exact 2-D computation by ``moocore.hypervolume``; points not strictly better than the
    reference in both objectives add nothing.

    >>> hypervolume([[1, 3], [2, 2], [3, 1]], reference=(4, 4))
    6.0
    """
    import moocore

    P = np.asarray(ratios, dtype=float).reshape(-1, 2)
    ref = np.asarray(reference, dtype=float)
    P = P[np.all(np.isfinite(P), axis=1) & np.all(P < ref, axis=1)]
    if not len(P):
        return 0.0
    return float(moocore.hypervolume(P, ref=ref))


def is_monotone(points) -> bool:
    """BA strictly increasing and DTL strictly decreasing along the points (as sorted by BA)."""
    ba = np.array([p["rms"]["BA"] for p in points])
    dtl = np.array([p["rms"]["DTL"] for p in points])
    return bool(np.all(np.diff(ba) > 0) and np.all(np.diff(dtl) < 0))


def dominance(front: dict, curve: PassiveCurve, conventional: dict) -> dict:
    """The part of ``front`` that dominates the conventional front, and DTL reductions at equal BA.

    With DTL_conv(b) the exact least DTL of a feasible damper with BA <= b (1-D solve) and
    [BA_c_lo, BA_c_hi] the BA range of the conventional front, a point p dominates some
    conventional point iff BA_p <= BA_c_hi and DTL_p < DTL_conv(max(BA_p, BA_c_lo)); its margin
    is DTL_conv(max(BA_p, BA_c_lo)) - DTL_p. ``ba_range`` runs from the first to the last
    dominating point, each end moved to where the margin, interpolated linearly to the
    neighbouring point, changes sign (and capped at BA_c_hi). The DTL reduction at equal BA,
    ``DTL_conv(BA_p) - DTL_p``, is given for points inside the conventional BA range (N and %).
    """
    pts = front["points"]
    cb = [p["rms"]["BA"] for p in conventional["points"]]
    c_lo, c_hi = min(cb), max(cb)
    ba = np.array([p["rms"]["BA"] for p in pts], dtype=float)
    dtl = np.array([p["rms"]["DTL"] for p in pts], dtype=float)
    conv = np.array([np.nan if b > c_hi else (curve.dtl_at(max(b, c_lo)) or np.nan) for b in ba])
    margin = np.where(np.isfinite(conv), conv - dtl, -np.inf)
    dom = margin > DOMINANCE_RTOL * np.where(np.isfinite(conv), conv, 0.0)
    for i, p in enumerate(pts):
        inside = c_lo <= ba[i] <= c_hi and np.isfinite(conv[i])
        p["dominates_conventional"] = bool(dom[i])
        p["dtl_reduction_N"] = float(margin[i]) if inside else None
        p["dtl_reduction_pct"] = float(100 * margin[i] / conv[i]) if inside else None
    out = {"conventional_BA_range": [c_lo, c_hi], "ba_range": None, "n_dominating": int(dom.sum()),
           "contiguous": None, "max_dtl_reduction_N": None, "max_dtl_reduction_pct": None, "at_BA": None,
           "reaches_below_conventional_BA": bool(len(ba)) and bool(ba.min() < c_lo)}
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
        out["ba_range"] = [float(lo), float(min(hi, c_hi))]
        out["contiguous"] = bool(np.all(np.diff(idx) == 1))
        inside = [i for i in idx if pts[i]["dtl_reduction_N"] is not None]
        if inside:
            k = max(inside, key=lambda i: margin[i])
            out.update(max_dtl_reduction_N=float(margin[k]), max_dtl_reduction_pct=float(100 * margin[k] / conv[k]),
                       at_BA=float(ba[k]))
    pp_pt = front.get("paper_point")
    if pp_pt:
        d = curve.dtl_at(pp_pt["rms"]["BA"])
        out["at_BA_pas"] = {"BA": pp_pt["rms"]["BA"], "DTL": pp_pt["rms"]["DTL"], "DTL_conventional": d,
                            "reduction_N": None if d is None else d - pp_pt["rms"]["DTL"],
                            "reduction_pct": None if d is None else 100 * (d - pp_pt["rms"]["DTL"]) / d}
    return out
