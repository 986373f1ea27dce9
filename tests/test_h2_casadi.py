"""The CasADi H2 graph against the numpy path, the exact reference and finite differences.

The graph is accurate where :func:`formulations.h2.graph.in_trusted_band` holds (the band
in which the numpy path trusts one Lyapunov solve); there it must agree with the numpy
path to 1e-6, or, where the numpy path is itself that far off, with the exact rational
reference. Outside the band :func:`formulations.h2.graph.evaluate_casadi` hands over to the
numpy path, so it agrees with it wherever the numpy path gives an RMS.
"""
import itertools
import json

import casadi as ca
import numpy as np
import pytest

from formulations.h2.exact import exact_rms
from formulations.h2 import graph as hc
from formulations.h2.lyapunov import NotStable, evaluate
from formulations.model.quartercar import QuarterCar, make_quarter_car
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle

Z7 = "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"
NETLISTS = [Z7, "a-c:C1 c-b:L1 a-d:L2 d-b:C2 c-d:R"]
BOX = {"L": (1e-9, 0.8), "C": (1e-9, 0.8), "R": (1e-9, 1000.0)}
#: the paper's Table 2 values of Z7 (SI)
Z7_TABLE2 = {"C1": 0.1931, "C2": 0.6447, "R": 615.0, "L1": 0.001, "L2": 0.001}
ROAD, VEHICLE = Road(), Vehicle()
RTOL = 1e-6


def corners(names):
    for bits in itertools.product((0, 1), repeat=len(names)):
        yield {n: BOX[n[0]][b] for n, b in zip(names, bits)}


def random_points(names, count, seed, box=BOX):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield {n: float(np.exp(rng.uniform(*np.log(box[n[0]])))) for n in names}


def as_array(rms):
    return np.array([rms.BA, rms.SWS, rms.DTL], dtype=float)


def exact_array(model, values):
    exact = exact_rms(model.network, values, q=ROAD.noise_intensity)
    return None if exact is None else np.array([exact["BA"], exact["SWS"], exact["DTL"]])


def relerr(a, b):
    return float(np.max(np.abs(a / b - 1)))


@pytest.mark.parametrize("seed, text", list(enumerate(NETLISTS)))
def test_casadi_matches_numpy_at_corners_and_random_points(seed, text):
    model = make_quarter_car(text)
    names = model.parameter_names
    value = hc.BufferedFunction(hc.rms_function(model, VEHICLE, ROAD))
    n_trusted = n_other = 0
    for values in [*corners(names), *random_points(names, 150, seed)]:
        try:
            reference = as_array(evaluate(model, values, ROAD, VEHICLE))
        except NotStable:
            with pytest.raises(NotStable):
                hc.evaluate_casadi(model, values, ROAD, VEHICLE)
            continue
        ours = as_array(hc.evaluate_casadi(model, values, ROAD, VEHICLE))
        A, _, _ = model.state_space(VEHICLE, values, ROAD.decay_per_s, ROAD.gain)
        if not hc.in_trusted_band(A):
            n_other += 1
            assert relerr(ours, reference) <= RTOL, f"evaluate_casadi differs from numpy at {values}"
            continue
        n_trusted += 1
        graph = value(hc.parameter_vector(model, values)).ravel().copy()
        np.testing.assert_array_equal(graph, ours)
        if relerr(graph, reference) > RTOL:
            # the numpy path's single Bartels-Stewart solve can itself be ~1e-6 off: ask the exact reference
            exact = exact_array(model, values)
            assert exact is not None and relerr(graph, exact) <= RTOL, \
                f"CasADi {graph} vs numpy {reference} vs exact {exact} at {values}"
    assert n_trusted >= 40 and n_other >= 10


def test_trusted_corners_of_z7_match_exact_reference():
    model = make_quarter_car(Z7)
    value = hc.rms_function(model, VEHICLE, ROAD)
    checked = 0
    for values in corners(model.parameter_names):
        A, _, _ = model.state_space(VEHICLE, values, ROAD.decay_per_s, ROAD.gain)
        if not hc.in_trusted_band(A):
            continue
        exact = exact_array(model, values)
        ours = np.array(value(hc.parameter_vector(model, values))).ravel()
        assert relerr(ours, exact) <= RTOL, f"corner {values}"
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("damping", [50.0, 860.6, 5000.0])
def test_passive_damper_matches_exact_reference(damping):
    exact = exact_rms(None, None, damping=damping, q=ROAD.noise_intensity)
    ours = hc.evaluate_casadi(QuarterCar(None), {"c": damping}, ROAD, VEHICLE).to_dict()
    graph = np.array(hc.rms_function(QuarterCar(None), VEHICLE, ROAD)([damping])).ravel()
    for i, k in enumerate(("BA", "SWS", "DTL")):
        assert ours[k] == pytest.approx(exact[k], rel=1e-9)
        assert graph[i] == pytest.approx(exact[k], rel=1e-9)


def _gradient_points():
    yield Z7, Z7_TABLE2
    yield QuarterCar(None), {"c": 860.6}
    inner = {"L": (1e-4, 0.8), "C": (1e-3, 0.8), "R": (1.0, 1000.0)}
    for seed, text in enumerate(NETLISTS):
        model = make_quarter_car(text)
        found = 0
        for values in random_points(model.parameter_names, 40, 100 + seed, inner):
            A, _, _ = model.state_space(VEHICLE, values, ROAD.decay_per_s, ROAD.gain)
            if hc.in_trusted_band(A):
                yield text, values
                found += 1
                if found == 2:
                    break


@pytest.mark.parametrize("text, values", list(_gradient_points()))
def test_jacobian_matches_central_differences_in_log_space(text, values):
    model = text if isinstance(text, QuarterCar) else make_quarter_car(text)
    p = hc.parameter_vector(model, values)
    rms, jac = (np.array(x) for x in hc.rms_jacobian_function(model, VEHICLE, ROAD)(p))
    rms = rms.ravel()
    log_jac = jac * p[None, :] / rms[:, None]                # d log rms / d log p
    f = hc.rms_function(model, VEHICLE, ROAD)
    h = 1e-4
    fd = np.zeros_like(log_jac)
    for j in range(p.size):
        step = np.zeros(p.size)
        step[j] = h
        up, down = (np.log(np.array(f(p * np.exp(s))).ravel()) for s in (step, -step))
        fd[:, j] = (up - down) / (2 * h)
    floor = 1e-3 * np.abs(fd).max(axis=1, keepdims=True)    # entries far below their row's scale
    assert np.all(np.abs(log_jac - fd) <= 1e-5 * np.maximum(np.abs(fd), floor)), (log_jac, fd)
    # the scalar-objective gradient is the same derivative
    _, objective, grad = (np.array(x) for x in hc.log_objective_function(model, VEHICLE, ROAD)(p))
    assert objective.item() == pytest.approx(np.sum(np.log10(rms)), rel=1e-12)
    np.testing.assert_allclose(grad.ravel(), (jac / rms[:, None]).sum(axis=0) / np.log(10), rtol=1e-9)


def test_functions_are_cached_per_netlist_text_vehicle_and_road():
    assert hc.rms_function(make_quarter_car(Z7)) is hc.rms_function(make_quarter_car(Z7))
    assert hc.rms_function(make_quarter_car(Z7)) is not hc.rms_function(make_quarter_car(Z7), road=Road(speed_m_s=30.0))
    assert hc.rms_function(QuarterCar(None)) is hc.rms_function(QuarterCar(None))


def test_rms_expression_composes_in_a_larger_graph():
    model = make_quarter_car(Z7)
    p = ca.MX.sym("p", len(model.parameter_names))
    objective = ca.Function("objective", [p], [ca.sum1(ca.log10(hc.rms_expression(model, p)))])
    x = hc.parameter_vector(model, Z7_TABLE2)
    graph = np.array(hc.rms_function(model)(x)).ravel()
    assert float(objective(x)) == pytest.approx(np.sum(np.log10(graph)), rel=1e-14)
    assert float(objective(x)) == pytest.approx(np.sum(np.log10(as_array(evaluate(model, Z7_TABLE2)))), rel=1e-9)
    with pytest.raises(TypeError):
        hc.rms_expression(model, ca.SX.sym("p", len(model.parameter_names)))
    with pytest.raises(ValueError):
        hc.rms_expression(model, ca.MX.sym("p", 2))


def test_stability_indicator_and_not_stable_loops():
    passive = QuarterCar(None)
    indicator = hc.stability_function(passive)
    assert float(indicator([860.6])) > 0
    assert float(indicator([-100.0])) <= 0                 # a negative damper drives the loop unstable
    lossless = make_quarter_car("a-c:L1 c-b:C1")
    with pytest.raises(NotStable):
        hc.evaluate_casadi(lossless, {"L1": 1e-3, "C1": 0.1})


def test_backend_reproduces_numpy_state_space_for_structural_special_cases():
    # capacitor across the terminals (non-diagonal E), inductor loop and capacitor cut-set
    # (deflated conserved modes), tree resistors
    for text in ("a-b:C1 a-c:R c-b:L1", "a-c:L1 c-b:L2 a-b:R", "a-c:C1 c-b:C2 a-b:R", "a-c:R1 c-b:R2 a-b:L1", Z7):
        model = make_quarter_car(text)
        values = {n: {"R": 1e-3, "L": 1e-3, "C": 0.3}[n[0]] for n in model.parameter_names}
        p = ca.SX.sym("p", len(model.parameter_names))
        symbolic = model.state_space(VEHICLE, dict(zip(model.parameter_names, ca.vertsplit(p))),
                                     ROAD.decay_per_s, ROAD.gain, hc.CASADI)
        numeric = ca.Function("abc", [p], [ca.SX(m) for m in symbolic])(hc.parameter_vector(model, values))
        for got, want in zip(numeric, model.state_space(VEHICLE, values, ROAD.decay_per_s, ROAD.gain)):
            np.testing.assert_allclose(np.array(got), want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        reference = as_array(evaluate(model, values, ROAD))
        assert relerr(as_array(hc.evaluate_casadi(model, values, ROAD)), reference) <= RTOL


def test_bench_eval_json(capsys):
    from studies.cli import main

    assert main(["bench-eval", "--repeat", "3", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert set(payload) == {"median_us", "ratio_python_control_over_casadi_value", "median_us_outside_band",
                            "trusted_band"}
    routes = {"casadi_value", "casadi_value_grad", "accurate_value", "accurate_value_grad", "hybrid_value",
              "hybrid_value_grad"}
    assert set(payload["median_us"]) == {"numpy", "python_control", "scipy_lyapunov"} | routes
    assert set(payload["median_us_outside_band"]) == routes
    assert all(v > 0 for v in [*payload["median_us"].values(), *payload["median_us_outside_band"].values()])
    med = payload["median_us"]
    # the ratio is what its name says, of the medians printed beside it
    assert payload["ratio_python_control_over_casadi_value"] == pytest.approx(
        med["python_control"] / med["casadi_value"], rel=1e-9)
    band = payload["trusted_band"]
    assert band["n_points"] == 512 and 0 < band["n_stable"] <= 512
    # the Z7 box: about half of its stable points lie outside the band (module notes of graph.py)
    assert 0.2 < band["share_of_stable_outside"] < 0.8 and 0 < band["share_outside"] < 1
