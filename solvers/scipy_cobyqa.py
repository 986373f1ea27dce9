"""COBYQA (Powell-style derivative-free trust-region SQP with quadratic models), through SciPy.

``g(x) <= 0`` is a ``NonlinearConstraint(g, -inf, 0)``, the box ``bounds`` (COBYQA never
evaluates outside it). f and g at one point cost one evaluation. Undefined points get the
finite stand-in ``1e30``.

Defaults: ``maxfev = budget`` (default ``1000 * dim``), ``initial_tr_radius=1.0`` and
``final_tr_radius=1e-8`` (the variables are log10 values: one decade first), ``g_margin=1e-9``
(``g <= -g_margin``, for the problem's strict check at an active constraint);
``x0`` = box centre; ``seed`` only recorded. ``history`` holds ``(n_evals, best feasible f)``.
"""
from __future__ import annotations

import warnings

import numpy as np

from ._tracking import merged_options, start_point, tracked

#: (distribution, import name) of the library, for ``hmdv bench --list-solvers``
LIBRARY = ("scipy", "scipy")
DEFAULTS = dict(initial_tr_radius=1.0, final_tr_radius=1e-8, g_margin=1e-9)


def solve(problem, x0=None, budget=None, seed=0, **options):
    """Minimise ``problem`` with ``scipy.optimize.minimize(method="COBYQA")``.

    Parameters
    ----------
    problem : Problem
    x0 : array_like, optional
    budget : int, optional
        ``maxfev`` (default ``1000 * dim``).
    seed : int
        Recorded only.
    **options
        ``initial_tr_radius``, ``final_tr_radius``, ``g_margin``.

    Returns
    -------
    Result
    """
    from scipy.optimize import Bounds, NonlinearConstraint, minimize

    opts = merged_options("cobyqa", DEFAULTS, options)
    budget, tracker, fun, g = tracked(problem, budget)
    opts = dict(opts)
    cons = [NonlinearConstraint(g, -np.inf, -float(opts.pop("g_margin")))] if problem.n_constraints else []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = minimize(fun, start_point(problem, x0), method="COBYQA", bounds=Bounds(problem.lower, problem.upper),
                       constraints=cons, options={"maxfev": budget, **opts})
    return tracker.result("cobyqa", str(res.message), seed, {**opts, "budget": budget})
