"""The nested explorer: sub-networks' optima as warm starts, the early drop of hopeless starts, and the
independence of the optimum from the seed."""
from __future__ import annotations

import math

import numpy as np
import pytest

from formulations.atlas import enumerate_networks
from formulations.atlas.nesting import canonical_elements, sub_networks
from formulations.operating_point import OperatingPoint
from formulations.problems.table2 import table2_problem
from studies.atlas import run_atlas
from studies.atlas import solve as atlas_solve
from studies.atlas.warm import warm_starts
from solvers import FunctionProblem
from solvers import scipy_slsqp

POINT = OperatingPoint.at()
NETS = {n.name: n for n in enumerate_networks(3)}


def test_canonical_elements_follow_the_elements_through_a_relabelling():
    # the same bridge-free network written with other names and node order
    name, mapping = canonical_elements("a-x:C9 x-b:R4 a-y:L2 y-b:C3")
    assert name == "(R + C1) | (L1 + C2)"
    assert mapping == {"R": "R4", "C1": "C9", "L1": "L2", "C2": "C3"}


def test_every_sub_network_is_the_network_with_one_element_at_a_limit():
    subs = {(s.element, s.limit): s for s in sub_networks(NETS["R | (L1 + C1)"].netlist)}
    assert subs[("L1", "short")].name == "R | C1"
    assert subs[("C1", "open")].name == "R"
    assert subs[("C1", "open")].idle == ("L1",)      # in series with the open capacitor: no current
    assert ("R", "short") not in subs                 # the terminals joined: no network


def _J(netlist, values):
    t = table2_problem(netlist, POINT)
    rms = t.rms([math.log10(values[n]) for n in t.names])
    return t.objective_and_constraints(rms)[0]


def test_a_warm_start_reproduces_the_sub_networks_optimum():
    small = atlas_solve.solve_network(NETS["R | C1"], POINT, starts=2)
    assert small.feasible
    big = NETS["R | (L1 + C1)"]
    names = table2_problem(big.netlist, POINT).names
    (label, x), = [s for s in warm_starts(big, POINT, {"R | C1": small.values}.get, names)]
    assert label == "warm:L1=short"
    # L1 at 1e-9 H in series with C1 is a short to the loop's frequencies (to a few parts in 1e9)
    assert _J(big.netlist, dict(zip(names, 10.0 ** x))) == pytest.approx(small.J, rel=1e-7)
    res = atlas_solve.solve_network(big, POINT, starts=0, explorer="nested", warm={"R | C1": small.values})
    assert res.n_warm == 1 and res.feasible and res.J <= small.J * (1 + 1e-6)


def test_a_warm_start_tipped_outside_by_a_near_short_is_repaired_not_lost():
    # R | C1's optimum (the shipped Atlas II values) sits on an active constraint; R2 = 1e-9 ohm beside C2
    # tips it outside by about 1e-8, and IPOPT's polish from there leaves the basin (0.896 without the repair)
    big = next(n for n in enumerate_networks(5, 3, 4) if n.name == "R1 | (C1 + (R2 | C2))")
    warm = {"R | C1": {"R": 0.0007973739077369014, "C1": 0.8}}
    res = atlas_solve.solve_network(big, POINT, starts=0, explorer="nested", warm=warm, check_passivity=False)
    assert res.feasible and res.best_start.endswith("+repair")
    assert res.J <= 0.8788474875970824 * (1 + 1e-6)     # R | C1's shipped optimum


def test_the_drop_rule_keeps_a_start_that_still_descends_and_drops_one_that_stalls():
    best = [1.0]
    stalled, descending = atlas_solve._dropper(best, 100), atlas_solve._dropper(best, 100)
    g = np.zeros(3)
    assert not any(stalled(1.2, g, k) for k in range(1, atlas_solve.DROP_AFTER))
    assert stalled(1.2, g, atlas_solve.DROP_AFTER)
    # 0.05 an iteration over the 90 left closes a gap of 0.7
    assert not any(descending(2.0 - 0.05 * k, g, k) for k in range(1, atlas_solve.DROP_AFTER + 1))
    infeasible = atlas_solve._dropper(best, 100)
    assert not any(infeasible(1.2, np.ones(3), k) for k in range(1, 30))


def test_the_early_drop_never_drops_the_eventual_best(monkeypatch):
    net = NETS["R | (L1 + (L2 | C1))"]
    monkeypatch.setattr(atlas_solve, "EARLY_DROP", True)
    with_drop = atlas_solve.solve_network(net, POINT, starts=8, explorer="nested")
    monkeypatch.setattr(atlas_solve, "EARLY_DROP", False)
    without = atlas_solve.solve_network(net, POINT, starts=8, explorer="nested")
    assert with_drop.feasible and without.feasible
    assert with_drop.J <= without.J * (1 + 1e-9)


def test_slsqp_stops_where_its_stop_says():
    import casadi as ca

    def nlp():
        x = ca.MX.sym("x", 2)
        return x, (x[0] - 2) ** 2 + (x[1] - 1) ** 4, ca.MX(0, 1)

    p = FunctionProblem(lambda x: float((x[0] - 2) ** 2 + (x[1] - 1) ** 4), [-5, -5], [5, 5], casadi=nlp)
    asked = []
    r = scipy_slsqp.solve(p, x0=[-4.0, 4.0], route="casadi", stop=lambda f, g, k: asked.append(k) or k >= 2)
    assert r.status == scipy_slsqp.STOPPED and asked == [1, 2]


@pytest.mark.slow
def test_the_optimum_does_not_depend_on_the_seed(tmp_path):
    """Every network of one resistor and at most two reactive elements, seeds 0 and 5: the same optima."""
    runs = [run_atlas(max_reactive=2, explorer="nested", starts=atlas_solve.NESTED_STARTS, seed=seed,
                      scheduler="sync", out_dir=tmp_path / str(seed), progress=False, write=False)
            for seed in (0, 5)]
    a, b = ({r.name: r for r in run.networks} for run in runs)
    assert len(a) == 25
    for name in a:
        assert a[name].feasible == b[name].feasible, name
        if a[name].feasible:
            assert b[name].J == pytest.approx(a[name].J, rel=1e-6), name


def test_the_lean_slsqp_loop_takes_scipys_iterates(monkeypatch):
    """The compiled route's own loop around SciPy's SLSQP step against ``scipy.optimize.minimize``."""
    import casadi as ca

    if scipy_slsqp._STEP is None:
        pytest.skip("SciPy older than 1.16: the compiled route runs through minimize")

    def nlp():
        x = ca.MX.sym("x", 3)
        f = (x[0] - 1) ** 2 + 10 * (x[1] - x[0] ** 2) ** 2 + (x[2] + 0.5) ** 4
        return x, f, ca.vertcat(x[0] + x[1] + x[2] - 1.5, x[0] ** 2 + x[2] ** 2 - 2)

    def fun(x):
        return float((x[0] - 1) ** 2 + 10 * (x[1] - x[0] ** 2) ** 2 + (x[2] + 0.5) ** 4)

    def cons(x):
        return [x[0] + x[1] + x[2] - 1.5, x[0] ** 2 + x[2] ** 2 - 2]

    for x0 in ([-1.0, 2.0, 0.5], [0.3, -0.7, -1.0], [1.9, 1.9, 1.9]):
        out = {}
        for lean in (True, False):
            if not lean:
                monkeypatch.setattr(scipy_slsqp, "_STEP", None)
            p = FunctionProblem(fun, [-2, -2, -2], [2, 2, 2], constraints=cons, n_constraints=2, casadi=nlp)
            out[lean] = scipy_slsqp.solve(p, x0=x0, route="casadi", ftol=1e-12)
        assert out[True].status == out[False].status
        assert np.allclose(out[True].x, out[False].x, rtol=0, atol=1e-12)
        assert out[True].n_evals == out[False].n_evals
        monkeypatch.undo()


def test_an_slsqp_end_point_carries_its_kkt_residual():
    import casadi as ca

    def nlp():
        x = ca.MX.sym("x", 2)
        return x, x[0] ** 2 + x[1] ** 2, 1 - x[0] - x[1]

    p = FunctionProblem(lambda x: float(x[0] ** 2 + x[1] ** 2), [-5, -5], [5, 5],
                        constraints=lambda x: [1 - x[0] - x[1]], n_constraints=1, casadi=nlp)
    r = scipy_slsqp.solve(p, x0=[3.0, -2.0], route="casadi")
    assert r.info["kkt"] < 1e-6 and np.allclose(r.x, [0.5, 0.5], atol=1e-6)


def test_the_nested_run_gives_the_positive_real_verdict_to_the_records_the_tables_use(tmp_path):
    from studies.atlas import passivity_check

    res = run_atlas(max_reactive=1, explorer="nested", starts=2, scheduler="sync", out_dir=tmp_path,
                    progress=False, write=True)
    checked = {r.name for r in res.networks if r.passivity is not None}
    feasible = [r for r in res.networks if r.feasible]
    assert feasible and checked == {r.name for r in feasible}      # 5 networks: all within the top 20
    assert all(r.passivity.positive_real for r in res.networks if r.passivity is not None)
    assert (tmp_path / "atlas_passivity.jsonl").exists()
    assert f"not confirmed positive real: 0 of {len(checked)} checked" in (tmp_path / "atlas.md").read_text()
    # beyond the top, only the family heads (and presets: none here) are chosen
    from dataclasses import replace

    cleared = [replace(r, passivity=None) for r in res.networks]
    assert {r.name for r in passivity_check.to_check(cleared, top=0)} == {f.members[0] for f in res.families}


def test_the_explorer_comparison_times_the_phases_of_each_explorer():
    from studies.atlas.bench import compare_explorers

    out = compare_explorers(enumerate_networks(0), POINT, explorers=("mixed", "nested"), starts=1)
    for e in ("mixed", "nested"):
        phases = out["totals"][e]["phases_cpu_s"]
        assert phases["SLSQP: CasADi [f; g] and Jacobian"] > 0 and phases["exact check (rational arithmetic)"] > 0
    # the nested engine leaves the positive-real verdict to the records the tables use, after the solves
    assert out["totals"]["mixed"]["phases_cpu_s"]["positive-real check"] > 0
    assert "positive-real check" not in out["totals"]["nested"]["phases_cpu_s"]


def test_the_lean_slsqp_loop_takes_an_unbounded_variable(monkeypatch):
    """An infinite bound (an epigraph variable's) as ``minimize`` passes it: the same end point."""
    import casadi as ca

    def nlp():
        x = ca.MX.sym("x", 2)
        return x, x[1], ca.vertcat((x[0] - 1) ** 2 - x[1], (x[0] + 1) ** 2 / 4 - x[1])

    p = FunctionProblem(lambda x: float(x[1]), [-3, -np.inf], [3, np.inf],
                        constraints=lambda x: [(x[0] - 1) ** 2 - x[1], (x[0] + 1) ** 2 / 4 - x[1]], n_constraints=2,
                        casadi=nlp)
    lean = scipy_slsqp.solve(p, x0=[0.0, 5.0], route="casadi")
    monkeypatch.setattr(scipy_slsqp, "_STEP", None)
    reference = scipy_slsqp.solve(p, x0=[0.0, 5.0], route="casadi")
    # min over x of max((x-1)^2, (x+1)^2/4): x = 1/3, t = 4/9
    assert lean.feasible and np.allclose(lean.x, [1 / 3, 4 / 9], atol=1e-6)
    assert np.allclose(lean.x, reference.x, atol=1e-12) and lean.status == reference.status
