"""The exact check of atlas optima: where the numpy path is off, the record takes the truth."""
import dataclasses

import pytest

from formulations.atlas import AtlasNetwork
from formulations.operating_point import OperatingPoint
from formulations.problems import table2 as t2
from studies.atlas.exact_check import EXACT_RTOL, apply, check
from studies.atlas.record import NetworkResult

#: an Atlas II optimum in the wide box: R2 C2 ~ 6e-16 s, where the numpy path loses digits
NETLIST = "a-c:R1 a-c:C1 c-b:R2 c-b:C2"
VALUES = {"R1": 0.00038389214437015775, "C1": 1.3995334004845774, "R2": 8.580861845270282e-12,
          "C2": 6.692027620739536e-05}
#: BA there by the sympy reference of the previous version (sympy's solve, expression trees), not this code
BA_EXACT = 1.6118485446930482


def _record(values, point, BA=None):
    """The atlas record at ``values``; ``BA`` in place of the numpy path's, as a numeric path that got it wrong
    would have it (how wrong the numpy path is there has changed with numpy's and scipy's releases, 24 % low
    in numpy 2.3 and 2.6 % in numpy 2.4.6 with scipy 1.17.1, and with its own Schur coordinates, 1e-4)."""
    problem = t2.table2_problem(NETLIST, point)
    rms = problem.rms([__import__("math").log10(values[n]) for n in problem.names])
    if BA is not None:
        rms = dataclasses.replace(rms, BA=BA)
    J, g = problem.objective_and_constraints(rms)
    net = AtlasNetwork("(R1 | C1) + (R2 | C2)", NETLIST, 0, 2, True, True, None, n_R=2)
    return NetworkResult(net, point, 16, 2, 0, 100, bool(max(g) <= 0), float(J), 0.0, dict(values), rms, {}, True,
                         0, 1, 1, 1, 0.0, None, None, None)


def test_a_record_the_numpy_path_got_wrong_takes_the_exact_rms_and_is_infeasible():
    point = OperatingPoint.at(box="wide")
    rec = _record(VALUES, point, BA=0.76 * BA_EXACT)
    assert rec.feasible and rec.rms.BA < 0.8 * BA_EXACT        # what the numeric path says: a feasible design
    out = apply(rec, check(rec))
    assert out.exact_rel_error > 0.2 and out.numeric_rms["BA"] == pytest.approx(rec.rms.BA)
    assert out.rms.BA == pytest.approx(BA_EXACT, rel=1e-12)
    assert not out.feasible and out.reduction is None          # BA above the baseline's in truth


def test_a_record_the_numpy_path_got_right_is_unchanged():
    point = OperatingPoint.at(box="wide")
    rec = _record(dict(VALUES, R2=1e-3), point)
    out = apply(rec, check(rec))
    assert out.exact_rel_error <= EXACT_RTOL and out.numeric_rms is None
    assert (out.J, out.feasible, out.rms) == (rec.J, rec.feasible, rec.rms)
