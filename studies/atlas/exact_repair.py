"""An optimum the exact check finds a hair outside the constraints, moved back inside on exact numbers.

Where a resistor sits beside a capacitor far below the trusted band, the numpy path's RMS is off by up to
a few parts in 1e5 (:mod:`.exact_check`), and an optimiser on that path ends on an active constraint that
exact arithmetic puts outside by as much: a record feasible by the numpy path, not by the exact check. The
design is then lost although a feasible one lies a hair away. :func:`repair` runs SLSQP from the record's
values on the exact RMS itself (:func:`.exact_check.exact_rms_at`, forward differences in the
log10 variables), a margin inside the constraints, and keeps the end point only where exact arithmetic
finds it feasible. Each exact evaluation costs 5-50 ms, a repair 7-80 of them.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from formulations.h2.lyapunov import RMS
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.problems import table2 as t2

from .exact_check import exact_rms_at

#: margins inside the constraints (g <= -margin), tried in turn until the end point is exactly feasible
MARGINS = (1e-9, 1e-7, 1e-5)
#: SLSQP's iterations per margin and its forward-difference step in log10 units
MAX_ITER, STEP_LOG10 = 30, 1e-8


def repair(netlist: str, values: dict, point: OperatingPoint) -> tuple[dict, RMS] | None:
    """``(values, exact RMS)`` of an exactly feasible design near ``values`` (SI), or None where none was found.

    Examples
    --------
    >>> from formulations.operating_point import OperatingPoint
    >>> out = repair("a-b:R", {"R": 5e-4}, OperatingPoint.at())
    >>> out is None or sorted(out[0]) == ["R"]
    True
    """
    net = Netlist.parse(netlist)
    table2 = t2.table2_problem(net, point)
    cache: dict = {}

    def exact(x):
        key = tuple(np.asarray(x, float))
        if key not in cache:
            rms = exact_rms_at(net, table2.values(np.asarray(x, float)), point)
            cache[key] = (rms, *((math.inf, np.full(2, math.inf)) if rms is None
                                 else table2.objective_and_constraints(rms)))
        return cache[key]

    x = np.log10([values[n] for n in table2.names])
    bounds = list(zip(table2.lower_log10, table2.upper_log10))
    for margin in MARGINS:
        res = minimize(lambda z: exact(z)[1], x, method="SLSQP", bounds=bounds,
                       constraints=[{"type": "ineq", "fun": lambda z, m=margin: -(exact(z)[2] + m)}],
                       options={"ftol": 1e-12, "maxiter": MAX_ITER, "eps": STEP_LOG10})
        rms, _, g = exact(res.x)
        if rms is not None and np.all(g <= 0.0):
            return table2.values(res.x), rms
        x = res.x
    return None


__all__ = ["MARGINS", "repair"]
