"""COBYLA (Powell's linear-model trust region; SciPy's is PRIMA's implementation).

``g(x) <= 0`` is a ``NonlinearConstraint(g, -inf, 0)``, the box ``bounds``. f and g at one point
cost one evaluation. Undefined points get the finite stand-in ``1e30``. COBYLA treats the bounds
as constraints it may violate on the way (SciPy 1.17's PRIMA-based COBYLA asked for, and
returned, points outside the box), so the points it asks for are projected into the box before
they are evaluated.

Defaults: ``maxiter = budget`` (COBYLA's evaluation limit, default ``1000 * dim``),
``rhobeg=1.0`` (one decade of the log10 variables), ``tol=1e-8``, ``g_margin=1e-9`` (``g <=
-g_margin``, for the problem's strict check at an active constraint); ``x0`` = box centre; ``seed``
only recorded. ``history`` holds ``(n_evals, best feasible f)``.
"""
from __future__ import annotations

import warnings

import numpy as np

from ._tracking import merged_options, start_point, tracked

#: (distribution, import name) of the library, for ``hmdv bench --list-solvers``
LIBRARY = ("scipy", "scipy")
DEFAULTS = dict(rhobeg=1.0, tol=1e-8, g_margin=1e-9)


def solve(problem, x0=None, budget=None, seed=0, **options):
    """Minimise ``problem`` with ``scipy.optimize.minimize(method="COBYLA")``.

    Parameters
    ----------
    problem : Problem
    x0 : array_like, optional
    budget : int, optional
        Evaluation limit (default ``1000 * dim``).
    seed : int
        Recorded only.
    **options
        ``rhobeg``, ``tol``, ``g_margin``.

    Returns
    -------
    Result
    """
    from scipy.optimize import Bounds, NonlinearConstraint, minimize

    opts = merged_options("cobyla", DEFAULTS, options)
    budget, tracker, f_box, g_box = tracked(problem, budget)
    lo, hi = np.asarray(problem.lower, float), np.asarray(problem.upper, float)
    fun = lambda x: f_box(np.clip(x, lo, hi))  # noqa: E731
    g = lambda x: g_box(np.clip(x, lo, hi))  # noqa: E731
    cons = [NonlinearConstraint(g, -np.inf, -float(opts["g_margin"]))] if problem.n_constraints else []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = minimize(fun, start_point(problem, x0), method="COBYLA", bounds=Bounds(problem.lower, problem.upper),
                       constraints=cons, tol=opts["tol"], options={"maxiter": budget, "rhobeg": opts["rhobeg"]})
    return tracker.result("cobyla", str(res.message), seed, {**opts, "budget": budget})
