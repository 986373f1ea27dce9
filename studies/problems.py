"""The Table 2 problem of :mod:`formulations.problems.table2`, behind the solvers' problem interface."""
from __future__ import annotations

from formulations.operating_point import OperatingPoint
from formulations.problems import table2 as t2
from solvers.problem import BaseProblem, Evaluation


class SuspensionProblem(BaseProblem):
    """min DTL/DTL_pas s.t. BA, SWS, DTL ratios <= 1, in log10 element values.

    ``spec`` swaps in another objective over the same RMS values (e.g. an epsilon-constrained
    Pareto point): anything with ``constraint_names``, ``objective_and_constraints(rms)`` and
    ``casadi_nlp()``; by default the Table 2 problem itself.

    Parameters
    ----------
    label : str
        Network name in results (preset name or netlist text).
    table2 : Table2
        The problem data (:func:`formulations.table2_problem`).
    spec : optional
        Another objective and constraints over the same RMS values; default ``table2``.
    name : str, optional
        Problem name; default ``"table2:" + label``.

    Examples
    --------
    >>> from formulations import table2_problem
    >>> p = SuspensionProblem("Z7", table2_problem("Z7"))
    >>> p.dim, p.n_constraints, p.evaluate(p.lower).feasible
    (5, 3, False)
    """

    def __init__(self, label: str, table2: t2.Table2, spec=None, name: str | None = None):
        self.spec = spec if spec is not None else table2
        super().__init__(name or f"table2:{label}", table2.lower_log10, table2.upper_log10,
                         len(getattr(self.spec, "constraint_names", t2.CONSTRAINTS)))
        self.label, self.table2 = label, table2

    @property
    def point(self) -> OperatingPoint:
        return self.table2.point

    def _evaluate(self, x):
        rms = self.table2.rms(x)
        if rms is None:
            return Evaluation.undefined(self.n_constraints)
        f, g = self.spec.objective_and_constraints(rms)
        return Evaluation(f, g, True)

    def _build_casadi(self):
        return self.spec.casadi_nlp()

    def provenance(self) -> dict:
        """Network, netlist and the operating point (flat fields kept beside the whole point)."""
        t, op = self.table2, self.table2.point
        return {"network": self.label,
                "netlist": None if t.model.network is None else t.model.network.text(),
                "speed_m_s": op.speed_m_s, "noise_intensity": op.noise_intensity,
                "baseline_damping_Ns_per_m": op.baseline_damping_Ns_per_m,
                "motor_constant": op.motor_constant, "coil_resistance_ohm": op.coil[0],
                "coil_inductance_H": op.coil[1], "operating_point": op.to_dict()}


def table2_problem(network: str | None, point: OperatingPoint | None = None) -> SuspensionProblem:
    """The Table 2 problem of a preset name, a netlist text or ``None`` (the damper of Z0).

    Examples
    --------
    >>> table2_problem("Z7").point.speed_m_s
    20.0
    """
    return SuspensionProblem("Z0" if network is None else network, t2.table2_problem(network, point))
