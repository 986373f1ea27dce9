"""The immittance-bound problem of :mod:`formulations.bound` behind the solvers' problem interface."""
from __future__ import annotations

from solvers.problem import BaseProblem, Evaluation


class BoundSearch(BaseProblem):
    """min J = DTL/DTL_pas over the admittances of one :class:`~formulations.bound.BoundSpec`, with
    BA, SWS and DTL no worse than the baseline, in the spec's scaled parameters.

    ``evaluate`` is the accurate numpy path (:meth:`BoundProblem.rms`); IPOPT works on
    :meth:`BoundProblem.casadi_nlp` with exact derivatives.
    """

    def __init__(self, bound):
        self.bound = bound
        s = bound.spec
        super().__init__(f"bound:{s.degree}:{s.branch}:{'active' if s.active else 'passive'}",
                         bound.lower, bound.upper, 3)

    def _evaluate(self, x):
        rms = self.bound.rms(x)
        if rms is None:
            return Evaluation.undefined(self.n_constraints)
        f, g = self.bound.objective_and_constraints(rms)
        return Evaluation(float(f), g, True)

    def _build_casadi(self):
        return self.bound.casadi_nlp()


__all__ = ["BoundSearch"]
