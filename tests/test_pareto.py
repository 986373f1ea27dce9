"""Pareto fronts of comfort vs tyre load: non-dominance, feasibility re-checked through the model,
the exact conventional front, hypervolume, the CLI. Small fronts only (whole file well under 90 s)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formulations.h2.lyapunov import evaluate
from formulations.paper.presets import resolve
from formulations.problems.pareto import nondominated, pareto_problem
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.problems.table2 import LOWER_SI, UPPER_SI
from studies import pareto as P

ROOT = Path(__file__).resolve().parents[1]
SMALL = dict(points=7, n_starts=1, anchor_starts=3, budget=200)


# ------------------------------------------------------------------ helpers
def assert_nondominated(points):
    """No point weakly dominates another (brute force over all pairs)."""
    F = [(p["rms"]["BA"], p["rms"]["DTL"]) for p in points]
    for i, a in enumerate(F):
        for j, b in enumerate(F):
            if i != j:
                assert not (a[0] <= b[0] and a[1] <= b[1]), f"point {i} {a} dominates point {j} {b}"


def baseline_rms(speed=20.0):
    from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M

    return evaluate(QuarterCar(None), {"c": DEFAULT_BASELINE_DAMPING_NS_PER_M}, Road(speed_m_s=speed)).as_dict()


def assert_feasible_in_model(points, netlist, speed=20.0):
    """Re-evaluate every point straight through formulations.h2.lyapunov (not through the pareto code)."""
    base = baseline_rms(speed)
    model = QuarterCar(None if netlist is None else resolve(netlist))
    for p in points:
        assert p["feasible"]
        for name, v in p["values"].items():
            if netlist is not None:
                assert LOWER_SI * (1 - 1e-12) <= v <= UPPER_SI[name[0]] * (1 + 1e-12), (name, v)
        r = evaluate(model, p["values"], Road(speed_m_s=speed)).as_dict()   # raises NotStable if unstable
        assert r["SWS"] <= base["SWS"], (r["SWS"], base["SWS"])
        for k in ("BA", "SWS", "DTL"):
            assert math.isclose(r[k], p["rms"][k], rel_tol=1e-9)


@pytest.fixture(scope="module")
def conventional():
    pp = pareto_problem(None)
    curve = P.PassiveCurve(pp)
    return pp, curve, P.passive_front(pp, 12, curve=curve)


@pytest.fixture(scope="module")
def z7(conventional):
    _, curve, conv = conventional
    front = P.network_front(pareto_problem("Z7"), client=None, hints=P._preset_hints(pareto_problem("Z7"), "Z7"),
                            **SMALL)
    front["dominance"] = P.dominance(front, curve, conv)
    return front


# ------------------------------------------------------------------ hypervolume, non-dominance
def test_hypervolume_hand_computed():
    # staircase of (1,3), (2,2), (3,1) under (4,4): 3*1 + 2*1 + 1*1 = 6
    assert P.hypervolume([[1, 3], [2, 2], [3, 1]], reference=(4, 4)) == pytest.approx(6.0)
    # dominated, duplicate and outside-the-box points add nothing
    assert P.hypervolume([[1, 3], [2, 2], [3, 1], [2.5, 2.5], [2, 2], [5, 0.5], [0.5, 4]],
                         reference=(4, 4)) == pytest.approx(6.0)
    # one point: a rectangle
    assert P.hypervolume([[1.0, 0.9]], reference=P.REFERENCE_POINT) == pytest.approx(0.3 * 0.2)
    assert P.hypervolume(np.zeros((0, 2))) == 0.0


def test_nondominated_mask():
    pts = [[1, 3], [2, 2], [2, 3], [3, 1], [1, 3], [0.5, 5], [np.inf, 0]]
    assert nondominated(pts).tolist() == [True, True, False, True, False, True, False]


def test_eps_grid_ends_and_snap():
    ba = np.linspace(1.0, 2.0, 11)
    dtl = 1.0 / ba
    g = P.eps_grid(ba, dtl, 9, snap_to=1.333)
    assert g[0] == 1.0 and g[-1] == 2.0 and len(g) == 9 and 1.333 in g and np.all(np.diff(g) > 0)
    # equal arc length in normalised objectives: denser where the front is steep (low BA)
    assert np.diff(P.eps_grid(ba, (ba - 2.0) ** 2, 9))[0] < np.diff(P.eps_grid(ba, (ba - 2.0) ** 2, 9))[-1]


# ------------------------------------------------------------------ the conventional front
def test_conventional_front_monotone_exact_and_feasible(conventional):
    pp, curve, conv = conventional
    pts = conv["points"]
    assert len(pts) == 12 and conv["monotone"] and P.is_monotone(pts)
    ba = [p["rms"]["BA"] for p in pts]
    dtl = [p["rms"]["DTL"] for p in pts]
    assert all(np.diff(ba) > 0) and all(np.diff(dtl) < 0)
    assert_nondominated(pts)
    assert_feasible_in_model(pts, None)
    # exact: no damper of a much finer sweep does better at the same BA limit (beyond rounding)
    base = pp.baseline()
    cs = np.logspace(2, 4, 1500)
    R = [evaluate(QuarterCar(None), {"c": c}, Road()).as_dict() for c in cs]
    R = [r for r in R if r["SWS"] <= base["SWS"]]
    for p in pts:
        best = min((r["DTL"] for r in R if r["BA"] <= p["eps_BA"]), default=np.inf)
        assert p["rms"]["DTL"] <= best * (1 + 1e-9)
        assert p["rms"]["BA"] <= p["eps_BA"] * (1 + 1e-12)
    # the least-BA end and the least-DTL end are the fine sweep's minima
    assert ba[0] <= min(r["BA"] for r in R) * (1 + 1e-9)
    assert dtl[-1] <= min(r["DTL"] for r in R) * (1 + 1e-9)
    # the baseline damper c_pas is on the SWS boundary, and the paper's problem point is marked
    assert conv["paper_point"]["paper_problem"] and conv["paper_point"]["eps_BA"] == pytest.approx(base["BA"])
    for p in pts:
        for k in ("network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m", "solver",
                  "seed"):
            assert k in p


# ------------------------------------------------------------------ a network front
def test_network_front_nondominated_and_feasible(z7):
    pts = z7["points"]
    assert len(pts) >= 5
    assert_nondominated(pts)
    assert_feasible_in_model(pts, "Z7")
    for p in pts:
        assert p["status"] and p["solver"] == "ipopt" and p["network"] == "Z7" and p["netlist"]
        assert p["rms"]["BA"] <= p["eps_BA"] * (1 + 1e-9)
    # DTL non-increasing along BA (a front), and the points span the anchors
    assert P.is_monotone(pts)
    assert pts[0]["rms"]["BA"] == pytest.approx(z7["anchors"]["BA"]["rms"]["BA"], rel=1e-6)
    assert pts[-1]["rms"]["DTL"] == pytest.approx(z7["anchors"]["DTL"]["rms"]["DTL"], rel=1e-6)
    assert z7["hypervolume"] == pytest.approx(P.hypervolume(P.front_ratios(pts)))
    ev = z7["evaluations"]
    assert ev["total"] == ev["n_evals"] + ev["n_grad_evals"] + ev["n_hess_evals"] > 0


def test_network_front_paper_point_and_dominance(z7, conventional):
    pp0, curve, conv = conventional
    base = pp0.baseline()
    q = z7["paper_point"]
    assert q is not None and q["eps_BA"] == pytest.approx(base["BA"]) and q["meets_table2_problem"]
    assert sum(p["paper_problem"] for p in z7["points"]) == 1
    # the network beats the best damper at the paper's comfort limit
    d = z7["dominance"]
    assert d["at_BA_pas"]["reduction_N"] > 0
    assert d["ba_range"] is not None and d["ba_range"][0] < base["BA"] < d["ba_range"][1]
    for p in z7["points"]:
        if p["dtl_reduction_N"] is not None:
            assert p["dtl_reduction_N"] == pytest.approx(curve.dtl_at(p["rms"]["BA"]) - p["rms"]["DTL"])
    # and it has a larger hypervolume than the conventional front
    assert z7["hypervolume"] > conv["hypervolume"]


def test_network_without_feasible_point_gives_empty_front():
    front = P.network_front(pareto_problem("Z1"), client=None, **{**SMALL, "anchor_starts": 2})
    assert front["points"] == [] and front["hypervolume"] == 0.0
    assert "no feasible point" in front["infeasible"] and front["least_SWS_ratio"] > 1
    assert "structurally" in front["infeasible"]


def test_nsga2_peer_feasible_nondominated():
    g = P.nsga2_front(pareto_problem("Z7"), n_evals=200, pop_size=10, seed=1)
    assert g["evaluations"]["n_evals"] >= 200 and g["method"] == "nsga2"
    assert_nondominated(g["points"])
    if g["points"]:
        assert_feasible_in_model(g["points"], "Z7")


def test_protection_on_dask_local_cluster():
    """The protection solves pickle to Dask workers and come back."""
    with P.dask_client(None, n_workers=1) as client:
        front = P.network_front(pareto_problem("Z9"), client=client, points=3, n_starts=1, anchor_starts=2,
                                budget=150)
    assert front["settings"]["dask"] and any(p["origin"] in ("sweep", "protection", "repair")
                                             for p in front["points"])
    assert_nondominated(front["points"])
    assert_feasible_in_model(front["points"], "Z9")


# ------------------------------------------------------------------ library entry point and CLI
def test_all_fronts_library_function(tmp_path):
    out = P.all_fronts(tmp_path / "pareto", points=4, n_starts=0, scheduler="sync", progress=False,
                       networks=("Z7", "Z1"))
    assert set(out["hypervolume"]) == {"Z0", "Z7", "Z1"} and out["hypervolume"]["Z1"] == 0.0
    assert (tmp_path / out["figures"]["Pareto fronts, all networks"]).exists()
    assert "| Z7 |" in out["markdown"] and "Z1: no feasible point" in out["markdown"]
    json.dumps(out)  # JSON-able for the study checkpoint
    rows = (tmp_path / "pareto" / "pareto_all.csv").read_text().splitlines()
    head = rows[0].split(",")
    for k in ("network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m", "solver", "seed",
              "BA_m_s2", "SWS_m", "DTL_N", "feasible", "status"):
        assert k in head
    assert len(rows) - 1 == sum(r["points"] for r in out["summary"])


def test_cli_json_and_files(tmp_path, capsys):
    from studies.cli import main

    rc = main(["pareto", "--network", "Z7", "--points", "5", "--starts", "0", "--scheduler", "sync",
               "--no-progress", "--json", "--out", str(tmp_path)])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["network"] == "Z7" and d["hypervolume"] > 0 and d["points"]
    for p in d["points"]:
        assert set(p["rms"]) == {"BA", "SWS", "DTL"} and p["feasible"] is True and set(p["values"]) == {
            "C1", "C2", "L1", "L2", "R"}
    assert_nondominated(d["points"])
    assert (tmp_path / "pareto_Z7.png").stat().st_size > 10_000
    assert (tmp_path / "pareto_Z7.csv").exists()


def test_cli_passive(tmp_path, capsys):
    from studies.cli import main

    assert main(["pareto", "--passive", "--points", "6", "--no-progress", "--json", "--out", str(tmp_path)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["network"] == "Z0" and len(d["points"]) == 6 and set(d["points"][0]["values"]) == {"c"}


@pytest.mark.parametrize("argv, message", [
    (["--network", "Z7", "--points", "1"], "--points must be >= 2"),
    (["--network", "Z7", "--points", "many"], "--points must be an integer"),
    (["--network", "Z42"], "unknown preset"),
    (["--netlist", "a-b:Q1"], ""),
    (["--all", "--peer"], "--peer needs"),
])
def test_cli_bad_input_one_line_exit_2(argv, message, capsys, tmp_path):
    from studies.cli import main

    assert main(["pareto", *argv, "--no-progress", "--scheduler", "sync", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hmdv pareto: error:") and "\n" not in err and message in err


def test_formulations_do_not_import_solvers_or_studies():
    code = ("import sys, formulations.problems.pareto; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('solvers', 'studies')]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)
