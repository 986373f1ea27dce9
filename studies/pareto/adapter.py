"""Solver-facing adapter: scalarised problems behind the solvers' interface, one IPOPT solve, budgets, provenance."""
from __future__ import annotations

import numpy as np

from formulations.problems.pareto import ParetoProblem
from solvers import SOLVERS, Result

from ..problems import SuspensionProblem
from .results import Evaluations
from .settings import IPOPT_OPTIONS


class ScalarisedProblem(SuspensionProblem):
    """A :class:`formulations.problems.pareto.Scalarised` problem behind the solvers' interface.

    Parameters
    ----------
    label : str
        Network name in results.
    scalarised : Scalarised
        From :meth:`ParetoProblem.epsilon` (``min DTL`` s.t. BA <= eps, SWS <= SWS_pas) or
        :meth:`ParetoProblem.anchor` (one objective s.t. SWS <= SWS_pas).

    Examples
    --------
    >>> from formulations import pareto_problem
    >>> from solvers import get_solver
    >>> pp = pareto_problem("Z7")
    >>> eps = 0.99 * pp.baseline()["BA"]                  # 1% better comfort than Z0
    >>> res = get_solver("ipopt")(ScalarisedProblem("Z7", pp.epsilon(eps)))
    >>> res.feasible, pp.rms(res.x)["BA"] <= eps * (1 + 1e-9), res.f < 1    # and a lower tyre load
    (True, True, True)
    """

    def __init__(self, label: str, scalarised):
        super().__init__(label, scalarised.problem.table2, scalarised, f"pareto:{label}:{scalarised.tag}")
        self.scalarised = scalarised


def provenance(pp: ParetoProblem) -> dict:
    """network, netlist, speed, noise intensity, baseline damping, motor constant and the whole operating point."""
    return SuspensionProblem(pp.label, pp.table2).provenance()


class Budget:
    """Evaluations spent: f/g calls, gradient calls and Hessian calls of every IPOPT solve."""

    def __init__(self):
        self.solves = self.n_evals = self.n_grad_evals = self.n_hess = 0

    def add(self, r: Result) -> Result:
        self.solves += 1
        self.n_evals += int(r.n_evals)
        self.n_grad_evals += int(r.n_grad_evals)
        self.n_hess += int(r.info.get("n_call_nlp_hess_l", 0))
        return r

    def spent(self) -> Evaluations:
        return Evaluations(self.solves, self.n_evals, self.n_grad_evals, self.n_hess)


def ipopt_solve(problem, x0, budget, seed=0) -> Result:
    """One IPOPT solve; a solver exception becomes a failed Result (one bad start must not stop a front)."""
    try:
        return SOLVERS["ipopt"](problem, x0=x0, budget=budget, seed=seed, **IPOPT_OPTIONS)
    except Exception as exc:  # noqa: BLE001
        return Result(x=np.asarray(x0, float), f=np.inf, g=np.full(problem.n_constraints, np.inf),
                      feasible=False, n_evals=0, status=f"error: {type(exc).__name__}: {exc}", solver="ipopt",
                      seed=seed)
