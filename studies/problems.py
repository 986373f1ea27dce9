"""The Table 2 problem of :mod:`formulations.problems.table2`, behind the solvers' problem interface."""
from __future__ import annotations

import numpy as np

from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.problems.table2 import CONSTRAINTS, Table2
from solvers.problem import BaseProblem, Evaluation


class SuspensionProblem(BaseProblem):
    """min DTL/DTL_pas s.t. BA, SWS, DTL ratios <= 1, in log10 element values.

    ``spec`` swaps in another objective over the same RMS values (e.g. an epsilon-constrained
    Pareto point): anything with ``constraint_names``, ``objective_and_constraints(rms)`` and
    ``casadi_nlp()``; by default the Table 2 problem itself.
    """

    def __init__(self, label: str, table2: Table2, spec=None, name: str | None = None):
        self.spec = spec if spec is not None else table2
        super().__init__(name or f"table2:{label}", table2.lower_log10, table2.upper_log10,
                         len(getattr(self.spec, "constraint_names", CONSTRAINTS)))
        self.label, self.table2 = label, table2

    def _evaluate(self, x):
        rms = self.table2.rms(x)
        if rms is None:
            return Evaluation.undefined(self.n_constraints)
        f, g = self.spec.objective_and_constraints(rms)
        return Evaluation(f, g, True)

    def _build_casadi(self):
        return self.spec.casadi_nlp()

    def provenance(self) -> dict:
        t = self.table2
        return {"network": self.label,
                "netlist": None if t.model.network is None else t.model.network.text(),
                "speed_m_s": t.road.speed_m_s, "noise_intensity": t.road.noise_intensity,
                "baseline_damping_Ns_per_m": t.baseline_damping_Ns_per_m,
                "motor_constant": t.vehicle.motor_constant}


def table2_problem(network: str, speed_m_s: float = 20.0, noise_intensity: float | None = None,
                   baseline_damping: float | None = None, vehicle=None, upper_si=None) -> SuspensionProblem:
    """The Table 2 problem for a preset name or a netlist text."""
    from formulations.paper.presets import resolve

    kwargs = {"road": Road(speed_m_s=speed_m_s, **({"noise_intensity": noise_intensity} if noise_intensity else {}))}
    if baseline_damping:
        kwargs["baseline_damping_Ns_per_m"] = baseline_damping
    if vehicle is not None:
        kwargs["vehicle"] = vehicle
    if upper_si is not None:
        kwargs["upper_si"] = upper_si
    return SuspensionProblem(network, Table2(QuarterCar(resolve(network)), **kwargs))


def values_of(problem: SuspensionProblem, x) -> dict:
    return problem.table2.values(np.asarray(x, dtype=float))
