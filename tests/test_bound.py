"""The immittance bound's forms, loop and admittances against independent references."""
import pickle

import numpy as np
import pytest

from formulations.bound import BoundSpec, bound_problem
from formulations.bound.form import parameter_names, scaled_realisation
from formulations.bound.spec import FREQUENCY_SCALE_RAD_S
from formulations.errors import InputError
from formulations.h2.lyapunov import evaluate, in_trusted_band
from formulations.model.netlist import Netlist
from formulations.model.quartercar import QuarterCar
from formulations.operating_point import OperatingPoint

POINT = OperatingPoint.at()
OMEGA = np.array([0.0, 0.3, 2.0, 9.0, 40.0, 300.0, 5e3])


def full_response(spec, x, point, omega):
    """Y(jw) of the un-reduced scaled realisation, admittance form (no coil), by direct solves."""
    A, B, C, D, b = scaled_realisation(spec, list(x))
    n = spec.n_states
    A, B, C = np.array(A, float).reshape(n, n), np.array(B, float).reshape(n, 1), np.array(C, float).reshape(1, n)
    Y0 = point.baseline_damping_Ns_per_m / point.motor_constant
    out = []
    for w in omega:
        p = 1j * w / FREQUENCY_SCALE_RAD_S
        strict = (C @ np.linalg.solve(p * np.eye(n) - A, B))[0, 0] if n else 0.0
        out.append(Y0 * (strict + D + b * p))
    return np.array(out)


def ipopt(problem, x0):
    import casadi as ca

    x, J, g = problem.casadi_nlp()
    solver = ca.nlpsol("bound", "ipopt", {"x": x, "f": J, "g": g},
                       {"ipopt.print_level": 0, "print_time": 0, "ipopt.tol": 1e-10, "ipopt.sb": "yes"})
    res = solver(x0=x0, lbx=problem.lower, ubx=problem.upper, ubg=0.0)
    return np.array(res["x"]).ravel()


def test_names_and_spec_errors():
    assert parameter_names(BoundSpec(3)) == ("r1", "l1", "g1", "r2", "l2", "g2", "r3", "l3", "g3",
                                             "j21", "j31", "j32", "s")
    assert bound_problem(BoundSpec(6)).dim == 15 + 19
    with pytest.raises(InputError):
        BoundSpec(0, "improper")
    with pytest.raises(InputError):
        BoundSpec(-1)
    with pytest.raises(InputError, match="BoundSpec"):
        bound_problem(2, POINT)


@pytest.mark.parametrize("speed", [10.0, 20.0, 30.0])
def test_degree_zero_is_the_retuned_damper(speed):
    from formulations.problems.retuned import best_damper

    point = POINT.replace(speed_m_s=speed)
    z = best_damper(point)
    p = bound_problem(BoundSpec(0), point)
    x = ipopt(p, p.damper_start(point.baseline_damping_Ns_per_m))
    J, g = p.objective_and_constraints(p.rms(x))
    assert np.all(g <= 1e-8)
    assert J == pytest.approx(z.J, rel=1e-6)
    c = p.admittance(x).constant_S * point.motor_constant
    assert c == pytest.approx(z.damping_Ns_per_m, rel=1e-5)


@pytest.mark.parametrize("spec_from,spec_to", [
    (BoundSpec(1), BoundSpec(3)),
    (BoundSpec(2), BoundSpec(4, "improper")),
    (BoundSpec(2, "improper"), BoundSpec(3, "improper")),
    (BoundSpec(2), BoundSpec(3, active=True)),
    (BoundSpec(2, "improper", active=True), BoundSpec(4, "improper", active=True)),
])
def test_pad_keeps_the_admittance(spec_from, spec_to):
    rng = np.random.default_rng(3)
    small, big = bound_problem(spec_from), bound_problem(spec_to)
    x = small.random_start(rng)
    y_from = full_response(spec_from, x, POINT, OMEGA)
    y_to = full_response(spec_to, big.pad(x, spec_from), POINT, OMEGA)
    np.testing.assert_allclose(y_to, y_from, rtol=1e-12, atol=0)
    np.testing.assert_allclose(big.admittance(big.pad(x, spec_from)).response(OMEGA), y_from, rtol=1e-9)


def test_damper_start_is_the_damper_in_every_spec():
    c = 1200.0
    ref = bound_problem(BoundSpec(0)).rms([np.sqrt(c / POINT.baseline_damping_Ns_per_m)])
    for spec in (BoundSpec(0, active=True), BoundSpec(2), BoundSpec(2, "improper", True)):
        p = bound_problem(spec)
        assert p.rms(p.damper_start(c)).to_dict() == pytest.approx(ref.to_dict(), rel=1e-12)


def test_pad_refuses_what_changes_the_class():
    p = bound_problem(BoundSpec(3))
    with pytest.raises(InputError):
        p.pad([0.5, 0.5], BoundSpec(1, "improper"))
    with pytest.raises(InputError):
        p.pad([1.0, 0.0, 0.0, 1.0], BoundSpec(1, active=True))


def test_port_closed_by_a_constant_is_the_resistor_netlist():
    # Y = D (degree 0): the motor makes it a damper k_t k_e D, i.e. the netlist a-b:R with R = 1/D
    p = bound_problem(BoundSpec(0), POINT)
    Y0 = p.admittance_scale_S
    for D in (30.0, 900.0, 4e4):
        ref = evaluate(QuarterCar(Netlist.parse("a-b:R")), {"R": 1.0 / D}, POINT.road, POINT.vehicle)
        got = p.rms([np.sqrt(D / Y0)])
        for k in ("BA", "SWS", "DTL"):
            assert got[k] == pytest.approx(ref[k], rel=1e-12)


def test_pole_at_infinity_is_the_parallel_rc_netlist():
    # degree 1, improper: Y = D + b s, the netlist a-b:R a-b:C with R = 1/D, C = b
    p = bound_problem(BoundSpec(1, "improper"), POINT)
    Y0 = p.admittance_scale_S
    D, b = 700.0, 12.0
    x = [np.sqrt(D / Y0), np.sqrt(b * FREQUENCY_SCALE_RAD_S / Y0)]
    ref = evaluate(QuarterCar(Netlist.parse("a-b:R a-b:C")), {"R": 1.0 / D, "C": b}, POINT.road, POINT.vehicle)
    got = p.rms(x)
    for k in ("BA", "SWS", "DTL"):
        assert got[k] == pytest.approx(ref[k], rel=1e-10)
    y = p.admittance(x)
    assert (y.improper_F, y.constant_S) == (pytest.approx(b, rel=1e-14), pytest.approx(D, rel=1e-14))


@pytest.mark.parametrize("R_m,L_m,improper", [(0.05, 0.0, False), (0.05, 2e-3, False), (0.0, 2e-3, False),
                                               (0.05, 2e-3, True), (0.05, 0.0, True)])
def test_coil_port_is_the_series_netlist(R_m, L_m, improper):
    # network Y = D (an impedance 1/D, plus l_inf s in the improper branch) in series with the coil:
    # the electrical series R (+ L) of the netlist a-x:R x-b:L on a coil-free vehicle
    point = POINT.replace(coil=(R_m, L_m))
    spec = BoundSpec(1, "improper") if improper else BoundSpec(0)
    p = bound_problem(spec, point)
    Y0 = p.admittance_scale_S
    D, l_inf = 800.0, 1e-3
    x = [np.sqrt(Y0 / D)] + ([np.sqrt(l_inf * Y0 * FREQUENCY_SCALE_RAD_S)] if improper else [])
    # behind a resistive-only coil the improper branch keeps 1e-9 H of series inductance fixed
    floor = 1e-9 if improper and L_m == 0 else 0.0
    R, L = R_m + 1.0 / D, L_m + (l_inf + floor if improper else 0.0)
    plain = POINT.vehicle
    if L > 0:
        ref = evaluate(QuarterCar(Netlist.parse("a-x:R x-b:L")), {"R": R, "L": L}, point.road, plain)
    else:
        ref = evaluate(QuarterCar(Netlist.parse("a-b:R")), {"R": R}, point.road, plain)
    got = p.rms(x)
    for k in ("BA", "SWS", "DTL"):
        assert got[k] == pytest.approx(ref[k], rel=1e-10)
    y = p.admittance(x)   # the network's own Y, before the coil
    np.testing.assert_allclose(y.response([0.0, 10.0, 100.0]),
                               1.0 / (1.0 / D + (l_inf + floor) * 1j * np.array([0.0, 10.0, 100.0]) * improper),
                               rtol=1e-12)


def test_coefficients_of_a_degree_one_admittance():
    # by hand: A = -w0 r^2, B = w0 (g - r l), C = Y0 (g + r l), D = Y0 (l^2 + s^2)
    p = bound_problem(BoundSpec(1), POINT)
    r, l_, g, s = 1.3, 0.4, -0.7, 0.9
    w0, Y0 = FREQUENCY_SCALE_RAD_S, p.admittance_scale_S
    a, BC, D = -w0 * r * r, w0 * (g - r * l_) * Y0 * (g + r * l_), Y0 * (l_ ** 2 + s ** 2)
    y = p.admittance([r, l_, g, s])
    np.testing.assert_allclose(y.den, [1.0, -a], rtol=1e-14)
    np.testing.assert_allclose(y.num, [D, BC - D * a], rtol=1e-13)
    assert y.poles == (pytest.approx(a),)


def test_random_passive_points_are_positive_real():
    rng = np.random.default_rng(11)
    for spec in (BoundSpec(1), BoundSpec(2, "improper"), BoundSpec(3), BoundSpec(3, "improper")):
        p = bound_problem(spec)
        for _ in range(2):
            x = rng.normal(0.0, 1.0, p.dim)      # any point of the form, not only the starts
            v = p.admittance(x).verdict()
            assert v.positive_real, (spec, x, v.reason)


def test_active_admittance_with_negative_feedthrough_is_not_positive_real():
    p = bound_problem(BoundSpec(1, active=True))
    y = p.admittance([1.0, 0.5, -0.3])     # Y(inf) = -0.3 Y0 < 0
    assert not y.verdict().positive_real


def test_casadi_and_numpy_agree_in_the_trusted_band():
    import casadi as ca

    for spec in (BoundSpec(2), BoundSpec(3, "improper"), BoundSpec(2, active=True)):
        p = bound_problem(spec)
        x0 = p.random_start(np.random.default_rng(5))
        assert in_trusted_band(p.state_space(x0)[0])
        x, J, g = p.casadi_nlp()
        Jc, gc = ca.Function("f", [x], [J, g])(x0)
        Jn, gn = p.objective_and_constraints(p.rms(x0))
        assert float(Jc) == pytest.approx(Jn, rel=1e-8)
        np.testing.assert_allclose(np.array(gc).ravel() + 1, gn + 1, rtol=1e-8)


def test_degree_one_warm_started_from_degree_zero_is_better():
    p0, p1 = bound_problem(BoundSpec(0)), bound_problem(BoundSpec(1))
    x0 = ipopt(p0, p0.damper_start(POINT.baseline_damping_Ns_per_m))
    J0, _ = p0.objective_and_constraints(p0.rms(x0))
    start = p1.warm_start(x0, BoundSpec(0), np.random.default_rng(0))
    J_start, _ = p1.objective_and_constraints(p1.rms(start))
    assert J_start == pytest.approx(J0, rel=1e-3)          # the kick moves J by O(kick^2)
    x1 = ipopt(p1, start)
    J1, g1 = p1.objective_and_constraints(p1.rms(x1))
    assert np.all(g1 <= 1e-8)
    assert J1 < J0 - 0.01           # one state buys a lot over the damper (0.896 -> 0.819 at 20 m/s)


def test_unstable_loop_has_no_rms_and_problem_pickles():
    p = bound_problem(BoundSpec(1, active=True))
    assert p.rms([1.0, -50.0, 0.0]) is None     # positive feedback through the controller
    q = pickle.loads(pickle.dumps(p))
    assert q.names == p.names and q.spec == p.spec and q.point == p.point
    assert bound_problem(BoundSpec(0)).rms([0.0]) is None   # no damping at all: undamped loop


def test_casadi_objective_is_nan_where_the_loop_is_not_hurwitz():
    import casadi as ca

    p = bound_problem(BoundSpec(1, active=True))
    x, J, g = p.casadi_nlp()
    f = ca.Function("f", [x], [J, g])
    unstable = [1.0, -50.0, 0.0]
    assert p.rms(unstable) is None
    assert np.isnan(float(f(unstable)[0])) and np.all(np.isnan(np.array(f(unstable)[1])))
    stable = p.random_start(np.random.default_rng(1))
    assert np.isfinite(float(f(stable)[0]))


def test_hurwitz_pivots_decide_stability_without_controllability():
    import casadi as ca

    from formulations.h2.graph import LyapunovH2

    a = ca.SX.sym("a")
    # x2 is uncontrollable from B; its rate is a: stable iff a < 0
    A = ca.vertcat(ca.horzcat(-1.0, 0.0), ca.horzcat(0.0, a))
    h = LyapunovH2(a, A, ca.DM([[1.0], [0.0]]), ca.DM([[1.0, 1.0]]), 1.0)
    y = ca.MX.sym("y")
    piv = ca.Function("piv", [y], [h.hurwitz_pivots(y)])
    assert np.all(np.array(piv(-0.5)) > 0)
    assert np.any(np.array(piv(0.5)) <= 0)


def test_admittance_to_dict_is_json_and_round_trips_the_response():
    import json

    p = bound_problem(BoundSpec(3, "improper"))
    y = p.admittance(p.random_start(np.random.default_rng(2)))
    d = json.loads(json.dumps(y.to_dict()))
    assert d["den"][0] == 1.0 and len(d["num"]) == len(d["den"]) + 1 and d["improper_F"] > 0
    w = np.array([0.5, 5.0, 50.0])
    poly = np.polyval(d["num"], 1j * w) / np.polyval(d["den"], 1j * w)
    np.testing.assert_allclose(y.response(w), poly, rtol=1e-10)


def test_spec_round_trips():
    for spec in (BoundSpec(0), BoundSpec(4, "improper", True)):
        assert BoundSpec.from_dict(spec.to_dict()) == spec


@pytest.mark.parametrize("zero_inputs", [(0,), (0, 1)])
def test_to_active_permutes_and_rescales_to_the_chart(zero_inputs):
    # B_i = g_i - r_i l_i = 0 for the listed states: the chart b_1 = 1 needs a permutation (or C = 0)
    spec = BoundSpec(2)
    x = bound_problem(spec).random_start(np.random.default_rng(4))
    names = parameter_names(spec)
    for i in zero_inputs:
        x[names.index(f"g{i + 1}")] = x[names.index(f"r{i + 1}")] * x[names.index(f"l{i + 1}")]
    active = BoundSpec(2, active=True)
    y = full_response(active, bound_problem(active).pad(x, spec), POINT, OMEGA)
    np.testing.assert_allclose(y, full_response(spec, x, POINT, OMEGA), rtol=1e-12)


def test_dissipation_and_minimum_phase():
    p = bound_problem(BoundSpec(2))
    # r = (1, 0), l = (0, 2), s = 0: R = diag(1, 0), P = 0, S = 4 -> singular values 4, 1, 0
    x = dict(r1=1.0, l1=0.0, g1=0.3, r2=0.0, l2=2.0, g2=0.5, j21=1.0, s=0.0)
    np.testing.assert_allclose(p.dissipation([x[k] for k in p.names]), [4.0, 1.0, 0.0], atol=1e-15)
    assert p.admittance([x[k] for k in p.names]).minimum_phase
    # active: Y = 1 * 0.5 * w0 Y0 / (s + w0) - 0.3 Y0 has its zero at s = +w0 (0.5/0.3 - 1) > 0
    q = bound_problem(BoundSpec(1, active=True))
    y = q.admittance([1.0, 0.5, -0.3])
    assert not y.minimum_phase and y.zeros[0].real == pytest.approx(FREQUENCY_SCALE_RAD_S * (0.5 / 0.3 - 1))
    with pytest.raises(InputError):
        q.dissipation([1.0, 0.5, -0.3])


def test_a_coefficient_that_cancels_to_rounding_is_zero():
    """Y = D s/(s + a) from the state space A = -a, B = 1, C = -D a, D: in floating point the constant
    D a + (-D a) comes out -1.1e-13 for these values, which would make Y fail the exact positive-real
    test; the edge of the form is Re Y(0) = 0, positive real but not strictly."""
    from formulations.bound.admittance import OptimalAdmittance

    a, D = 4.6474252405654966, 196.42524165812804
    raw = np.poly(np.array([[-a]]))[-1] * D + (np.poly(np.array([[-a + D * a]]))[-1] - np.poly(np.array([[-a]]))[-1])
    assert raw < 0.0  # the rounding the transfer function must not keep
    y = OptimalAdmittance.from_state_space(np.array([[-a]]), np.array([[1.0]]), np.array([[-D * a]]), D)
    assert y.num == (D, 0.0) and y.den == (1.0, a)
    v = y.verdict()
    assert v.positive_real and "not strictly" in v.reason
