"""The Section 3.3 / 4 analyses: Z0*, frequency responses, equivalent damping ratio, sensitivity
maps, time domain, speed sweep and motor-constant sweep, on small grids and cheap solvers."""
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg, optimize

from formulations.analysis import responses as resp
from formulations.analysis.simulate import discretise, simulate_many
from formulations.h2.lyapunov import evaluate
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle
from formulations.operating_point import OperatingPoint
from formulations.paper import data as paper
from formulations.paper.presets import resolve
from formulations.problems.retuned import best_damper, damper_point
from solvers import SOLVERS
from studies import analyses as an

#: our Table 2 optimum of Z7 at 20 m/s (IPOPT multistart), SI
Z7_OPT = {"C1": 0.7999997194368295, "R": 0.0007975504012819534, "L1": 1.0001472794610672e-09,
          "C2": 2.8280602414436155e-05, "L2": 1.0001786203144717e-09}
C_PAS = 860.6
#: the point of the paper's Table 2 (20 m/s), the baseline damper written out
POINT = OperatingPoint.at(speed_m_s=20.0, baseline_damping_Ns_per_m=C_PAS)


@pytest.fixture(scope="module")
def z0_star():
    return best_damper(POINT)


def _cheap_solver(problem, x0=None, seed=0):
    return SOLVERS["ipopt"](problem, x0=x0, budget=60, seed=seed)


def _jsonable(d):
    json.dumps(d, allow_nan=False)


# ------------------------------------------------------------------------------------- Z0*
def test_best_damper_matches_direct_one_dimensional_search(z0_star):
    road, vehicle = POINT.road, POINT.vehicle
    assert z0_star.feasible and z0_star.J < 1.0
    # direct search 1: a plain log grid over two decades, no refinement
    grid = np.logspace(2, 4, 801)
    pts = [damper_point(c, POINT) for c in grid]
    feasible = [p for p in pts if p.feasible]
    best_grid = min(feasible, key=lambda p: p.J)
    assert z0_star.J <= best_grid.J + 1e-12
    spacing = math.log10(grid[1] / grid[0])
    assert abs(math.log10(z0_star.damping_Ns_per_m / best_grid.damping_Ns_per_m)) <= spacing
    # direct search 2: DTL falls with c while BA has its minimum below c_pas, so the optimum is
    # the root of BA(c) = BA_pas above c_pas: solve it independently with brentq
    ba_pas = evaluate(QuarterCar(None), {"c": C_PAS}, road, vehicle).BA
    root = optimize.brentq(lambda c: evaluate(QuarterCar(None), {"c": c}, road, vehicle).BA - ba_pas,
                           1.05 * C_PAS, 1e4, xtol=1e-10, rtol=1e-14)
    assert z0_star.damping_Ns_per_m == pytest.approx(root, rel=1e-8)
    assert z0_star.active == ["BA"]
    _jsonable(z0_star.to_dict())


# ------------------------------------------------------------------------ frequency response
def test_frequency_response_against_direct_resolvent():
    model, road, vehicle = QuarterCar(resolve("Z7")), POINT.road, POINT.vehicle
    f = 3.7
    A, B, C = model.state_space(vehicle, Z7_OPT, road.decay_per_s, road.gain)
    s = 2j * np.pi * f
    direct = C @ np.linalg.inv(s * np.eye(A.shape[0]) - A) @ B
    per_w = resp.frequency_response(model, Z7_OPT, [f], POINT, per="white_noise")
    per_z = resp.frequency_response(model, Z7_OPT, [f], POINT)
    h_road = road.gain / (s + road.decay_per_s)         # z_r = b / (s + a) w
    for i, k in enumerate(("BA", "SWS", "DTL")):
        assert per_w[k][0] == pytest.approx(direct[i, 0], rel=1e-9)
        assert per_z[k][0] == pytest.approx(direct[i, 0] / h_road, rel=1e-9)


def test_damper_frequency_response_against_newton_equations(z0_star):
    """Per road displacement, Z0* against the three-mass equations solved by hand."""
    v, c = Vehicle(), z0_star.damping_Ns_per_m
    f = 6.1
    s = 2j * np.pi * f
    ks, km, kt = v.spring_N_per_m, v.stator_rotor_stiffness_N_per_m, v.tyre_stiffness_N_per_m
    M = np.array([[v.sprung_mass_kg * s**2 + c * s + ks, -(c * s + ks), 0],
                  [-(c * s + ks), v.stator_mass_kg * s**2 + c * s + ks + km, -km],
                  [0, -km, v.rotor_tyre_mass_kg * s**2 + km + kt]])
    zs, zus, zur = np.linalg.solve(M, np.array([0, 0, kt], dtype=complex))   # road displacement 1 m
    got = resp.frequency_response(QuarterCar(None), {"c": c}, [f])
    assert abs(got["BA"][0]) == pytest.approx(abs(s**2 * zs), rel=1e-9)
    assert abs(got["SWS"][0]) == pytest.approx(abs(zs - zus), rel=1e-9)
    assert abs(got["DTL"][0]) == pytest.approx(abs(kt * (zur - 1.0)), rel=1e-9)


def test_frequency_responses_analysis(tmp_path, z0_star):
    models = an.build_models(("Z0", "Z0*", "Z7"), {"Z7": Z7_OPT}, POINT, z0_star.damping_Ns_per_m)
    out = an.frequency_responses(models, tmp_path, n_freq=30)
    _jsonable(out)
    assert Path(out["files"]["png"]).stat().st_size > 1000
    assert out["summary"]["Z0"]["DTL"]["relative_to_Z0"]["1.0"] == pytest.approx(1.0)
    assert 7 < out["summary"]["Z0"]["DTL"]["peak_hz"] < 11          # wheel hop


# ---------------------------------------------------------------- equivalent damping ratio
def test_equivalent_damping_ratio_by_hand():
    v, f = Vehicle(), 5.0
    vals = paper.TABLE2_SI["Z7"]            # a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2, b grounded, V_a = 1
    s = 2j * np.pi * f
    yC1, yR, yL1, yC2, yL2 = s * vals["C1"], 1 / vals["R"], 1 / (s * vals["L1"]), s * vals["C2"], 1 / (s * vals["L2"])
    G = np.array([[yC1 + yL1 + yL2, -yL2], [-yL2, yR + yC2 + yL2]])
    vc, vd = np.linalg.solve(G, np.array([yC1, yR]))
    Y = yC1 * (1 - vc) + yR * (1 - vd)
    zeta = abs(v.thrust_N_per_A * v.emf_V_s_per_m * Y) / (2 * math.sqrt(v.spring_N_per_m * v.sprung_mass_kg))
    assert resp.equivalent_damping_ratio(resolve("Z7"), vals, [f], v)[0] == pytest.approx(zeta, rel=1e-12)
    # the printed coefficients of Eq. (13) give the same admittance (form "admittance")
    printed = resp.printed_T_modulus("Z7", vals, [f], v.motor_constant, "admittance")[0]
    assert printed / resp.critical_damping(v) == pytest.approx(zeta, rel=1e-9)
    # a damper: Eq. (18)
    assert resp.damper_damping_ratio(2 * math.sqrt(22000 * 320)) == pytest.approx(1.0)


def test_eq22_check_finds_the_omega4_slips():
    check = resp.printed_eq22_check()
    assert check["eq21_real_imaginary_split_correct"]
    assert not check["eq22_correct"]
    wrong = [(r["power_of_omega"], r["derived"]) for r in check["eq22_numerator"] + check["eq22_denominator"]
             if not r["agrees"]]
    assert [p for p, _ in wrong] == [4, 4]
    assert "2*F*J" in wrong[0][1] and "2*A*E" in wrong[1][1]


def test_equivalent_damping_ratio_analysis(tmp_path, z0_star):
    out = an.equivalent_damping_ratio({"Z7": Z7_OPT}, ("Z1", "Z7"), tmp_path, n_freq=20,
                                      dampers={"Z0": C_PAS, "Z0*": z0_star.damping_Ns_per_m})
    _jsonable(out)
    assert len(out["findings"]) == 4
    # our Z7 acts as a ~1230 N s/m damper: zeta_e ~ 0.23, above the damper Z0*'s 0.215
    assert 0.2 < out["ours_at_hz"]["Z7"]["2.0"] < 0.3
    assert out["paper_values_at_hz"]["Z7"]["2.0"] < 1e-2
    assert Path(out["files"]["png"]).exists()


# --------------------------------------------------------------------------- batched RMS
def test_batch_rms_agrees_with_pointwise_and_marks_unstable():
    model = QuarterCar(resolve("Z7"))
    names = model.parameter_names
    centre = np.array([Z7_OPT[n] for n in names])
    P = centre[:, None] * np.array([[1.0, 0.6, 1.4, 1.0]] * len(names))
    P[names.index("R"), 3] = -1e-3          # a negative resistance is a negative damper: unstable
    out = resp.batch_rms(model, P)
    assert out.n_unstable == 1 and np.all(np.isnan(out.rms[3])) and not out.stable[3]
    for j in range(3):
        ref = evaluate(model, dict(zip(names, P[:, j]))).to_dict()
        assert out.rms[j] == pytest.approx([ref["BA"], ref["SWS"], ref["DTL"]], rel=1e-7)


def test_sensitivity_maps_small(tmp_path):
    out = an.sensitivity_maps(Z7_OPT, "Z7", tmp_path, pairs=(("R", "C1"), ("L1", "L2")), n=5, n_r=7, progress=False)
    _jsonable(out)
    m = out["maps"]["R-C1"]
    assert m["unstable_points"] == 0 and len(m["axis_a"]) == 5
    t = out["throughput"]
    assert t["evaluations"] == 2 * 5 * 5 + 7                  # two 5 x 5 maps and the 7-point R sweep
    assert t["batched_evals_per_s"] == pytest.approx(t["evaluations"] / t["batched_s"], rel=1e-12)
    assert t["speedup"] == pytest.approx(t["batched_evals_per_s"] / t["serial_numpy_evals_per_s"], rel=1e-12)
    assert out["R_sweep"]["trend"]["SWS"].startswith("increasing")   # less damping with larger R
    # one grid point against the pointwise evaluation
    with open(out["files"]["csv"]) as fh:
        rows = [r for r in csv.DictReader(fh) if r["pair"] == "R-C1"]
    r0 = rows[7]
    vals = dict(Z7_OPT, R=float(r0["R"]), C1=float(r0["C1"]))
    assert float(r0["DTL"]) == pytest.approx(evaluate(QuarterCar(resolve("Z7")), vals).DTL, rel=1e-7)
    assert len(out["files"]["png"]) == 3


# --------------------------------------------------------------------------- time domain
def _van_loan(A, B, q, dt):
    """The textbook block-exponential discretisation, as an independent reference."""
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -A, q * B @ B.T, A.T
    E = linalg.expm(M * dt)
    phi = E[n:, n:].T
    return phi, phi @ E[:n, n:]


def test_discretise_stationary_matches_van_loan():
    A, B, _ = QuarterCar(None).state_space(Vehicle(), {"c": 1200.0}, Road().decay_per_s, Road().gain)
    phi, qd, _ = discretise(A, B, 0.48, 2e-3)
    phi2, qd2 = _van_loan(A, B, 0.48, 2e-3)
    assert np.allclose(phi, phi2, rtol=1e-10, atol=1e-13)
    assert np.allclose(qd, qd2, rtol=1e-6, atol=1e-9 * np.abs(qd2).max())


def test_time_domain_agrees_with_h2(tmp_path, z0_star):
    models = an.build_models(("Z0", "Z0*", "Z7"), {"Z7": Z7_OPT}, POINT, z0_star.damping_Ns_per_m)
    out = an.time_domain(models, speeds=(20.0,), out_dir=tmp_path, duration_s=80.0, dt_s=4e-3, seed=5,
                         progress=False)
    _jsonable(out)
    d = out["speeds"]["20.0"]
    assert out["all_agree"], out["max_abs_z"]
    for label, r in d["models"].items():
        for k in ("BA", "SWS", "DTL"):
            assert abs(r["simulated_rms"][k] - r["h2_rms"][k]) <= 3 * r["standard_error"][k]
            assert r["standard_error"][k] < 0.1 * r["h2_rms"][k]
    # one road for all three models (each block's copy of z_r agrees to rounding, ~1e-8 relative)
    sims = simulate_many(list(models.values()), OperatingPoint.at(), 2.0, 4e-3, 1)
    road_m = sims[0].road_m
    assert all(np.max(np.abs(s.road_m - road_m)) <= 1e-7 * np.max(np.abs(road_m)) for s in sims)


# --------------------------------------------------------------------------- speed sweep
def test_speed_sweep_small(tmp_path):
    out = an.speed_sweep({"Z7": Z7_OPT}, speeds=(10.0, 30.0), out_dir=tmp_path, solver=_cheap_solver, progress=False)
    _jsonable(out)
    rows = {(r["speed_m_s"], r["suspension"], r["mode"]): r for r in out["rows"]}
    assert rows[(10.0, "Z0", "fixed")]["J"] == pytest.approx(1.0)
    assert rows[(10.0, "Z7", "fixed")]["paper_rms"] == paper.TABLE4_10MS["Z7"]
    assert rows[(30.0, "Z7", "fixed")]["paper_ratios"]["BA"] == pytest.approx(1.6011 / 1.5866)
    # re-optimising never does worse than keeping the 20 m/s design, where that one is feasible
    for speed in (10.0, 30.0):
        fixed, reopt = rows[(speed, "Z7", "fixed")], rows[(speed, "Z7", "reoptimised")]
        assert reopt["feasible"]
        if fixed["feasible"]:
            assert reopt["J"] <= fixed["J"] + 1e-6
        assert rows[(speed, "Z0*", "reoptimised")]["J"] <= 1.0
    assert Path(out["files"]["csv"]).exists() and Path(out["files"]["png"]).exists()
    assert out["provenance"]["baseline_damping_Ns_per_m"] == C_PAS
    assert out["provenance"]["operating_point"] == POINT.to_dict()


def test_speed_sweep_does_not_solve_again_at_the_speed_its_designs_were_optimised_at(tmp_path, z0_star):
    calls = []

    def solver(problem, x0=None, seed=0):
        calls.append(problem)
        return _cheap_solver(problem, x0, seed)

    out = an.speed_sweep({"Z7": Z7_OPT}, speeds=(20.0,), out_dir=tmp_path, solver=solver, progress=False)
    rows = {(r["suspension"], r["mode"]): r for r in out["rows"]}
    assert calls == []
    assert rows[("Z7", "reoptimised")]["values"] == Z7_OPT
    z7 = evaluate(QuarterCar(resolve("Z7")), Z7_OPT, Road(speed_m_s=20.0), Vehicle())
    assert rows[("Z7", "reoptimised")]["rms"]["DTL"] == pytest.approx(z7.DTL, rel=1e-12)
    assert rows[("Z0*", "reoptimised")]["values"]["c"] == pytest.approx(z0_star.damping_Ns_per_m)


def test_speed_sweep_follows_the_operating_point(tmp_path):
    """A non-default point reaches every row: its baseline damper is Z0's, its speed the reference."""
    point = OperatingPoint.at(speed_m_s=25.0, baseline_damping_Ns_per_m=1000.0, noise_intensity=0.5)
    out = an.speed_sweep({"Z7": Z7_OPT}, speeds=(10.0,), out_dir=tmp_path, reoptimise=False, point=point,
                         progress=False)
    rows = {(r["suspension"], r["mode"]): r for r in out["rows"]}
    z0 = rows[("Z0", "fixed")]
    assert z0["values"] == {"c": 1000.0}
    ref = evaluate(QuarterCar(None), {"c": 1000.0}, Road(speed_m_s=10.0, noise_intensity=0.5), Vehicle())
    assert z0["rms"]["DTL"] == pytest.approx(ref.DTL, rel=1e-12)
    z7 = evaluate(QuarterCar(resolve("Z7")), Z7_OPT, Road(speed_m_s=10.0, noise_intensity=0.5), Vehicle())
    assert rows[("Z7", "fixed")]["J"] == pytest.approx(z7.DTL / ref.DTL, rel=1e-12)
    assert rows[("Z0*", "fixed")]["tuned_at_m_s"] == 25.0 and "tuned_at_m_s" not in z0
    assert out["provenance"]["reference_speed_m_s"] == 25.0
    assert out["provenance"]["operating_point"] == point.to_dict()
