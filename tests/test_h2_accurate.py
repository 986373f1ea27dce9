"""The accurate and hybrid H2 routes that IPOPT sees, against the exact rational reference.

Values: at every corner and at random points of the element box, the routes' variances must
match the exact reference to 1e-6 (where the loop has an RMS) or be NaN (where it has none).
Gradients: against central differences of the exact reference itself (rational arithmetic,
relative step 1e-6: truncation ~1e-12, rounding of the float RMS ~1e-10), as elasticities
d ln v_i / d ln p_k, within 1e-6 of the largest elasticity of the row (at least 1e-6).
Optima: IPOPT through the fast graph and through the default route, re-evaluated by numpy.
"""
import dataclasses
import itertools

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from formulations.h2.exact import exact_rms
from formulations.errors import InputError
from formulations.h2 import accurate as acc
from formulations.h2 import graph
from formulations.model.quartercar import make_quarter_car
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle
from formulations.problems import table2 as t2
from studies.problems import SuspensionProblem

Z7 = "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"
SERIES_RL = "a-c:R c-b:L1"
BOX = {"L": (1e-9, 0.8), "C": (1e-9, 0.8), "R": (1e-9, 1000.0)}
ROAD, VEHICLE = Road(), Vehicle()
OUT = ("BA", "SWS", "DTL")
RTOL = 1e-6


def _u(model, values):
    return np.log([float(values[n]) for n in model.parameter_names])


def _rational(values):
    return {k: sp.Rational(repr(float(v))) for k, v in values.items()}


def _exact_variances(model, values):
    ex = exact_rms(model.network, values, q=sp.Rational(repr(ROAD.noise_intensity)))
    return None if ex is None else np.array([ex[k] for k in OUT]) ** 2


def _points(names, n_random, seed):
    for bits in itertools.product((0, 1), repeat=len(names)):
        yield {n: BOX[n[0]][b] for n, b in zip(names, bits)}
    rng = np.random.default_rng(seed)
    for _ in range(n_random):
        yield {n: float(np.exp(rng.uniform(*np.log(BOX[n[0]])))) for n in names}


@pytest.mark.slow
@pytest.mark.parametrize("route", ["accurate", "hybrid"])
def test_values_match_exact_reference_at_corners_and_random_points(route):
    model = make_quarter_car(Z7)
    ev = acc.evaluator(model, VEHICLE, ROAD, route)
    # where the numpy path has no RMS the hybrid route hands IPOPT the graph's guide (module notes)
    accurate = acc.evaluator(model, VEHICLE, ROAD, "accurate")
    n_out = n_in = 0
    for values in _points(model.parameter_names, 12, 7):
        values = _rational(values)
        exact = _exact_variances(model, values)
        ours = ev(_u(model, values), 0).ravel()
        no_rms = np.all(np.isnan(accurate(_u(model, values), 0)))
        if exact is None:
            assert no_rms, f"exact: not stable; ours {ours} at {values}"
            continue
        if no_rms:
            # the numpy path's documented exception: an all-but-undamped loop (tests/test_accuracy.py)
            ex = exact_rms(model.network, values, q=sp.Rational(repr(ROAD.noise_intensity)), with_damping=True)
            assert ex["min_damping_ratio"] < 1e-5 or ex["BA"] > 1e4, f"ours: not stable at {values}"
            continue
        assert np.max(np.abs(ours / exact - 1)) <= RTOL, f"{ours} vs exact {exact} at {values}"
        n_in += ev.point(_u(model, values)).in_band
        n_out += not ev.point(_u(model, values)).in_band
    assert n_out >= 5 and n_in >= 3


def _exact_elasticities(model, values, h=sp.Rational(1, 10**6)):
    E = np.zeros((3, len(model.parameter_names)))
    for k, n in enumerate(model.parameter_names):
        up, down = dict(values), dict(values)
        up[n], down[n] = values[n] * (1 + h), values[n] * (1 - h)
        vu, vd = _exact_variances(model, up), _exact_variances(model, down)
        E[:, k] = (np.log(vu) - np.log(vd)) / (2 * float(h))
    return E


#: points of the Z7 box: inside the trusted band, outside it, and on the box
GRADIENT_POINTS = [
    (Z7, {"C1": 0.1931, "C2": 0.6447, "R": 615.0, "L1": 0.001, "L2": 0.001}),     # the paper's optimum
    (Z7, {"C1": 1e-9, "R": 1000.0, "L1": 1e-9, "C2": 1e-9, "L2": 1e-9}),            # a corner, outside
    (Z7, {"C1": 10**-7.22, "R": 10**2.31, "L1": 10**-5.75, "C2": 10**-8.06, "L2": 10**-3.4}),
    (Z7, {"C1": 10**-3.03, "R": 10**-1.23, "L1": 10**-3.52, "C2": 10**-5.58, "L2": 10**-0.12}),
    (SERIES_RL, {"R": 1e-9, "L1": 1e-9}),
    (SERIES_RL, {"R": 700.0, "L1": 1e-3}),
]


@pytest.mark.slow
@pytest.mark.parametrize("text, values", GRADIENT_POINTS)
def test_gradient_matches_differences_of_the_exact_reference(text, values):
    model = make_quarter_car(text)
    values = _rational(values)
    exact = _exact_elasticities(model, values)
    u = _u(model, values)
    scale = np.maximum(np.abs(exact).max(axis=1, keepdims=True), 1.0)
    ev = acc.evaluator(model, VEHICLE, ROAD, "hybrid")
    v, J = ev(u, 0).ravel(), ev(u, 1)
    assert np.all(np.abs(J / v[:, None] - exact) <= RTOL * scale), (J / v[:, None], exact)


@pytest.mark.parametrize("route", ["accurate", "hybrid"])
def test_hessian_matches_differences_of_the_gradient(route):
    model = make_quarter_car(Z7)
    ev = acc.evaluator(model, VEHICLE, ROAD, route)
    u = _u(model, {"C1": 0.1931, "C2": 0.6447, "R": 615.0, "L1": 0.001, "L2": 0.001})
    H = ev(u, 2).reshape(3, 5, 5, order="F")
    # Richardson-extrapolated central differences (truncation O(h^4)) at a step well above the
    # accurate route's gradient noise: a plain difference at h = 1e-4 amplifies that noise (about
    # 1e-9 relative with numpy 2.4 / scipy 1.17) to 3e-5
    h = 1e-3
    for k in range(5):
        e = np.zeros(5)
        e[k] = h
        d1 = (ev(u + e, 1) - ev(u - e, 1)) / (2 * h)
        d2 = (ev(u + 2 * e, 1) - ev(u - 2 * e, 1)) / (4 * h)
        fd = (4 * d1 - d2) / 3
        np.testing.assert_allclose(H[:, :, k], fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())
    np.testing.assert_allclose(H, H.transpose(0, 2, 1), rtol=1e-9)


def test_callback_in_a_casadi_graph_and_its_derivatives():
    model = make_quarter_car(Z7)
    u = ca.MX.sym("u", 5)
    rms = acc.log_rms_expression(model, u, VEHICLE, ROAD)
    f = ca.Function("f", [u], [rms, ca.jacobian(rms, u), ca.hessian(ca.sum1(rms), u)[0]])
    point = _u(model, {"C1": 1e-9, "R": 1000.0, "L1": 1e-9, "C2": 1e-9, "L2": 1e-9})
    r, J, H = (np.array(x) for x in f(point))
    ev = acc.evaluator(model, VEHICLE, ROAD, "hybrid")
    v = ev(point, 0).ravel()
    np.testing.assert_allclose(r.ravel(), np.sqrt(v), rtol=1e-14)
    np.testing.assert_allclose(J, ev(point, 1) / (2 * np.sqrt(v))[:, None], rtol=1e-12)
    assert np.all(np.isfinite(H)) and np.allclose(H, H.T, rtol=1e-8, atol=1e-12 * np.abs(H).max())
    with pytest.raises(InputError):
        acc.log_rms_expression(model, u, VEHICLE, ROAD, "exact")


def test_no_rms_is_nan_on_the_accurate_route_and_the_graph_s_guide_on_the_hybrid_one():
    lossless = make_quarter_car("a-c:L1 c-b:C1")
    u = np.log([1e-3, 0.1])
    ev = acc.evaluator(lossless, VEHICLE, ROAD, "accurate")
    assert all(np.all(np.isnan(ev(u, order))) for order in range(3))
    # Z7 at a Sobol start whose loop is too lightly damped to resolve (damping ratio ~1e-10)
    model = make_quarter_car(Z7)
    u = np.log(10.0) * np.array([-4.4303, -4.9069, -5.3128, -3.9311, -1.0002])
    assert np.all(np.isnan(acc.evaluator(model, VEHICLE, ROAD, "accurate")(u, 0)))
    hybrid = acc.evaluator(model, VEHICLE, ROAD, "hybrid")
    fast = np.array(graph.rms_function(model, VEHICLE, ROAD)(np.exp(u))).ravel() ** 2
    np.testing.assert_allclose(hybrid(u, 0).ravel(), fast, rtol=1e-12)
    assert hybrid.counts["not_stable"] >= 1


def _solve(problem, route, starts):
    from solvers import ipopt

    prob = SuspensionProblem(problem.label, dataclasses.replace(problem.table2, route=route))
    results = [ipopt.solve(prob, x0=s) for s in starts]
    feasible = [r for r in results if r.feasible]
    return min(feasible, key=lambda r: r.f), results


@pytest.mark.slow
@pytest.mark.parametrize("network", ["Z2", "Z7", "a-b:R a-b:C1", SERIES_RL])
def test_optima_do_not_move_with_the_accurate_route(network):
    from solvers.multistart import sobol_starts

    problem = SuspensionProblem(network, t2.table2_problem(network))
    starts = sobol_starts(problem, 8, 0)
    fast, _ = _solve(problem, "fast", starts)
    hybrid, _ = _solve(problem, "hybrid", starts)
    # both re-evaluated by the numpy path (Result.f comes from problem.evaluate)
    assert hybrid.f == pytest.approx(fast.f, rel=1e-6)
    assert all(problem.table2.rms(r.x) is not None for r in (fast, hybrid))


@pytest.mark.parametrize("x", [[-9.0, 2.7, -9.0, np.log10(0.8), -9.0], [-9.0, 1.0, -9.0, -7.0, np.log10(0.8)]])
def test_fast_graph_goes_wrong_where_the_default_route_is_right(x):
    # stable points of the Z7 box outside the trusted band where one vech solve is 1e-2 .. 1
    # off (the BA variance): what IPOPT would see through the fast graph alone
    model = make_quarter_car(Z7)
    values = _rational({n: 10.0 ** xi for n, xi in zip(model.parameter_names, x)})
    exact = _exact_variances(model, values)
    u = _u(model, values)
    fast = np.array(graph.rms_function(model, VEHICLE, ROAD)(np.exp(u))).ravel() ** 2
    ours = acc.evaluator(model, VEHICLE, ROAD, "hybrid")(u, 0).ravel()
    assert not acc.evaluator(model, VEHICLE, ROAD, "hybrid").point(u).in_band
    assert np.max(np.abs(fast / exact - 1)) > 1e-2
    assert np.max(np.abs(ours / exact - 1)) <= RTOL
