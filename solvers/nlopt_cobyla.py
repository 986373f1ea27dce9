"""NLopt's COBYLA (``LN_COBYLA``): local, derivative-free, with nonlinear inequality constraints.

``g(x) <= 0`` is one vector inequality constraint (tolerance ``ctol``); the box is NLopt's bounds.
f and g at one point cost one evaluation. Undefined points get the finite stand-in ``1e30``.

Defaults: ``maxeval = budget`` (default ``1000 * dim``), ``xtol_rel=1e-10``, ``ctol=0`` and
``g_margin=1e-9`` (``g <= -g_margin``: the problem's check is strict), initial step ``1.0`` (one decade of the log10 variables);
``seed`` seeds NLopt (``nlopt.srand``; COBYLA itself is deterministic); ``x0`` = box centre.
NLopt's stop reasons ``RoundoffLimited`` and ``ForcedStop`` end the run normally.
``history`` holds ``(n_evals, best feasible f)``.
"""
from __future__ import annotations

import numpy as np

from ._tracking import merged_options, start_point, tracked

#: (distribution, import name) of the library, for ``hmdv bench --list-solvers``
LIBRARY = ("nlopt", "nlopt")
DEFAULTS = dict(xtol_rel=1e-10, ctol=0.0, initial_step=1.0, g_margin=1e-9)


def run_nlopt(name, algorithm, problem, x0, budget, seed, opts, configure=None):
    """One NLopt run of ``algorithm`` (an ``nlopt`` constant) on ``problem``; a :class:`Result`."""
    import nlopt

    budget, tracker, fun, g = tracked(problem, budget)
    n, m = problem.dim, problem.n_constraints
    nlopt.srand(int(seed))
    opt = nlopt.opt(algorithm, n)
    opt.set_lower_bounds(np.asarray(problem.lower, float))
    opt.set_upper_bounds(np.asarray(problem.upper, float))
    opt.set_min_objective(lambda x, grad: fun(x))
    if m:
        def constraints(result, x, grad):
            result[:] = g(x) + float(opts.get("g_margin", 0.0))

        opt.add_inequality_mconstraint(constraints, [float(opts.get("ctol", 0.0))] * m)
    opt.set_maxeval(int(budget))
    if "xtol_rel" in opts:
        opt.set_xtol_rel(float(opts["xtol_rel"]))
    if configure is not None:
        configure(opt)
    try:
        opt.optimize(start_point(problem, x0))
        status = {1: "success", 2: "stopval", 3: "ftol", 4: "xtol", 5: "maxeval", 6: "maxtime"}.get(
            opt.last_optimize_result(), str(opt.last_optimize_result()))
    except (nlopt.RoundoffLimited, nlopt.ForcedStop) as exc:
        status = type(exc).__name__
    return tracker.result(name, status, seed, {**opts, "budget": budget})


def solve(problem, x0=None, budget=None, seed=0, **options):
    """Minimise ``problem`` with NLopt ``LN_COBYLA``.

    Parameters
    ----------
    problem : Problem
    x0 : array_like, optional
    budget : int, optional
        ``maxeval`` (default ``1000 * dim``).
    seed : int
    **options
        ``xtol_rel``, ``ctol``, ``initial_step``, ``g_margin``.

    Returns
    -------
    Result
    """
    import nlopt

    opts = merged_options("nlopt-cobyla", DEFAULTS, options)
    n = problem.dim
    return run_nlopt("nlopt-cobyla", nlopt.LN_COBYLA, problem, x0, budget, seed, opts,
                     lambda opt: opt.set_initial_step([float(opts["initial_step"])] * n))
