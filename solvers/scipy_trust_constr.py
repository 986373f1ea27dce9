"""SciPy ``trust-constr`` with the exact CasADi gradient and BFGS Hessian approximations.

``g(x) <= 0`` is a ``NonlinearConstraint(g, -inf, 0)`` with its exact Jacobian; the box is a
``Bounds``. The Hessians of f and g are SciPy's ``BFGS`` updates (the exact second derivatives
would cost a CasADi Hessian per iteration). f and g at one point cost one evaluation, df and dg
one gradient. Undefined points get the finite stand-in ``1e30`` and zero derivatives.

Defaults: ``gtol=1e-8``, ``xtol=1e-10``, ``g_margin=1e-9`` (``g <= -g_margin``, so that an answer on an
active constraint passes the problem's strict check), ``maxiter = budget``; ``x0`` = box centre; ``seed`` only
recorded. ``history`` holds ``(n_evals, best feasible f)``.
"""
from __future__ import annotations

import warnings

import numpy as np

from ._tracking import Gradients, merged_options, start_point, tracked

#: (distribution, import name) of the library, for ``hmdv bench --list-solvers``
LIBRARY = ("scipy", "scipy")
DEFAULTS = dict(gtol=1e-8, xtol=1e-10, g_margin=1e-9)


def solve(problem, x0=None, budget=None, seed=0, **options):
    """Minimise ``problem`` with ``scipy.optimize.minimize(method="trust-constr")``.

    Parameters
    ----------
    problem : Problem
        With ``gradient``.
    x0 : array_like, optional
    budget : int, optional
        Iteration limit (default ``1000 * dim``).
    seed : int
        Recorded only.
    **options
        ``gtol``, ``xtol``, ``g_margin``.

    Returns
    -------
    Result
    """
    from scipy.optimize import BFGS, Bounds, NonlinearConstraint, minimize

    opts = merged_options("trust-constr", DEFAULTS, options)
    budget, tracker, fun, g = tracked(problem, budget)
    grads = Gradients(problem, "trust-constr")
    cons = ([NonlinearConstraint(g, -np.inf, -float(opts["g_margin"]), jac=grads.dg, hess=BFGS())] if problem.n_constraints else [])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "delta_grad == 0.0" from the BFGS update at a repeated point
        res = minimize(fun, start_point(problem, x0), jac=grads.df, hess=BFGS(), method="trust-constr",
                       bounds=Bounds(problem.lower, problem.upper), constraints=cons,
                       options={"maxiter": budget, "gtol": opts["gtol"], "xtol": opts["xtol"], "verbose": 0})
    return tracker.result("trust-constr", str(res.message), seed, {**opts, "budget": budget},
                          n_grad_evals=grads.n, info={"nit": int(res.get("nit", 0))})
