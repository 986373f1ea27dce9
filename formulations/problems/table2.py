"""The paper's optimisation problem, Eq. (15)-(17), for any network, speed and baseline.

Decision variables are log10 of the element values (SI) in the network's parameter
order; the paper's q = [C1, C2, L1, L2, R] is that order for the presets up to a
permutation. With RMS values r and baseline r_pas:

    min J = DTL / DTL_pas   s.t.  BA/BA_pas - 1 <= 0,  SWS/SWS_pas - 1 <= 0,  DTL/DTL_pas - 1 <= 0,

over the element box of the operating point (by default the paper's [1e-9, 0.8] H,
[1e-9, 0.8] F, [1e-9, 1000] ohm, its open bound 0 < x replaced by 1e-9). A point where
the loop is not stable is undefined: it has no RMS, so it is infeasible, never good.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from formulations.errors import NotStable
from formulations.h2.lyapunov import RMS, evaluate
from formulations.model.netlist import Netlist
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle
from formulations.operating_point import OperatingPoint
from formulations.paper.presets import resolve

CONSTRAINTS = ("BA", "SWS", "DTL")


@dataclass(frozen=True)
class Table2:
    """Problem data; everything a solver-facing adapter needs, nothing solver-specific.

    Parameters
    ----------
    model : QuarterCar
        The suspension.
    point : OperatingPoint, optional
        Vehicle, road, baseline damper and element box; default ``OperatingPoint()``.
    route : str, default "hybrid"
        How :meth:`casadi_nlp` computes RMS values and derivatives (see :attr:`route`).

    Examples
    --------
    >>> p = Table2(QuarterCar(Netlist.parse("a-b:R")))
    >>> p.upper_log10.tolist()
    [3.0]
    """

    model: QuarterCar
    point: OperatingPoint = field(default_factory=OperatingPoint)
    #: how :meth:`casadi_nlp` computes the RMS values and derivatives (one of
    #: :data:`formulations.h2.accurate.ROUTES`); ``dataclasses.replace(p, route="fast")`` selects
    #: the fast CasADi graph alone, e.g. for benchmarking
    route: str = "hybrid"

    @property
    def road(self) -> Road:
        return self.point.road

    @property
    def vehicle(self) -> Vehicle:
        return self.point.vehicle

    @property
    def baseline_damping_Ns_per_m(self) -> float:
        return self.point.baseline_damping_Ns_per_m

    @property
    def names(self) -> tuple[str, ...]:
        return self.model.parameter_names

    @property
    def lower_log10(self) -> np.ndarray:
        return np.array([math.log10(self.point.box.bounds(n)[0]) for n in self.names])

    @property
    def upper_log10(self) -> np.ndarray:
        return np.array([math.log10(self.point.box.bounds(n)[1]) for n in self.names])
    def baseline(self) -> RMS:
        """RMS of the conventional suspension Z0 at this speed and noise intensity."""
        return _baseline(self.baseline_damping_Ns_per_m, self.road, self.vehicle)

    def values(self, x) -> dict:
        """Element values in SI from the log10 decision vector."""
        return {n: float(10.0 ** xi) for n, xi in zip(self.names, np.asarray(x, dtype=float))}

    def rms(self, x) -> RMS | None:
        """RMS (BA, SWS, DTL) at x, or None where the loop is not stable."""
        try:
            return evaluate(self.model, self.values(x), self.road, self.vehicle)
        except NotStable:
            return None

    def objective_and_constraints(self, rms: RMS) -> tuple[float, np.ndarray]:
        ratios = rms.ratios(self.baseline())
        return ratios.DTL, np.array([ratios[k] - 1.0 for k in CONSTRAINTS])

    def casadi_nlp(self):
        """(x, J, g) as CasADi expressions in the log10 variables, for NLP solvers.

        :attr:`route` chooses how the RMS values and their derivatives are computed (see
        :mod:`formulations.h2.accurate`): ``"hybrid"`` (default) is accurate over the whole box
        (the fast CasADi graph inside its trusted band, the refined numpy path with adjoint
        derivatives outside it), ``"accurate"`` the latter everywhere, ``"fast"`` the CasADi graph
        alone (accurate only in its trusted band). Where the loop is not stable the hybrid and
        accurate expressions are NaN (a failed evaluation for IPOPT).
        """
        import casadi as cs

        # CasADi loads on first use: numpy-only users of Table2 do not pay its import
        from formulations.h2.accurate import log_rms_expression

        x = cs.MX.sym("x", len(self.names))
        r = log_rms_expression(self.model, math.log(10.0) * x, self.vehicle, self.road, self.route)
        base = self.baseline()
        ratios = [r[i] / base[k] for i, k in enumerate(OUTPUTS)]
        g = cs.vertcat(*[ratios[OUTPUTS.index(k)] - 1.0 for k in CONSTRAINTS])
        return x, ratios[OUTPUTS.index("DTL")], g


def table2_problem(network: "str | Netlist | None", point: OperatingPoint | None = None) -> Table2:
    """The Table 2 problem of a preset name, a netlist (or its text), or ``None`` for the damper c of Z0.

    Parameters
    ----------
    network : str, Netlist or None
        A preset name ``"Z1"``..``"Z9"``, a netlist or its text, or ``None`` (the damper c).
    point : OperatingPoint, optional
        Default ``OperatingPoint()``, the defaults of :mod:`formulations.defaults`.

    Returns
    -------
    Table2
        Put it behind the solvers' interface with :class:`studies.SuspensionProblem`.

    Raises
    ------
    NetlistError
        (an :class:`InputError`) for an unknown preset name or a malformed netlist.

    Examples
    --------
    >>> table2_problem("Z7").names
    ('C1', 'R', 'L1', 'C2', 'L2')
    >>> table2_problem(None).upper_log10.tolist()
    [5.0]
    """
    return Table2(QuarterCar(None if network is None else resolve(network)), point if point is not None else OperatingPoint())


_BASELINE_CACHE: dict = {}


def _baseline(c: float, road: Road, vehicle: Vehicle) -> RMS:
    key = (c, road, vehicle)
    if key not in _BASELINE_CACHE:
        _BASELINE_CACHE[key] = evaluate(QuarterCar(None), {"c": c}, road, vehicle)
    return _BASELINE_CACHE[key]
