"""The motor coil R_m, L_m in series with the network: exact references, zero-coil identity, the damping cap."""
import json

import numpy as np
import pytest

from formulations.h2.exact import exact_rms
from formulations.analysis.responses import equivalent_damping_ratio, frequency_response
from formulations.errors import InputError
from formulations.h2.graph import evaluate_casadi, rms_function
from formulations.h2.lyapunov import evaluate
from formulations.model.netlist import Netlist
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle
from formulations.operating_point import OperatingPoint
from formulations.paper.data import TABLE2_SI
from formulations.paper.presets import PRESETS
from studies.cli import main

ROAD = Road(noise_intensity=0.5)
OUT = ("BA", "SWS", "DTL")

#: the cases: the presets at their Table 2 values and three small netlists, at k_t k_e = 0.9801
#: (Table 1) and 100; each is checked against the exact rational-arithmetic reference
CASES = (("Z1", 0.9801), ("Z1", 100.0), ("Z3", 100.0), ("Z7", 0.9801), ("a-b:R", 0.9801),
         ("a-b:R a-b:C1", 100.0), ("a-c:L1 c-b:R", 0.9801))
VALUES = {"a-b:R": {"R": 0.7}, "a-c:L1 c-b:R": {"L1": 0.01, "R": 0.5}, "a-b:R a-b:C1": {"R": 1e-3, "C1": 0.3}}


def _vehicle(kk):
    return Vehicle() if kk == 0.9801 else Vehicle().with_motor_constant(kk)


@pytest.mark.parametrize("case", CASES)
def test_zero_coil_reproduces_the_numbers_without_a_coil_bit_for_bit(case):
    # a zero coil adds no branch to the circuit, so every number is the same float as without
    # one; both are the exact reference's to the accuracy the project states (1e-6). (Until
    # numpy 2.4 / scipy 1.17 this compared with hex values recorded before the coil existed:
    # those move in their last bits with the libraries, the property does not.)
    name, kk = case
    net = Netlist.parse(PRESETS.get(name, name))
    model = QuarterCar(net)
    values = VALUES.get(name) or TABLE2_SI[name]
    want = exact_rms(net, values, vehicle=_vehicle(kk), q=Road().noise_intensity)
    for ev in (evaluate, evaluate_casadi):
        plain, zero = (ev(model, values, Road(), v) for v in (_vehicle(kk), _vehicle(kk).with_coil(0.0, 0.0)))
        assert tuple(plain[k].hex() for k in OUT) == tuple(zero[k].hex() for k in OUT)
        _close(plain, want, 1e-6)


def _close(got, want, rel):
    for k in OUT:
        assert got[k] == pytest.approx(want[k], rel=rel), k


def test_coil_resistance_is_a_resistor_in_series():
    # independent reference: the network "R" behind R_m is the network "R" of value R + R_m
    v = Vehicle().with_coil(0.3, 0.0)
    want = exact_rms(Netlist.parse("a-b:R"), {"R": 0.7 + 0.3}, q=0.5)
    for ev in (evaluate, evaluate_casadi):
        _close(ev(QuarterCar(Netlist.parse("a-b:R")), {"R": 0.7}, ROAD, v), want, 1e-9)


def test_coil_inductance_is_an_inductor_in_series():
    # independent reference: the network "R" behind L_m is the series netlist L + R without a coil
    v = Vehicle().with_coil(0.0, 0.02)
    want = exact_rms(Netlist.parse("a-c:L1 c-b:R"), {"L1": 0.02, "R": 0.7}, q=0.5)
    for ev in (evaluate, evaluate_casadi):
        _close(ev(QuarterCar(Netlist.parse("a-b:R")), {"R": 0.7}, ROAD, v), want, 1e-9)
    # both coil elements, and a network that starts with an inductor (an inductor cut-set at terminal a)
    v = Vehicle().with_coil(0.2, 0.02)
    want = exact_rms(Netlist.parse("a-d:R1 d-e:L2 e-c:L1 c-b:R"), {"R1": 0.2, "L2": 0.02, "L1": 0.01, "R": 0.5},
                     q=0.5)
    _close(evaluate(QuarterCar(Netlist.parse("a-c:L1 c-b:R")), {"L1": 0.01, "R": 0.5}, ROAD, v), want, 1e-9)


@pytest.mark.parametrize("name,kk,coil", [("Z7", 100.0, (0.05, 2e-4)), ("Z3", 1000.0, (1.0, 0.01))])
def test_coil_on_a_bridge_against_the_exact_reference(name, kk, coil):
    net = Netlist.parse(PRESETS[name])
    values = {"L1": 0.05, "L2": 0.2, "C1": 0.3, "C2": 0.1, "R": 0.4}
    v = Vehicle().with_motor_constant(kk).with_coil(*coil)
    want = exact_rms(net, values, vehicle=v, q=0.5)
    assert want is not None
    _close(evaluate(QuarterCar(net), values, ROAD, v), want, 1e-8)
    _close(evaluate_casadi(QuarterCar(net), values, ROAD, v), want, 1e-8)


def test_the_coil_caps_the_damping_at_kk_over_R_m():
    # a resistor network shorted (R -> 0) behind R_m is the damper k_t k_e / R_m
    kk, rm = 100.0, 0.25
    v = Vehicle().with_motor_constant(kk).with_coil(rm, 0.0)
    got = evaluate(QuarterCar(Netlist.parse("a-b:R")), {"R": 1e-12}, ROAD, v)
    want = exact_rms(None, {}, damping=kk / rm, q=0.5)
    _close(got, want, 1e-9)


def test_the_damper_Z0_gets_no_coil():
    a = evaluate(QuarterCar(None), {"c": 1200.0}, ROAD, Vehicle())
    b = evaluate(QuarterCar(None), {"c": 1200.0}, ROAD, Vehicle().with_coil(1.0, 0.01))
    assert a == b


def test_the_casadi_graph_is_built_per_coil():
    m = QuarterCar(Netlist.parse("a-b:R"))
    f0 = rms_function(m, Vehicle(), ROAD)
    f1 = rms_function(m, Vehicle().with_coil(0.5, 0.0), ROAD)
    assert f0 is not f1
    r0, r1 = (np.array(f(np.array([0.5]))).ravel() for f in (f0, f1))
    assert r1[2] != pytest.approx(r0[2], rel=1e-3)
    assert r1[2] == pytest.approx(evaluate(m, {"R": 1.0}, ROAD, Vehicle()).DTL, rel=1e-9)


def test_frequency_response_and_damping_ratio_see_the_coil():
    v = Vehicle().with_coil(0.3, 0.0)
    point = OperatingPoint(vehicle=v)
    f = [0.5, 3.0, 12.0]
    got = frequency_response(QuarterCar(Netlist.parse("a-b:R")), {"R": 0.7}, f, point)
    want = frequency_response(QuarterCar(Netlist.parse("a-b:R")), {"R": 1.0}, f, OperatingPoint())
    for k in OUT:
        np.testing.assert_allclose(got[k], want[k], rtol=1e-10)
    net = Netlist.parse("a-c:C1 c-b:R")
    z = equivalent_damping_ratio(net, {"C1": 0.1, "R": 0.7}, f, v)
    z_series = equivalent_damping_ratio(net, {"C1": 0.1, "R": 1.0}, f, Vehicle())
    np.testing.assert_allclose(z, z_series, rtol=1e-12)


@pytest.mark.parametrize("bad", [(-1.0, 0.0), (0.0, float("nan")), (float("inf"), 0.0), ("x", 0.0)])
def test_bad_coil_values_are_input_errors(bad):
    with pytest.raises(InputError):
        Vehicle().with_coil(*bad) if not isinstance(bad[0], str) else Vehicle(coil_resistance_ohm=bad[0])


@pytest.mark.parametrize("argv", [["--coil", "-1,0"], ["--coil", "1"], ["--coil", "1,nan"], ["--coil", "a,b"],
                                  ["--coil", "1,0,2"], ["--coil", "inf,0"], ["--motor-constant", "-2"],
                                  ["--motor-constant", "nan"], ["--motor-constant", "x"]])
def test_bad_coil_or_motor_constant_on_the_cli_is_one_line_exit_2(capsys, argv):
    with pytest.raises(SystemExit) as e:
        main(["evaluate", "--network", "Z7", "--paper-values", *argv])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_coil_on_the_cli_is_used_and_recorded(capsys):
    assert main(["evaluate", "--netlist", "a-b:R", "--values", "R=0.7", "--coil", "0.3,0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["coil_resistance_ohm"], out["coil_inductance_H"], out["motor_constant"]) == (0.3, 0.0, 0.9801)
    want = evaluate(QuarterCar(Netlist.parse("a-b:R")), {"R": 1.0}, Road())
    assert out["rms"]["DTL"] == pytest.approx(want.DTL, rel=1e-12)


@pytest.mark.parametrize("route", ["accurate", "hybrid"])
def test_the_accurate_routes_and_the_table2_problem_see_the_coil(route):
    from formulations.h2.accurate import evaluator
    from formulations.problems.table2 import table2_problem

    v = Vehicle().with_coil(0.3, 0.0)
    want = evaluate(QuarterCar(Netlist.parse("a-b:R")), {"R": 1.0}, ROAD, Vehicle())
    var = evaluator(QuarterCar(Netlist.parse("a-b:R")), v, ROAD, route)([np.log(0.7)], 0).ravel()
    np.testing.assert_allclose(np.sqrt(var), [want[k] for k in OUT], rtol=1e-9)
    point = OperatingPoint.at(coil=(0.3, 0.0))
    got = table2_problem("a-b:R", point).rms([np.log10(0.7)])
    want = table2_problem("a-b:R", OperatingPoint.at()).rms([0.0])
    _close(got, want, 1e-9)
