"""The limit fronts (issue 19): a network's admittance in the bound's form, the fronts' checks against
independent computations (the damper's 1-D search, the bound's J, brute-force dominance), resume,
the CLI. One small run (degrees 0..2, a few points, two wide-box networks) serves most tests."""

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from formulations.bound import BoundSpec, bound_problem
from formulations.bound.embed import form_point, network_point
from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.errors import InputError
from formulations.h2.lyapunov import evaluate
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road
from formulations.operating_point import ElementBox, OperatingPoint
from formulations.paper.presets import resolve
from formulations.passivity import Admittance
from formulations.problems.table2 import table2_problem
from studies.bound import run_bound
from studies.cli import main
from studies.limit import run_limit

POINT = OperatingPoint.at()
#: the networks of the small run: the wide box's best of one and two reactive elements (README)
WIDE = [("R + C1", "a-c:R c-b:C1", {"R": 1e-3, "C1": 10.0}),
        ("C1 + (R | L1)", "a-c:C1 c-b:R c-b:L1", {"C1": 1.0, "R": 1e-3, "L1": 1e-3})]
SMALL = dict(max_degree=2, points=5, starts=0, anchor_starts=1, table2_starts=0, scheduler="sync", progress=False,
             network_settings={"n_starts": 0, "anchor_starts": 2})


def atlas(box, nets):
    """An atlas.json of the given networks (the fields :mod:`studies.limit.networks` reads)."""
    return {"operating_point": POINT.replace(box=ElementBox.named(box)).to_dict(),
            "networks": [{"name": n, "netlist": t, "n_L": t.count(":L"), "n_C": t.count(":C"), "J": 0.9,
                          "values": v, "feasible": True} for n, t, v in nets]}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("limit")
    return out, run_limit(out_dir=out, atlas=[atlas("wide", WIDE)], **SMALL)


# ------------------------------------------------------------------ a network's admittance in the form
@pytest.mark.parametrize("net, values, spec, coil", [
    ("a-b:R a-b:C1", {"R": 1e-3, "C1": 0.5}, BoundSpec(1, "improper"), (0.0, 0.0)),
    ("a-c:C1 c-b:R c-b:L1", {"C1": 0.3, "R": 2e-3, "L1": 0.05}, BoundSpec(3, "improper"), (0.0, 0.0)),
    ("a-c:L1 c-d:C1 d-b:R d-b:L2", {"L1": 1e-3, "C1": 0.2, "R": 1e-3, "L2": 0.1}, BoundSpec(3), (0.0, 0.0)),
    ("Z7", {"C1": 0.1, "R": 1e-2, "L1": 0.01, "C2": 0.1, "L2": 0.1}, BoundSpec(4), (0.0, 0.0)),
    ("Z7", {"C1": 0.1, "R": 1e-2, "L1": 0.01, "C2": 0.1, "L2": 0.1}, BoundSpec(4, active=True), (0.0, 0.0)),
    ("a-c:C1 c-b:R c-b:L1", {"C1": 0.3, "R": 2e-3, "L1": 0.05}, BoundSpec(2), (0.1, 0.01)),
])
def test_network_in_the_form_has_its_admittance_and_rms(net, values, spec, coil):
    point = POINT.replace(coil=coil) if any(coil) else POINT
    netlist = resolve(net)
    x = network_point(spec, netlist, values, point)
    p = bound_problem(spec, point)
    # the form's admittance against the network's exact one (nodal analysis in rationals)
    num, den = Admittance.from_netlist(netlist, values).coefficients()
    w = np.logspace(-1, 3, 25)
    y = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    # (relative to the peak gain: a nearly cancelling pole-zero pair is dropped, see HANKEL_TOL)
    assert np.max(np.abs(p.admittance(x).response(w) - y)) < 1e-8 * np.max(np.abs(y))
    # the closed loops of the bound (force port) and of the quarter car (netlist) give the same RMS
    t2 = table2_problem(netlist, point)
    a, b = p.rms(x), t2.rms(np.log10([values[k] for k in t2.names]))
    for k in ("BA", "SWS", "DTL"):
        assert a[k] == pytest.approx(b[k], rel=1e-7)


def test_form_point_refuses_what_the_form_cannot_hold():
    with pytest.raises(InputError, match="not positive real"):
        form_point(BoundSpec(1), Admittance.from_coefficients([1, -1], [1, 2]))     # (s - 1)/(s + 2)
    with pytest.raises(InputError, match="improper branch"):                        # R | C1: b s
        network_point(BoundSpec(2), "a-b:R a-b:C1", {"R": 1e-3, "C1": 0.5})
    with pytest.raises(InputError, match="McMillan degree"):
        network_point(BoundSpec(1), "Z7", {"C1": 0.1, "R": 1e-2, "L1": 0.01, "C2": 0.1, "L2": 0.1})


def test_bound_epsilon_problem_is_the_pareto_problem_at_a_damper():
    """The bound's scalarisation over the force-port loop against the Pareto problem's over the quarter car."""
    from formulations.problems.pareto import pareto_problem

    bp, pp = bound_problem(BoundSpec(0)), pareto_problem(None)
    eps = 1.2 * pp.baseline()["BA"]
    for c in (500.0, 2000.0, 8000.0):
        f1, g1 = bp.epsilon(eps).objective_and_constraints(bp.rms(bp.damper_start(c)))
        f2, g2 = pp.epsilon(eps).objective_and_constraints(pp.rms([math.log10(c)]))
        assert f1 == pytest.approx(f2, rel=1e-9) and np.allclose(g1, g2, rtol=1e-9, atol=1e-12)


# ------------------------------------------------------------------ the checks of a run, recomputed here
def weakly_dominated(q, front, rtol=1e-6):
    return any(p[0] <= q[0] * (1 + rtol) and p[1] <= q[1] * (1 + rtol) for p in front)


@pytest.mark.slow
def test_no_network_point_below_the_limit_of_its_degree(run):
    _, r = run
    assert r.checks["networks_below"]["ok"]
    assert len(r.networks) == 2
    for g in r.networks:
        limit = [(p.ba, p.dtl) for p in r.fronts[g.network.reactive].points]
        assert g.front.points
        for p in g.front.points:
            assert weakly_dominated((p.ba, p.dtl), limit), (g.network.name, p.ba, p.dtl)


@pytest.mark.slow
def test_fronts_are_nested_and_every_point_is_positive_real_and_feasible(run):
    _, r = run
    base = r.baseline_rms
    for lo, hi in zip(r.fronts, r.fronts[1:]):
        upper = [(p.ba, p.dtl) for p in hi.points]
        for p in lo.points:
            assert weakly_dominated((p.ba, p.dtl), upper), (lo.degree, p.ba, p.dtl)
    for f in r.fronts:
        assert len(f.points) >= 2
        for p in f.points:
            assert p.positive_real is True
            rms = bound_problem(p.spec).rms(p.x)              # re-evaluated here by the numpy path
            assert rms["SWS"] <= base["SWS"] * (1 + 1e-12)
            assert rms["DTL"] == pytest.approx(p.dtl, rel=1e-12)
            if p.eps_BA is not None:
                assert rms["BA"] <= p.eps_BA * (1 + 1e-12)
        ba, dtl = [p.ba for p in f.points], [p.dtl for p in f.points]
        assert np.all(np.diff(ba) > 0) and np.all(np.diff(dtl) < 0)


class DamperFront:
    """The least DTL of a damper c (10 .. 1e5 N s/m) with BA <= eps and SWS <= SWS_pas, from the quarter
    car alone: a grid in log c, the feasibility boundaries by Brent and a bounded minimisation."""

    def __init__(self, base):
        self.model, self.road, self.base = QuarterCar(None), Road(speed_m_s=20.0), base
        self.grid = np.linspace(1.0, 5.0, 241)
        self.R = [self.rms(x) for x in self.grid]

    def rms(self, lc):
        return evaluate(self.model, {"c": 10 ** lc}, self.road).to_dict()

    def viol(self, r, eps):
        return max(r["SWS"] / self.base["SWS"] - 1, (r["BA"] - eps) / self.base["BA"])

    def dtl(self, eps):
        v = np.array([self.viol(r, eps) for r in self.R])
        i = int(np.argmin(np.where(v <= 0, [r["DTL"] for r in self.R], np.inf)))
        h = lambda x: self.viol(self.rms(x), eps)  # noqa: E731
        cands = [self.grid[i]] + [brentq(h, self.grid[i], self.grid[j], xtol=1e-14)
                                  for j in (i - 1, i + 1) if 0 <= j < len(self.grid) and v[j] > 0]
        lo, hi = self.grid[max(i - 1, 0)], self.grid[min(i + 1, len(self.grid) - 1)]
        cands.append(minimize_scalar(lambda x: self.rms(x)["DTL"] + 1e6 * max(h(x), 0), bounds=(lo, hi),
                                     method="bounded", options={"xatol": 1e-12}).x)
        return min(r["DTL"] for x in cands if self.viol(r := self.rms(x), eps) <= 1e-12)


@pytest.mark.slow
def test_degree_zero_front_is_the_dampers_front(run):
    _, r = run
    base = evaluate(QuarterCar(None), {"c": DEFAULT_BASELINE_DAMPING_NS_PER_M}, Road(speed_m_s=20.0)).to_dict()
    pts = [p for p in r.fronts[0].points if p.eps_BA is not None]
    assert pts
    damper = DamperFront(base)
    for p in pts:
        assert p.dtl == pytest.approx(damper.dtl(p.eps_BA), rel=1e-6)


@pytest.mark.slow
def test_table2_point_reproduces_the_bound(run):
    _, r = run
    b = run_bound(max_degree=2, starts=2, active=False, scheduler="sync", out_dir=None)
    for f in r.fronts:
        assert f.table2 is not None
        assert f.table2.ratios["DTL"] == pytest.approx(b.degrees[f.degree].J, rel=1e-5)


@pytest.mark.slow
def test_resume_json_and_files(run):
    out, r = run
    again = run_limit(out_dir=out, atlas=[atlas("wide", WIDE)], **SMALL)
    assert again.n_solved == 0 and again.n_resumed == r.n_solved + r.n_resumed
    assert [f.pairs for f in again.fronts] == [f.pairs for f in r.fronts]
    s = json.loads((out / "limit.json").read_text())
    assert {"limit", "networks", "checks", "grid"} <= set(s)
    summ = again.summary()
    assert set(summ) == {"operating_point", "limit", "networks"}
    p = summ["limit"][1]["points"][0]
    assert set(p) == {"BA", "SWS", "DTL", "BA_ratio", "DTL_ratio", "admittance"} and set(p["admittance"]) == {"num", "den"}
    assert set(summ["networks"][0]) >= {"name", "netlist", "degree", "max_gap", "mean_gap", "points"}
    for name in ("limit_fronts.png", "limit_gaps.png", "limit.csv", "limit.md"):
        assert (out / name).stat().st_size > 0


# ------------------------------------------------------------------ the CLI
def test_cli_limit_json(tmp_path, capsys):
    bound = tmp_path / "bound.json"
    bound.write_text(json.dumps(run_bound(max_degree=0, starts=1, active=False, scheduler="sync",
                                          out_dir=None).to_dict()))
    rc = main(["pareto", "--limit", "--max-degree", "0", "--points", "3", "--starts", "0", "--anchor-starts", "1",
               "--bound", str(bound), "--scheduler", "sync", "--no-progress", "--out", str(tmp_path), "--json"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert [f["degree"] for f in d["limit"]] == [0] and d["networks"] == []
    assert d["checks"]["damper"]["ok"] and (tmp_path / "limit.jsonl").exists()
    # the Table 2 point started from the bound's optimum: its J, never above it
    assert d["checks"]["bound"]["ok"] and -1e-6 <= d["checks"]["bound"]["rel_diff"]["0"] <= 1e-12


@pytest.mark.parametrize("argv, message", [
    (["pareto", "--network", "Z7", "--active"], "--active needs --limit"),
    (["pareto", "--limit", "--max-degree", "-1"], "must be from 0 to 6"),
    (["pareto", "--limit", "--atlas", "/nonexistent.json"], "No such file"),
])
def test_cli_bad_input_one_line_exit_2(argv, message, capsys, tmp_path):
    try:
        code = main(argv + ["--no-progress", "--scheduler", "sync", "--out", str(tmp_path)])
    except SystemExit as exc:  # argparse's own validation
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hmdv pareto: error:") and "\n" not in err and message in err


# ------------------------------------------------------------------ Dask
@pytest.mark.dask
@pytest.mark.slow
def test_local_cluster_run_passes_the_checks(tmp_path, run):
    """Solves, network protection and verdicts as Dask tasks: the same Table 2 points as the in-process
    run, the damper's front, no network below the limit."""
    _, ref = run
    r = run_limit(max_degree=1, points=3, starts=0, anchor_starts=1, progress=False, scheduler=None,
                  atlas=[atlas("wide", WIDE[:1])], network_settings={"n_starts": 1, "anchor_starts": 0},
                  out_dir=tmp_path)
    assert r.scheduler.startswith("LocalCluster") and r.n_solved > 0
    assert all(v["ok"] for v in r.checks.values() if isinstance(v, dict) and "ok" in v)
    for f in r.fronts:
        assert f.table2.ratios["DTL"] == pytest.approx(ref.fronts[f.degree].table2.ratios["DTL"], rel=1e-7)
    assert r.networks[0].front.points and not r.networks[0].below


# ------------------------------------------------------------------ the report section
def _section(end_gaps, below_ok=True):
    net = {"name": "C1 + (R | L1)", "box": "wide", "degree": 2, "mean_gap": 0.01, "max_gap": 0.05, "reach": 0.25,
           "reach_BA_range": [1.2, 1.3], "end": max(end_gaps, key=end_gaps.get), "end_gaps": end_gaps,
           "max_dtl_gap": 0.002, "hypervolume": 0.11}
    front = lambda n, hv: {"degree": n, "points": [{}] * 3, "hypervolume": hv, "table2": {"DTL_ratio": 0.9 - n / 20}}  # noqa: E731
    return {"operating_point": {"speed_m_s": 20.0}, "limit": [front(0, 0.09), front(1, 0.10), front(2, 0.12)],
            "active": [], "networks": [net], "n_solved": 10, "n_resumed": 0, "wall_s": 1.0,
            "checks": {"rtol": 1e-6, "networks_below": {"ok": below_ok}, "nested": {"ok": True},
                       "damper": {"ok": True, "max_rel_diff": 1e-9, "points": 3}, "positive_real": {"ok": True}}}


def test_report_section_follows_the_data():
    from studies.report import render

    comfort = render({"limit": _section({"comfort": 0.04, "middle": 0.01, "tyre load": 0.002})}, full=False)
    tyre = render({"limit": _section({"comfort": 0.001, "tyre load": 0.03}, below_ok=False)}, full=False)
    assert "matters most at the comfort end (low BA)" in comfort and "4.00% at the comfort end" in comfort
    assert "matters most at the tyre-load end (low DTL)" in tyre and "3.00% at the tyre-load end" in tyre
    assert "of its degree (holds)" in comfort and "of its degree (FAILS)" in tyre
    assert "`C1 + (R | L1)` reaches the limit (within 0.1%) at 25% of its points, BA 1.200 to 1.300" in comfort
    assert "hypervolume 0.12000 against 0.09000 for degree 0" in comfort
