"""Quality of a front: normalised objectives, hypervolume, monotonicity."""
from __future__ import annotations

import moocore
import numpy as np

from .settings import REFERENCE_POINT


def front_ratios(points) -> np.ndarray:
    """(n, 2) array of (BA / BA_pas, DTL / DTL_pas) of :class:`~studies.pareto.results.FrontPoint` s."""
    return np.array([[p.ratios["BA"], p.ratios["DTL"]] for p in points]).reshape(-1, 2)


def hypervolume(ratios, reference=REFERENCE_POINT) -> float:
    """Hypervolume of (BA/BA_pas, DTL/DTL_pas) points against ``reference`` (minimisation).

    Exact 2-D computation by ``moocore.hypervolume``; points not strictly better than the
    reference in both objectives add nothing.

    >>> hypervolume([[1, 3], [2, 2], [3, 1]], reference=(4, 4))
    6.0
    """
    P = np.asarray(ratios, dtype=float).reshape(-1, 2)
    ref = np.asarray(reference, dtype=float)
    P = P[np.all(np.isfinite(P), axis=1) & np.all(P < ref, axis=1)]
    if not len(P):
        return 0.0
    return float(moocore.hypervolume(P, ref=ref))


def is_monotone(points) -> bool:
    """BA strictly increasing and DTL strictly decreasing along the points (as sorted by BA)."""
    ba = np.array([p.ba for p in points])
    dtl = np.array([p.dtl for p in points])
    return bool(np.all(np.diff(ba) > 0) and np.all(np.diff(dtl) < 0))
