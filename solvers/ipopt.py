"""IPOPT (CasADi ``nlpsol``) on ``problem.casadi_nlp()`` with exact AD derivatives.

Solves ``min f`` s.t. ``g <= -g_margin``, ``lower <= x <= upper``. The
solver is built once per (problem instance, options) and cached in
:func:`~solvers.problem.solver_cache` (process-local, never pickled). The
returned ``x`` is re-evaluated with ``problem.evaluate``: the problem's own
numerics decide ``f``, ``g`` and ``feasible``.

Defaults
--------
IPOPT options: ``tol=1e-8``, ``max_iter=3000`` (``budget`` sets
``max_iter``), ``print_level=0``, ``sb="yes"``, ``bound_relax_factor=0``
(IPOPT otherwise relaxes ``g <= 0`` by 1e-8, so its answers at active
constraints would fail the problem's strict check), exact Hessian.
Solver-level: ``expand=True`` (MX graph to SX when possible; falls back
silently), ``g_margin=0.0``. Any other keyword is passed to IPOPT as is,
e.g. ``hessian_approximation="limited-memory"``.

``x0`` defaults to the box centre; ``seed`` is only recorded (IPOPT is
deterministic). ``n_evals`` counts IPOPT's ``f``/``g`` calls plus the
re-check; ``n_grad_evals`` its gradient/Jacobian calls; Hessian calls are in
``info``. ``history`` holds ``(iteration, obj, inf_pr)``.
"""

from __future__ import annotations

import time

import numpy as np

from ._tracking import start_point
from .errors import SolverInputError
from .problem import solver_cache
from .result import Result

IPOPT_DEFAULTS = dict(tol=1e-8, max_iter=3000, print_level=0, sb="yes", bound_relax_factor=0.0)
SOLVER_DEFAULTS = dict(expand=True, g_margin=0.0)


def _nlpsol(problem, ipopt_opts: dict, expand: bool):
    """The cached CasADi IPOPT solver for this problem and options."""
    import casadi as ca

    cache = solver_cache(problem)
    key = ("ipopt", bool(expand), tuple(sorted((k, repr(v)) for k, v in ipopt_opts.items())))
    if key in cache:
        return cache[key], 0.0
    t0 = time.perf_counter()
    nlp = problem.casadi_nlp()
    if nlp is None:
        raise SolverInputError(f"problem {problem.name!r} has no casadi_nlp(); IPOPT needs one")
    xs, f, g = nlp
    spec = {"x": xs, "f": f}
    if problem.n_constraints:
        spec["g"] = g
    # NaN where the loop is unstable is expected: IPOPT backtracks; do not print a warning each time
    opts = {"print_time": False, "show_eval_warnings": False, "ipopt": dict(ipopt_opts)}
    solver = None
    if expand:
        try:
            solver = ca.nlpsol("ipopt_nlp", "ipopt", spec, {**opts, "expand": True})
        except RuntimeError:  # graph has MX-only nodes (e.g. linear solves)
            solver = None
    if solver is None:
        solver = ca.nlpsol("ipopt_nlp", "ipopt", spec, opts)
    cache[key] = solver
    return solver, time.perf_counter() - t0


def solve(problem, x0=None, budget=None, seed=0, **options) -> Result:
    """Minimise ``problem`` with IPOPT from one start.

    Parameters
    ----------
    problem : Problem
        Must provide ``casadi_nlp()``.
    x0 : array_like, optional
        Start (default: box centre; projected into the box).
    budget : int, optional
        IPOPT ``max_iter``.
    seed : int
        Recorded only.
    **options
        ``expand``, ``g_margin`` or IPOPT options (module docstring).

    Returns
    -------
    Result
    """
    t0 = time.perf_counter()
    solver_opts = {k: options.pop(k, v) for k, v in SOLVER_DEFAULTS.items()}
    ipopt_opts = {**IPOPT_DEFAULTS, **options}
    if budget is not None:
        ipopt_opts["max_iter"] = int(budget)
    solver, build_s = _nlpsol(problem, ipopt_opts, solver_opts["expand"])

    m = problem.n_constraints
    x_start = start_point(problem, x0)
    args = dict(x0=x_start, lbx=problem.lower, ubx=problem.upper)
    if m:
        args.update(lbg=np.full(m, -np.inf), ubg=np.full(m, -float(solver_opts["g_margin"])))
    sol = solver(**args)
    st = solver.stats()
    x = np.clip(np.asarray(sol["x"], dtype=float).ravel(), problem.lower, problem.upper)

    n_f = max(st.get("n_call_nlp_f", 0), st.get("n_call_nlp_g", 0))
    n_grad = max(st.get("n_call_nlp_grad_f", 0), st.get("n_call_nlp_jac_g", 0),
                 st.get("n_call_nlp_grad", 0))
    problem.counter.record(n_f, n_grad)  # IPOPT evaluated inside CasADi, not via evaluate()
    ev = problem.evaluate(x)

    it = st.get("iterations", {})
    history = list(zip(range(len(it.get("obj", []))), map(float, it.get("obj", [])),
                       map(float, it.get("inf_pr", []))))
    info = {
        "iter_count": int(st.get("iter_count", -1)),
        "success": bool(st.get("success", False)),
        "ipopt_f": float(sol["f"]),
        "n_call_nlp_hess_l": int(st.get("n_call_nlp_hess_l", 0)),
        "build_s": build_s,
        "x0": x_start.tolist(),
    }
    return Result(x=x, f=float(ev.f), g=np.asarray(ev.g, float), feasible=ev.feasible,
                  n_evals=n_f + 1, n_grad_evals=n_grad, wall_s=time.perf_counter() - t0,
                  status=str(st.get("return_status", "unknown")), history=history,
                  options={**solver_opts, **ipopt_opts}, solver="ipopt", seed=seed, info=info)
