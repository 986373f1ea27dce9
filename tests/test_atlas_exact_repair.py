"""The exact repair: a record the numpy path finds feasible and exact arithmetic does not, moved back inside."""
from __future__ import annotations

import numpy as np
import pytest

from formulations.h2.exact import exact_rms
from formulations.h2.lyapunov import RMS
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.problems.table2 import table2_problem
from studies.atlas.exact_repair import repair

POINT = OperatingPoint.at()
# a nested-engine optimum of the paper box (2026-12-25): R1 = 1e-9 ohm beside C1 = 1e-9 F, far below the
# trusted band; the numpy path puts it on the BA constraint, exact arithmetic 1.1e-8 outside
NETLIST = "a-c:R1 a-c:C1 c-b:C2 c-d:R2 d-b:L1"
VALUES = {"R1": 1.000000000088369e-09, "C1": 1.036167425116611e-09, "C2": 0.7999999999999992,
          "R2": 0.0007974533717194352, "L1": 1.0000000000019183e-09}


def _exact(values):
    t = table2_problem(NETLIST, POINT)
    ex = exact_rms(Netlist.parse(NETLIST), values, vehicle=POINT.vehicle, road=POINT.road)
    return t.objective_and_constraints(RMS(ex["BA"], ex["SWS"], ex["DTL"]))


@pytest.mark.slow
def test_a_design_a_hair_outside_by_exact_numbers_is_moved_inside():
    J0, g0 = _exact(VALUES)
    assert np.max(g0) > 0.0                       # the case: outside by exact arithmetic
    t = table2_problem(NETLIST, POINT)
    assert t.objective_and_constraints(t.rms(np.log10([VALUES[n] for n in t.names])))[1].max() <= 1e-7
    values, rms = repair(NETLIST, VALUES, POINT)
    J1, g1 = _exact(values)                       # judged again here, from the returned values alone
    assert np.all(g1 <= 0.0)
    assert J1 == pytest.approx(J0, rel=1e-6)      # a hair away: the same design to the tables' digits
    assert rms.DTL == pytest.approx(exact_rms(Netlist.parse(NETLIST), values, vehicle=POINT.vehicle, road=POINT.road)["DTL"],
                                    rel=1e-12)


@pytest.mark.slow
def test_the_exact_check_repairs_a_nested_record_and_leaves_the_shipped_explorers():
    import dataclasses
    import math

    from formulations.atlas import AtlasNetwork
    from studies.atlas.exact_check import ExactCheck, apply, check
    from studies.atlas.record import NetworkResult

    t = table2_problem(NETLIST, POINT)
    rms = t.rms([math.log10(VALUES[n]) for n in t.names])
    J, g = t.objective_and_constraints(rms)
    net = AtlasNetwork("(R1 | C1) + (C2 | (R2 + L1))", NETLIST, 1, 2, True, True, None, n_R=2)
    rec = NetworkResult(net, POINT, 8, 2, 0, 100, bool(max(g) <= 0), float(J), 0.0, dict(VALUES), rms, {}, True,
                        0, 1, 1, 1, 0.0, None, None, None, best_start="warm:R2=open")
    assert rec.feasible
    mixed = apply(rec, check(dataclasses.replace(rec, explorer="mixed")))
    assert not mixed.feasible                             # the exact check's verdict, no repair
    nested = dataclasses.replace(rec, explorer="nested")
    chk = ExactCheck.from_dict(check(nested).to_dict())   # as the checkpoint keeps it
    out = apply(nested, chk)
    assert out.feasible and out.best_start == "warm:R2=open+exact" and out.values != VALUES
    assert out.J == pytest.approx(_exact(out.values)[0], rel=1e-12) and out.J == pytest.approx(J, rel=1e-6)
