"""The peer: pymoo NSGA-II on the bi-objective problem, with its evaluation budget."""
from __future__ import annotations

import time

import numpy as np

from formulations.problems.pareto import ParetoProblem

from .front import finish, make_point
from .results import Evaluations, Front
from .settings import DEFAULTS


def nsga2_front(pp: ParetoProblem, n_evals: int, pop_size: int = DEFAULTS["points"], seed: int = 0,
                progress=None) -> Front:
    """pymoo NSGA-II on (BA/BA_pas, DTL/DTL_pas) s.t. SWS <= SWS_pas, ``n_evals`` evaluations."""
    # pymoo is imported only for the peer, which most runs do not ask for
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    t0 = time.perf_counter()
    BIG = 1e6

    class _P(Problem):
        def __init__(self):
            super().__init__(n_var=len(pp.names), n_obj=2, n_ieq_constr=1, xl=pp.lower, xu=pp.upper)

        def _evaluate(self, X, out, *args, **kwargs):
            F, G = np.full((len(X), 2), BIG), np.full((len(X), 1), BIG)
            for i, x in enumerate(X):
                r = pp.evaluate(x)
                if r is not None:
                    F[i], G[i] = r
            out["F"], out["G"] = F, G
            if progress is not None:
                progress.update(len(X))

    res = minimize(_P(), NSGA2(pop_size=pop_size), ("n_eval", int(n_evals)), seed=seed, verbose=False)
    n_done = int(res.algorithm.evaluator.n_eval)
    X = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, len(pp.names)))
    pts = [make_point(pp, x, None, "nsga2", "nsga2", seed, "nsga2") for x in X]
    return finish(pp, pts, None, "nsga2", Evaluations(solves=1, n_evals=n_done), time.perf_counter() - t0,
                  settings={"pop_size": pop_size, "n_evals": int(n_evals), "seed": seed})
