"""The paper's optimisation problem, Eq. (15)-(17), for any network, speed and baseline.

Decision variables are log10 of the element values (SI) in the network's parameter
order; the paper's q = [C1, C2, L1, L2, R] is that order for the presets up to a
permutation. With RMS values r and baseline r_pas:

    min J = DTL / DTL_pas   s.t.  BA/BA_pas - 1 <= 0,  SWS/SWS_pas - 1 <= 0,  DTL/DTL_pas - 1 <= 0,

over the box [1e-9, 0.8] H, [1e-9, 0.8] F, [1e-9, 1000] ohm (the paper's open bound
0 < x replaced by 1e-9). A point where the loop is not stable is undefined: it
has no RMS, so it is infeasible, never good.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.h2.lyapunov import NotStable, evaluate
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle

LOWER_SI = 1e-9
UPPER_SI = {"L": 0.8, "C": 0.8, "R": 1000.0}
CONSTRAINTS = ("BA", "SWS", "DTL")


@dataclass(frozen=True)
class Table2:
    """Problem data; everything a solver-facing adapter needs, nothing solver-specific.

    Examples
    --------
    >>> from formulations.model.netlist import Netlist
    >>> p = Table2(QuarterCar(Netlist.parse("a-b:R")))
    >>> p.upper_log10.tolist()
    [3.0]
    """

    model: QuarterCar
    road: Road = field(default_factory=Road)
    vehicle: Vehicle = field(default_factory=Vehicle)
    baseline_damping_Ns_per_m: float = DEFAULT_BASELINE_DAMPING_NS_PER_M
    upper_si: dict = field(default_factory=lambda: dict(UPPER_SI))
    lower_si: float = LOWER_SI

    @property
    def names(self) -> tuple[str, ...]:
        return self.model.parameter_names

    @property
    def lower_log10(self) -> np.ndarray:
        return np.full(len(self.names), math.log10(self.lower_si))

    @property
    def upper_log10(self) -> np.ndarray:
        return np.array([math.log10(self.upper_si[n[0]]) for n in self.names])

    def baseline(self) -> dict:
        """RMS of the conventional suspension Z0 at this speed and noise intensity."""
        return _baseline(self.baseline_damping_Ns_per_m, self.road, self.vehicle)

    def values(self, x) -> dict:
        """Element values in SI from the log10 decision vector."""
        return {n: float(10.0 ** xi) for n, xi in zip(self.names, np.asarray(x, dtype=float))}

    def rms(self, x) -> dict | None:
        """RMS (BA, SWS, DTL) at x, or None where the loop is not stable."""
        try:
            return evaluate(self.model, self.values(x), self.road, self.vehicle).as_dict()
        except NotStable:
            return None

    def objective_and_constraints(self, rms: dict) -> tuple[float, np.ndarray]:
        base = self.baseline()
        ratios = {k: rms[k] / base[k] for k in OUTPUTS}
        return ratios["DTL"], np.array([ratios[k] - 1.0 for k in CONSTRAINTS])

    def casadi_nlp(self):
        """(x, J, g) as CasADi expressions in the log10 variables, for NLP solvers."""
        import casadi as cs

        from formulations.h2.graph import rms_expression

        x = cs.MX.sym("x", len(self.names))
        p = cs.exp(math.log(10.0) * x)
        r = rms_expression(self.model, p, self.vehicle, self.road)
        base = self.baseline()
        ratios = [r[i] / base[k] for i, k in enumerate(OUTPUTS)]
        g = cs.vertcat(*[ratios[OUTPUTS.index(k)] - 1.0 for k in CONSTRAINTS])
        return x, ratios[OUTPUTS.index("DTL")], g


_BASELINE_CACHE: dict = {}


def _baseline(c: float, road: Road, vehicle: Vehicle) -> dict:
    key = (c, road, vehicle)
    if key not in _BASELINE_CACHE:
        _BASELINE_CACHE[key] = evaluate(QuarterCar(None), {"c": c}, road, vehicle).as_dict()
    return _BASELINE_CACHE[key]
