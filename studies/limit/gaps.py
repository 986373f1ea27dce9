"""How far a network front lies from the limit front of its degree, and the checks a run must pass.

Gap in BA at equal DTL: the limit front read as BA_lim(d), the least BA it reaches with DTL <= d
(linear between its points, constant at its least BA beyond its largest DTL; undefined below its
least DTL, where a network point would beat the limit). A network point (BA, DTL) has the gap
``BA / BA_lim(DTL) - 1`` (relative; 0 where it reaches the limit). The linear reading lies above a
convex front between its points, so on a coarse front the gap is an underestimate; the checks do
not use it: they ask that every point be weakly dominated by a point of the limit front
(:func:`~studies.limit.chain.dominated`), which the refinement makes exact where it matters.
"""
from __future__ import annotations

import numpy as np

from .chain import dominated
from .settings import REACH_RTOL, RTOL


def ba_at_dtl(points, dtl: float) -> float | None:
    """BA_lim(dtl) of the limit front ``points`` ((BA, DTL) pairs), or None below its least DTL.

    >>> ba_at_dtl([(1.0, 3.0), (2.0, 1.0)], 2.0), ba_at_dtl([(1.0, 3.0), (2.0, 1.0)], 5.0)
    (1.5, 1.0)
    >>> ba_at_dtl([(1.0, 3.0), (2.0, 1.0)], 0.5) is None
    True
    """
    P = np.array(sorted(points, key=lambda p: p[1]), dtype=float).reshape(-1, 2)
    if not len(P) or dtl < P[0, 1]:
        return None
    if dtl >= P[-1, 1]:
        return float(P[:, 0].min())
    # BA non-increasing in DTL along a front: the running minimum removes any dominated zigzag
    ba = np.minimum.accumulate(P[:, 0])
    return float(np.interp(dtl, P[:, 1], ba))


def dtl_at_ba(points, ba: float) -> float | None:
    """DTL_lim(ba), the least DTL the limit front ``points`` reaches with BA <= ``ba`` (linear between its
    points), or None left of its least BA.

    >>> dtl_at_ba([(1.0, 3.0), (2.0, 1.0)], 1.5), dtl_at_ba([(1.0, 3.0), (2.0, 1.0)], 4.0)
    (2.0, 1.0)
    """
    return ba_at_dtl([(d, b) for b, d in points], ba)


def gap_profile(limit, network) -> list[float | None]:
    """The relative BA gap at equal DTL of each network point ((BA, DTL) pairs) to the limit front."""
    out = []
    for ba, dtl in network:
        lim = ba_at_dtl(limit, dtl)
        out.append(None if lim is None else float(ba / lim - 1.0))
    return out


def undominated(points, limit, rtol: float = RTOL) -> list[int]:
    """Indices of ``points`` that no point of ``limit`` weakly dominates within ``rtol``."""
    return [i for i, q in enumerate(points) if not dominated(q, limit, rtol)]


def summary(limit, network) -> dict:
    """Largest and mean gap, where the largest is, the mean gap in each third of the limit front
    (``end_gaps``: comfort, middle, tyre load), the largest DTL excess at equal BA, how much of the
    front the network reaches, and the points the limit front does not dominate."""
    gaps = gap_profile(limit, network)
    defined = [(g, p) for g, p in zip(gaps, network) if g is not None]
    below = undominated(network, limit)
    dtl = [(d / lim - 1.0) for b, d in network if (lim := dtl_at_ba(limit, b)) is not None]
    out = {"gaps": gaps, "below": below, "max_gap": None, "mean_gap": None, "max_gap_at": None,
           "reach": None, "reach_BA_range": None, "end_gaps": {},
           "max_dtl_gap": max((max(g, 0.0) for g in dtl), default=None)}
    if not defined:
        return out
    lo, hi = min(b for b, _ in limit), max(b for b, _ in limit)
    ends: dict = {}
    for gap, p in defined:
        ends.setdefault(end_of(p[0], lo, hi), []).append(max(gap, 0.0))
    out["end_gaps"] = {k: float(np.mean(v)) for k, v in ends.items()}
    g = np.array([max(d[0], 0.0) for d in defined])
    k = int(np.argmax(g))
    out.update(max_gap=float(g[k]), mean_gap=float(g.mean()),
               max_gap_at={"BA": float(defined[k][1][0]), "DTL": float(defined[k][1][1])})
    near = [p for gap, p in defined if gap <= REACH_RTOL]
    out["reach"] = len(near) / len(network)
    out["reach_BA_range"] = [float(min(p[0] for p in near)), float(max(p[0] for p in near))] if near else None
    return out


def end_of(ba: float, lo: float, hi: float) -> str:
    """Which end of a front [lo, hi] in BA a point lies nearer: ``"comfort"`` (low BA), ``"tyre load"``
    (low DTL, high BA) or ``"middle"``.

    >>> end_of(1.1, 1.0, 2.0), end_of(1.9, 1.0, 2.0), end_of(1.5, 1.0, 2.0)
    ('comfort', 'tyre load', 'middle')
    """
    t = (ba - lo) / (hi - lo) if hi > lo else 0.5
    return "comfort" if t < 1 / 3 else "tyre load" if t > 2 / 3 else "middle"


def nested(lower, upper, rtol: float = RTOL) -> list[int]:
    """Indices of the points of the front of degree n-1 (``lower``) that the front of degree n
    (``upper``) does not weakly dominate: empty when the fronts are nested."""
    return undominated(lower, upper, rtol)


__all__ = ["ba_at_dtl", "dtl_at_ba", "end_of", "gap_profile", "nested", "summary", "undominated"]
