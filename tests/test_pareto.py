"""Pareto fronts of comfort vs tyre load: non-dominance, feasibility re-checked through the model,
the exact conventional front, hypervolume, the CLI. Small fronts only (whole file well under 90 s)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.h2.lyapunov import evaluate
from formulations.paper.presets import resolve
from formulations.problems.pareto import nondominated, pareto_problem
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.operating_point import ElementBox
from studies import pareto as P
from studies import report
from studies.cli import main
from studies.options import dumps

ROOT = Path(__file__).resolve().parents[1]
SMALL = dict(points=7, n_starts=1, anchor_starts=3, budget=200)


# ------------------------------------------------------------------ helpers
def assert_nondominated(points):
    """No point weakly dominates another (brute force over all pairs)."""
    F = [(p["rms"]["BA"], p["rms"]["DTL"]) if isinstance(p, dict) else (p.ba, p.dtl) for p in points]
    for i, a in enumerate(F):
        for j, b in enumerate(F):
            if i != j:
                assert not (a[0] <= b[0] and a[1] <= b[1]), f"point {i} {a} dominates point {j} {b}"


def baseline_rms(speed=20.0):
    return evaluate(QuarterCar(None), {"c": DEFAULT_BASELINE_DAMPING_NS_PER_M}, Road(speed_m_s=speed)).to_dict()


def assert_feasible_in_model(points, netlist, speed=20.0):
    """Re-evaluate every point straight through formulations.h2.lyapunov (not through the pareto code)."""
    base = baseline_rms(speed)
    model = QuarterCar(None if netlist is None else resolve(netlist))
    for p in points:
        p = p if isinstance(p, dict) else p.to_dict()
        assert p["feasible"]
        for name, v in p["values"].items():
            if netlist is not None:
                lo, hi = ElementBox.named("paper").bounds(name)
                assert lo * (1 - 1e-12) <= v <= hi * (1 + 1e-12), (name, v)
        r = evaluate(model, p["values"], Road(speed_m_s=speed)).to_dict()   # raises NotStable if unstable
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
    front = P.network_front(pareto_problem("Z7"), client=None, hints=P.preset_hints(pareto_problem("Z7"), "Z7"),
                            **SMALL)
    return front.with_dominance(P.dominance(front, curve, conv))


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
    pts = conv.points
    assert len(pts) == 12 and conv.monotone and P.is_monotone(pts)
    ba = [p.ba for p in pts]
    dtl = [p.dtl for p in pts]
    assert all(np.diff(ba) > 0) and all(np.diff(dtl) < 0)
    assert_nondominated(pts)
    assert_feasible_in_model(pts, None)
    # exact: no damper of a much finer sweep does better at the same BA limit (beyond rounding)
    base = pp.baseline()
    cs = np.logspace(2, 4, 1500)
    R = [evaluate(QuarterCar(None), {"c": c}, Road()).to_dict() for c in cs]
    R = [r for r in R if r["SWS"] <= base["SWS"]]
    for p in pts:
        best = min((r["DTL"] for r in R if r["BA"] <= p.eps_BA), default=np.inf)
        assert p.dtl <= best * (1 + 1e-9)
        assert p.ba <= p.eps_BA * (1 + 1e-12)
    # the least-BA end and the least-DTL end are the fine sweep's minima
    assert ba[0] <= min(r["BA"] for r in R) * (1 + 1e-9)
    assert dtl[-1] <= min(r["DTL"] for r in R) * (1 + 1e-9)
    # the baseline damper c_pas is on the SWS boundary, and the paper's problem point is marked
    assert conv.paper_point.paper_problem and conv.paper_point.eps_BA == pytest.approx(base["BA"])
    for p in pts:
        for k in ("network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m", "solver",
                  "seed"):
            assert k in p.to_dict()


# ------------------------------------------------------------------ a network front
def test_network_front_nondominated_and_feasible(z7):
    pts = z7.points
    assert len(pts) >= 5
    assert_nondominated(pts)
    assert_feasible_in_model(pts, "Z7")
    for p in pts:
        assert p.status and p.solver == "ipopt" and p.provenance["network"] == "Z7" and p.provenance["netlist"]
        assert p.ba <= p.eps_BA * (1 + 1e-9)
    # DTL non-increasing along BA (a front), and the points span the anchors
    assert P.is_monotone(pts)
    assert pts[0].ba == pytest.approx(z7.anchors["BA"].ba, rel=1e-6)
    assert pts[-1].dtl == pytest.approx(z7.anchors["DTL"].dtl, rel=1e-6)
    assert z7.hypervolume == pytest.approx(P.hypervolume(P.front_ratios(pts)))
    ev = z7.evaluations.to_dict()
    assert ev["total"] == ev["n_evals"] + ev["n_grad_evals"] + ev["n_hess_evals"] > 0


def test_network_front_paper_point_and_dominance(z7, conventional):
    pp0, curve, conv = conventional
    base = pp0.baseline()
    q = z7.paper_point
    assert q is not None and q.eps_BA == pytest.approx(base["BA"]) and q.meets_table2_problem
    assert sum(p.paper_problem for p in z7.points) == 1
    # the network beats the best damper at the paper's comfort limit
    d = z7.dominance
    assert d.at_BA_pas.reduction_N > 0
    assert d.ba_range is not None and d.ba_range[0] < base["BA"] < d.ba_range[1]
    for p in z7.points:
        if p.dtl_reduction_N is not None:
            assert p.dtl_reduction_N == pytest.approx(curve.dtl_at(p.ba) - p.dtl)
    # and it has a larger hypervolume than the conventional front
    assert z7.hypervolume > conv.hypervolume


def test_network_without_feasible_point_gives_empty_front():
    front = P.network_front(pareto_problem("Z1"), client=None, **{**SMALL, "anchor_starts": 2})
    assert front.points == () and front.hypervolume == 0.0
    assert "no feasible point" in front.infeasible and front.least_SWS_ratio > 1
    assert "structurally" in front.infeasible


def test_nsga2_peer_feasible_nondominated():
    g = P.nsga2_front(pareto_problem("Z7"), n_evals=200, pop_size=10, seed=1)
    assert g.evaluations.n_evals >= 200 and g.method == "nsga2"
    assert_nondominated(g.points)
    if g.points:
        assert_feasible_in_model(g.points, "Z7")


@pytest.mark.dask
def test_protection_on_dask_local_cluster():
    """The protection solves pickle to Dask workers and come back."""
    from studies.cluster import _LOCAL_ADDRESSES, LOCAL_TCP_TIMEOUT

    with P.dask_client(None, n_workers=1) as client:
        # its address is known as local: a client connecting by address takes the long timeout too
        assert client.scheduler.address in _LOCAL_ADDRESSES
        # the local cluster's long TCP timeout reached the worker process (a starved loop must not cut it)
        assert set(client.run(lambda: __import__("dask").config.get("distributed.comm.timeouts.tcp")).values()) \
            == {LOCAL_TCP_TIMEOUT}
        front = P.network_front(pareto_problem("Z9"), client=client, points=3, n_starts=1, anchor_starts=2,
                                budget=150)
    assert front.settings["dask"] and any(p.origin in ("sweep", "protection", "repair") for p in front.points)
    assert_nondominated(front.points)
    assert_feasible_in_model(front.points, "Z9")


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
    assert main(["pareto", "--passive", "--points", "6", "--no-progress", "--json", "--out", str(tmp_path)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["network"] == "Z0" and len(d["points"]) == 6 and set(d["points"][0]["values"]) == {"c"}


@pytest.mark.parametrize("argv, message", [
    (["--network", "Z7", "--points", "1"], "argument --points: must be from 2 to 1000"),
    (["--network", "Z7", "--points", "many"], "argument --points: not an integer"),
    (["--network", "Z42"], "unknown preset"),
    (["--netlist", "a-b:Q1"], ""),
    (["--all", "--peer"], "--peer needs"),
])
def test_cli_bad_input_one_line_exit_2(argv, message, capsys, tmp_path):
    try:
        code = main(["pareto", *argv, "--no-progress", "--scheduler", "sync", "--out", str(tmp_path)])
    except SystemExit as exc:  # argparse's own validation
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hmdv pareto: error:") and "\n" not in err and message in err


def test_formulations_do_not_import_solvers_or_studies():
    code = ("import sys, formulations.problems.pareto; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('solvers', 'studies')]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)


# ------------------------------------------------------------------ typed results and the report
def test_front_to_dict_has_the_keys_of_the_json(z7, conventional):
    provenance = {"network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m",
                  "motor_constant", "coil_resistance_ohm", "coil_inductance_H", "operating_point"}
    common = provenance | {"label", "method", "names", "baseline_rms", "points", "n_dominated", "n_infeasible",
                           "paper_point", "evaluations", "wall_s", "hypervolume", "reference_point", "settings"}
    assert set(z7.to_dict()) == common | {"anchors", "eps_grid", "dominance"}
    assert set(conventional[2].to_dict()) == common | {"eps_grid", "baseline_point", "monotone"}
    point_keys = provenance | {"solver", "seed", "origin", "eps_BA", "x", "values", "rms", "ratios", "feasible",
                               "status", "paper_problem"}
    assert set(conventional[2].points[0].to_dict()) == point_keys
    assert set(z7.points[0].to_dict()) == point_keys | {"dominates_conventional", "dtl_reduction_N",
                                                        "dtl_reduction_pct"}
    assert set(z7.dominance.to_dict()) == {"conventional_BA_range", "ba_range", "n_dominating", "contiguous",
                                           "max_dtl_reduction_N", "max_dtl_reduction_pct", "at_BA",
                                           "reaches_below_conventional_BA", "at_BA_pas"}
    assert set(z7.evaluations.to_dict()) == {"solves", "n_evals", "n_grad_evals", "n_hess_evals", "total"}
    run = P.FrontSet({"Z0": conventional[2], "Z7": z7}, z7.operating_point, 1.0, 0.0, (1.3, 1.1))
    assert set(json.loads(dumps(run))) == {"fronts", "wall_s", "cluster_startup_s", "reference_point", "speed_m_s",
                                           "operating_point"}


def _calibration(dtl_model):
    """A fake calibration result: the paper's Z0 rows with the model's DTL at ``dtl_model`` (per speed)."""
    rows = []
    for speed, dtl in zip((10.0, 20.0, 30.0), dtl_model):
        paper = {"BA": 1.0, "SWS": 0.01, "DTL": 1000.0}
        rows.append({"speed_m_s": speed, "paper": paper, "model": {"BA": 1.0, "SWS": 0.01, "DTL": dtl}})
    return {"damping_Ns_per_m": 860.6, "noise_intensity": 0.4764, "rows": rows}


def test_report_numbers_follow_the_data():
    a = report.render({"calibration": _calibration([990.0, 980.0, 970.0])}, full=False)
    b = report.render({"calibration": _calibration([1020.0, 1010.0, 1005.0])}, full=False)
    # worst residual: 3.0% below in a, 2.0% above in b; the side of the paper the model's DTL is on follows
    assert "reproduces to 3.0%" in a and "is below the paper's at every speed (-3.0% to -1.0%)" in a
    assert "reproduces to 2.0%" in b and "is above the paper's at every speed (+0.5% to +2.0%)" in b


def _time_domain(z, agree):
    return {"all_agree": agree, "max_abs_z": z, "provenance": {"agreement_rule": "|simulated - H2| <= 3 se"},
            "speeds": {}}


def test_report_verdicts_follow_the_data():
    ok = report.render({"analyses": {"time_domain": _time_domain(1.25, True)}}, full=False)
    bad = report.render({"analyses": {"time_domain": _time_domain(4.5, False)}}, full=False)
    assert "simulated RMS agrees with the H2 value" in ok and "largest |z| = 1.25" in ok
    assert "simulated RMS does not agree with the H2 value" in bad and "largest |z| = 4.50" in bad
    # no fixed claim survives in the conclusions
    for text in (ok, bad):
        assert "within about 1.5 points" not in text and "near 0.23" not in text


def _speed_rows(ba_30):
    """Fake speed-sweep rows: Z7 tuned at 20 m/s, evaluated at 10 and 30 m/s, beside the paper's ratios."""
    paper = {"BA": 0.98, "SWS": 0.82, "DTL": 0.90}
    return {"rows": [
        {"speed_m_s": 10.0, "suspension": "Z7", "mode": "fixed", "tuned_at_m_s": 20.0,
         "ratios": {"BA": 0.99, "SWS": 0.80, "DTL": 0.91}, "paper_ratios": paper},
        {"speed_m_s": 30.0, "suspension": "Z7", "mode": "fixed", "tuned_at_m_s": 20.0,
         "ratios": {"BA": ba_30, "SWS": 0.81, "DTL": 0.90}, "paper_ratios": paper}]}


def test_report_speed_sweep_sentence_follows_the_data():
    worse = report.render({"analyses": {"speed_sweep": _speed_rows(1.01)}}, full=False)
    better = report.render({"analyses": {"speed_sweep": _speed_rows(0.95)}}, full=False)
    # 1.01 against the paper's 0.98: 3.0 points, and BA lost at 30 m/s; 0.95: 3.0 points the other way, BA kept
    assert "keeps its gains over Z0 in SWS, DTL; it is worse than Z0 in BA at 30 m/s" in worse
    assert "keeps its gains over Z0 in BA, SWS, DTL" in better and "worse than Z0" not in better
    assert "largest difference is 3.0 points (BA at 30 m/s)" in worse
    assert "largest difference is 3.0 points (BA at 30 m/s)" in better
