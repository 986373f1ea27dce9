"""The public API of formulations, solvers and studies: names, cheap imports, results, errors.

Expected values come from the exact rational-arithmetic reference or from another route through
the model (a resistor across the motor is the damper k_t k_e / R), never from the call tested.
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
import sympy as sp

import formulations
import solvers
import studies
from formulations.h2.exact import exact_rms
from formulations import InputError, NetlistError, OperatingPoint
from solvers import SolverInputError
from studies.options import dumps

PACKAGES = (formulations, solvers, studies)
#: k_t k_e of the default vehicle (Table 1: 0.99 N/A * 0.99 V s/m)
MOTOR = 0.99 * 0.99


@pytest.mark.parametrize("pkg", PACKAGES, ids=lambda p: p.__name__)
def test_every_exported_name_resolves_and_is_listed(pkg):
    for name in pkg.__all__:
        assert getattr(pkg, name) is not None
        assert name in dir(pkg)
    assert len(set(pkg.__all__)) == len(pkg.__all__)
    with pytest.raises(AttributeError):
        pkg.no_such_name


def test_importing_the_packages_stays_cheap():
    """``import formulations, solvers, studies`` loads none of the heavy libraries, and neither does
    using a numpy-level name (the hmdv tool and every submodule import pay nothing for the API)."""
    code = ("import sys, formulations, solvers, studies\n"
            "heavy = ('casadi', 'cvxpy', 'dask', 'distributed', 'matplotlib', 'sympy', 'scipy', 'pymoo')\n"
            "print([m for m in heavy if m in sys.modules])\n"
            "formulations.OperatingPoint.at(); formulations.Netlist.parse('a-b:R'); studies.RunRecord\n"
            "print([m for m in heavy[:5] if m in sys.modules])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[0] == "[]"
    assert out[1] == "[]"


def test_evaluate_at_an_operating_point_matches_the_exact_reference():
    point = OperatingPoint.at(speed_m_s=10)
    exact = exact_rms(None, None, damping=1200.0, speed=10, q=sp.Rational("0.4764"))
    ours = formulations.evaluate_at(None, {"c": 1200.0}, point)
    assert isinstance(ours, formulations.RMS)
    for k in ("BA", "SWS", "DTL"):
        assert ours[k] == pytest.approx(exact[k], rel=1e-9)
    # the same damper as a resistor across the motor, from a netlist text
    assert formulations.evaluate_at("a-b:R", {"R": MOTOR / 1200.0}, point).to_dict() == \
        pytest.approx(ours.to_dict(), rel=1e-9)


def test_suspension_from_a_preset_a_text_a_netlist_or_none():
    z7 = formulations.suspension("Z7")
    assert z7.network.text() == formulations.PRESETS["Z7"]
    assert formulations.suspension(formulations.PRESETS["Z7"]) == z7
    assert formulations.suspension(z7.network) == z7
    assert formulations.suspension(z7) is z7
    assert formulations.suspension(None).parameter_names == ("c",)


def test_recheck_judges_a_design_by_another_route():
    """A resistor making a 5000 N s/m damper: J = DTL(c=5000) / DTL(c_pas), and BA is worse than Z0's."""
    c_pas = OperatingPoint.at().baseline_damping_Ns_per_m
    stiff = formulations.evaluate_at(None, {"c": 5000.0})
    base = formulations.evaluate_at(None, {"c": c_pas})
    r = formulations.recheck("a-b:R", {"R": MOTOR / 5000.0})
    assert r.J == pytest.approx(stiff.DTL / base.DTL, rel=1e-9)
    assert r.g[0] == pytest.approx(stiff.BA / base.BA - 1, rel=1e-9)
    assert r.g[0] > 0 and not r.feasible
    assert r.positive_real and r.verdict.positive_real
    json.dumps(r.to_dict())
    assert formulations.recheck(None, {"c": c_pas}).feasible


def test_optimize_and_recheck_agree():
    rec = studies.optimize(formulations.Netlist.parse(formulations.PRESETS["Z7"]), solver="ipopt")
    assert isinstance(rec, studies.RunRecord)
    assert rec.network == formulations.PRESETS["Z7"]      # a Netlist is recorded as its text
    assert rec.feasible and rec.J < 1
    again = formulations.recheck(rec.netlist, rec.values, rec.point)
    assert again.feasible and again.positive_real
    assert again.J == pytest.approx(rec.J, rel=1e-7)
    # the record's dict keeps its RMS typed; the project's one encoder writes strict JSON
    assert json.loads(dumps(rec.to_dict()))["rms"] == pytest.approx(rec.rms.to_dict())


@pytest.mark.parametrize("call", [
    lambda: formulations.suspension("Z99"),
    lambda: formulations.evaluate_at("Z99", {}),
    lambda: formulations.table2_problem("Z10"),
    lambda: formulations.pareto_problem("ZZ"),
    lambda: studies.optimize("Z99"),
    lambda: studies.run_fronts(["Z99"], points=3, progress=False),
], ids=["suspension", "evaluate_at", "table2_problem", "pareto_problem", "optimize", "run_fronts"])
def test_unknown_preset_is_a_netlist_error(call):
    with pytest.raises(NetlistError, match="unknown network 'Z"):
        call()


@pytest.mark.parametrize("text", ["a-b", "a-b:X1", "a-a:R", "a-c:R", "a-b:R a-b:R"])
def test_malformed_netlist_is_a_netlist_error(text):
    with pytest.raises(NetlistError):
        formulations.suspension(text)
    with pytest.raises(NetlistError):
        formulations.evaluate_at(text, {"R": 1.0})


@pytest.mark.parametrize("values, match", [
    ({"R": 1.0, "C1": 0.1, "L1": 0.1, "C2": 0.1}, "missing value for element L2"),
    ({"R": 1.0, "C1": 0.1, "L1": 0.1, "C2": 0.1, "L2": -1}, "positive"),
    ({"R": 1.0, "C1": 0.1, "L1": 0.1, "C2": 0.1, "L2": "x"}, "not a number"),
    ({"R": 1.0, "C1": 0.1, "L1": 0.1, "C2": 0.1, "L2": 0.1, "L3": 1}, "unknown element"),
])
def test_bad_element_values_are_input_errors(values, match):
    for call in (formulations.evaluate_at, formulations.recheck, formulations.check_netlist):
        with pytest.raises(NetlistError, match=match):
            call("Z7", values)


@pytest.mark.parametrize("values", [{}, {"c": 0}, {"c": "x"}, {"R": 1.0}])
def test_bad_damper_value_is_an_input_error(values):
    with pytest.raises(InputError):
        formulations.evaluate_at(None, values)


def test_unknown_solver_or_option_is_a_solver_input_error():
    with pytest.raises(SolverInputError, match="unknown solver 'simplex'"):
        studies.optimize("Z7", solver="simplex")
    with pytest.raises(SolverInputError, match="unknown solver"):
        solvers.get_solver("simplex")
    with pytest.raises(SolverInputError, match="option"):
        studies.optimize("Z7", solver="pattern", budget=10, no_such_option=1)


def test_other_bad_input_through_the_api(tmp_path):
    with pytest.raises(InputError, match="points"):
        studies.run_fronts([], points=1)
    with pytest.raises(InputError, match="max_reactive"):
        studies.run_atlas(max_reactive=9, out_dir=tmp_path, progress=False)
    with pytest.raises(InputError):
        formulations.check_coefficients([0], [1, 2])
    with pytest.raises(InputError):
        OperatingPoint.at(speed_m_s=-1)


def test_bad_input_to_the_bound_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="max_degree"):
        studies.run_bound(max_degree=-1, out_dir=None)
    with pytest.raises(InputError, match="starts"):
        studies.run_bound(starts=1.5, out_dir=None)
    with pytest.raises(InputError):
        formulations.BoundSpec(-2)
