"""Solvers on small problems with known optima (no suspension code involved)."""

import ast
import json
import pickle
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from solvers import SOLVERS, Evaluation, FunctionProblem, Problem, Result, get_solver
from solvers.errors import SolverInputError
from solvers.pattern import hooke_jeeves

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------- problems
# Module-level functions so that problems pickle to Dask workers.
def quad_f(x):
    return (x[0] - 1.0) ** 2 + (x[1] - 2.0) ** 2


def axis_g(x):
    return np.array([x[1] - 1.0])


def axis_cas():
    x = ca.SX.sym("x", 2)
    return x, (x[0] - 1) ** 2 + (x[1] - 2) ** 2, x[1] - 1


def diag_g(x):
    return np.array([x[0] + x[1] - 1.0])


def diag_cas():
    x = ca.SX.sym("x", 2)
    return x, (x[0] - 1) ** 2 + (x[1] - 2) ** 2, x[0] + x[1] - 1


def rosen_f(x):
    return (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2


def disk_g(x):
    return np.array([x[0] ** 2 + x[1] ** 2 - 2.0])


def rosen_cas():
    x = ca.MX.sym("x", 2)  # MX on purpose: exercises expand=True
    return x, rosen_f(x), x[0] ** 2 + x[1] ** 2 - 2


def undef_f(x):
    return (x[0] - 0.8) ** 2 + (x[1] - 0.8) ** 2


def undef_ok(x):
    return x[0] + x[1] <= 1.2  # e.g. "stable loop"; the free optimum lies outside


def undef_cas():
    x = ca.SX.sym("x", 2)
    return x, undef_f(x), None  # the CasADi model does not know the undefined region


def well_f(x):
    return (x[0] ** 2 - 1) ** 2 + 0.1 * x[0]


def well_ok(x):
    return x[0] >= -0.5  # hides the global minimum near x = -1


def well_cas():
    x = ca.SX.sym("x", 1)
    return x, well_f(x), None


def never_ok(x):
    return False


def axis_quad():
    """min (x-1)^2 + (y-2)^2, y <= 1 (as a constraint): x* = (1, 1), f* = 1."""
    return FunctionProblem(quad_f, [-2, -2], [3, 3], axis_g, 1, casadi=axis_cas, name="axis_quad")


def diag_quad():
    """Same objective, x + y <= 1: x* = (0, 1), f* = 2."""
    return FunctionProblem(quad_f, [-2, -2], [3, 3], diag_g, 1, casadi=diag_cas, name="diag_quad")


def rosen_disk():
    """Rosenbrock in the disk x^2 + y^2 <= 2: x* = (1, 1) on the boundary, f* = 0."""
    return FunctionProblem(rosen_f, [-1.5, -0.5], [1.5, 2.5], disk_g, 1, casadi=rosen_cas,
                           name="rosen_disk")


def undef_problem():
    """Defined iff x + y <= 1.2: best defined point (0.6, 0.6), f = 0.08."""
    return FunctionProblem(undef_f, [0, 0], [1, 1], defined=undef_ok, casadi=undef_cas,
                           name="undef")


def well_problem():
    """1-D double well; the lower well (x ~ -1) is undefined, best defined x ~ 0.987."""
    return FunctionProblem(well_f, [-2], [2], defined=well_ok, casadi=well_cas, name="well")


KNOWN = {"axis_quad": (axis_quad, [1.0, 1.0], 1.0),
         "diag_quad": (diag_quad, [0.0, 1.0], 2.0),
         "rosen_disk": (rosen_disk, [1.0, 1.0], 0.0)}


def in_box(p, x):
    return bool(np.all(x >= p.lower) and np.all(x <= p.upper))


# ---------------------------------------------------------------- interface
def test_problem_interface_counts_and_undefined():
    p = undef_problem()
    assert isinstance(p, Problem) and p.dim == 2 and p.n_constraints == 0
    ev = p.evaluate([0.5, 0.5])
    assert ev.ok and ev.feasible and ev.f == pytest.approx(0.18)
    bad = p.evaluate([0.9, 0.9])
    assert not bad.ok and not bad.feasible and bad.f == np.inf and bad.violation == np.inf
    assert p.counter.n_evals == 2
    p.counter.reset()
    assert p.counter.snapshot() == (0, 0)
    assert Evaluation(1.0, np.array([0.0])).feasible
    assert not Evaluation(1.0, np.array([1e-12])).feasible


def test_gradient_by_casadi_ad_and_pickling_drops_casadi():
    p = rosen_disk()
    assert "nlp" not in p.transient  # lazy
    df, dg = p.gradient([0.5, 0.5])
    x, y = 0.5, 0.5
    assert df == pytest.approx([-2 * (1 - x) - 400 * x * (y - x * x), 200 * (y - x * x)])
    assert dg == pytest.approx(np.array([[2 * x, 2 * y]]))
    assert p.counter.n_grad_evals == 1 and "nlp" in p.transient
    q = pickle.loads(pickle.dumps(p))
    assert q.transient == {}
    assert q.evaluate([1, 1]).f == 0.0 and q.gradient([1, 1])[0] == pytest.approx([0, 0])
    assert undef_problem().gradient is not None and FunctionProblem(
        quad_f, [0, 0], [1, 1]).gradient([0.5, 0.5]) is None


def test_result_to_dict_json_round_trip():
    r = SOLVERS["pattern"](axis_quad(), budget=200)
    d = r.to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    assert Result.from_dict(d).to_dict() == d
    bad = Result(x=np.zeros(2), f=np.inf, g=np.array([np.inf]), feasible=False, n_evals=3,
                 options={"a": np.float64(1.5), "t": (1, 2)}, seed=np.int64(4))
    d = bad.to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    assert Result.from_dict(d).f == np.inf


def test_registry_lazy_and_independent_of_models():
    assert set(SOLVERS) == {"pattern", "ipopt", "multistart", "nomad", "pymoo-ps", "de", "slsqp", "trust-constr",
                            "cobyqa", "cobyla", "cma-es", "nlopt-cobyla", "nlopt-isres", "ngopt", "optuna-tpe"}
    with pytest.raises(SolverInputError):
        get_solver("nope")
    code = ("import sys, solvers; print(sorted(m for m in ('casadi', 'pymoo', 'PyNomad', "
            "'distributed', 'formulations', 'studies') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == "[]"
    for path in (ROOT / "solvers").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.split(".")[0] in ("formulations", "studies") for n in names), path


# ---------------------------------------------------------------- pattern search
def hj_f(x):
    return (x[0] - 1.0) ** 2 + (x[1] - 0.1) ** 2


# Hand trace on [0,1]^2 from (0.25, 0.75), delta0 = 0.25 (step 0.25 on both axes),
# alpha = 1, beta = 0.5, tol = 0.1 (so two reductions end it):
#  start (.25,.75) f=.985. Axial: +e1 (.5,.75) .6725 accepted; +e2 (.5,1) 1.06 no;
#  -e2 (.5,.5) .41 accepted -> x1=(.5,.5), d=(.25,-.25), pattern y=(.75,.25) .085.
#  Axial from y: +e1 (1,.25) .0225 yes; +e2 (1,.5) .16 no; -e2 (1,0) .01 yes -> .01 < .41,
#  x2=(1,0). Pattern (1.5,-.5) projects onto (1,0) = x2: skipped. Axial around x2:
#  +e1 (1.25,0) leaves the box (rejected, not evaluated); -e1 (.75,0) .0725 no; +e2 (1,.25)
#  .0225 no; -e2 (1,-.25) rejected -> fail: shrink to .125. Axial: +e1 rejected;
#  -e1 (.875,0) .025625 no; +e2 (1,.125) .000625 yes -> x3=(1,.125), pattern y=(1,.25) .0225.
#  Axial from y: +e1 rejected; -e1 (.875,.25) .038125 no; +e2 (1,.375) .075625 no; -e2
#  (1,.125) .000625 yes, but not < f(x3): fall back to x3. Axial around x3: -e1 (.875,.125)
#  .01625 no; +e2 (1,.25) no; -e2 (1,0) no -> shrink to .0625 < tol: stop at x3.
HJ_ASKED = [(.25, .75), (.5, .75), (.5, 1), (.5, .5), (.75, .25), (1, .25), (1, .5), (1, 0),
            (.75, 0), (1, .25), (.875, 0), (1, .125), (1, .25), (.875, .25), (1, .375),
            (1, .125), (.875, .125), (1, .25), (1, 0)]
HJ_EVENTS = [("start", (.25, .75), .25), ("axial", (.5, .5), .25), ("pattern", (.75, .25), .25),
             ("axial", (1, 0), .25), ("shrink", (1, 0), .125), ("axial", (1, .125), .125),
             ("pattern", (1, .25), .125), ("fallback", (1, .125), .125),
             ("shrink", (1, .125), .0625)]
HJ_OPTS = dict(delta0=0.25, alpha=1.0, beta=0.5, tol=0.1)


def test_pattern_core_matches_hand_trace():
    log, asked = [], []
    gen = hooke_jeeves([0.25, 0.75], [0, 0], [1, 1], log=log, **HJ_OPTS)
    try:
        pts = next(gen)
        while True:
            asked += [tuple(p) for p in pts]
            pts = gen.send([hj_f(p) for p in pts])
    except StopIteration as stop:
        x, fx, status = stop.value
    assert asked == HJ_ASKED
    assert [(e, tuple(p), fr) for e, p, _, fr in log] == HJ_EVENTS
    assert tuple(x) == (1, .125) and fx == pytest.approx(0.000625) and status == "converged"


def test_pattern_solve_memo_batch_and_bounds():
    seen = []

    def f(x):
        seen.append(np.array(x))
        return hj_f(x)

    p = FunctionProblem(f, [0, 0], [1, 1], name="hj")
    r = SOLVERS["pattern"](p, x0=[0.25, 0.75], trace=True, **HJ_OPTS)
    # 19 asked points, 5 of them repeats served from the memo
    assert r.n_evals == 14 == len(seen) and r.info["memo_hits"] == 5
    assert tuple(r.x) == (1, .125) and r.feasible and r.status == "converged"
    assert [(e, tuple(x), fr) for e, x, _, fr in r.info["trace"]] == HJ_EVENTS
    assert all(in_box(p, s) for s in seen)
    assert r.history[0] == (1, pytest.approx(0.985)) and r.history[-1][1] == pytest.approx(6.25e-4)
    rb = SOLVERS["pattern"](FunctionProblem(hj_f, [0, 0], [1, 1]), x0=[0.25, 0.75], batch=True,
                            trace=True, **HJ_OPTS)
    assert rb.info["trace"] == r.info["trace"]  # batching changes cost, not moves
    r2 = SOLVERS["pattern"](FunctionProblem(hj_f, [0, 0], [1, 1]), x0=[0.25, 0.75], budget=5,
                            **HJ_OPTS)
    assert r2.n_evals == 5 and r2.status == "budget" and tuple(r2.x) == (.75, .25)
    r3 = SOLVERS["pattern"](FunctionProblem(hj_f, [0, 0], [1, 1]), x0=[0.25, 0.75], restarts=1,
                            **HJ_OPTS)
    # the reset re-probes (1, .125) at steps .25 and .125: only (.75, .125) is new, no gain
    assert r3.info["restart"] == 1 and tuple(r3.x) == (1, .125) and r3.n_evals == 15


def test_pattern_phase1_from_infeasible_start():
    # axis_quad from (0.5, 2.5), h = max(y - 1, 0) = 1.5, steps 0.1 * 5 = 0.5. By hand:
    # e1 probes keep h; -e2 (0.5, 2) h = 1 -> pattern (0.5, 1.5) h = .5; its e1 probes keep h,
    # +e2 is (0.5, 2) again (memo), -e2 (0.5, 1) h = 0: feasible, phase 1 ends after 9 evals.
    r = SOLVERS["pattern"](axis_quad(), x0=[0.5, 2.5], trace=True)
    assert r.info["phase1_evals"] == 9
    assert [e for e, *_ in r.info["phase1_trace"]] == ["start", "axial", "pattern"]
    assert r.info["trace"][0][:2] == ("start", [0.5, 1.0])
    assert r.feasible and r.x == pytest.approx([1, 1], abs=1e-5)
    stuck = SOLVERS["pattern"](axis_quad(), x0=[0.5, 2.5], phase1=False)
    # every probe is +inf to the barrier: no move; the least infeasible probe is reported
    assert not stuck.feasible and stuck.info["axial"] == 0 and tuple(stuck.x) == (0.5, 2.0)


# ---------------------------------------------------------------- known optima
CASES = [("pattern", "axis_quad", {}), ("pattern", "rosen_disk", {}),
         ("pymoo-ps", "axis_quad", {}), ("pymoo-ps", "rosen_disk", {}),
         ("de", "axis_quad", {"budget": 3000}), ("de", "diag_quad", {"budget": 3000}),
         ("de", "rosen_disk", {"budget": 3000}),
         ("nomad", "diag_quad", {"budget": 150}), ("nomad", "rosen_disk", {"budget": 250}),
         ("ipopt", "axis_quad", {}), ("ipopt", "diag_quad", {}), ("ipopt", "rosen_disk", {}),
         ("slsqp", "axis_quad", {}), ("slsqp", "diag_quad", {}), ("slsqp", "rosen_disk", {})]


@pytest.mark.parametrize("solver,name,kw", CASES)
def test_finds_known_optimum(solver, name, kw):
    make, x_star, f_star = KNOWN[name]
    p = make()
    r = SOLVERS[solver](p, seed=1, **kw)
    assert r.solver == solver and r.feasible and in_box(p, r.x)
    assert r.f == pytest.approx(f_star, abs=2e-3)
    assert r.x == pytest.approx(x_star, abs=3e-2)
    ev = p.evaluate(r.x)  # reported values are the problem's own
    assert ev.f == pytest.approx(r.f) and np.all(ev.g <= 0)
    assert r.n_evals > 0 and r.wall_s > 0 and json.dumps(r.to_dict(), allow_nan=False)


# the contestants: (solver, options, tolerance on f*): local methods to the optimum, the stochastic global
# ones to their budget's reach
CONTESTANTS = [("slsqp", {}, 1e-6), ("trust-constr", {}, 1e-5), ("cobyqa", {"budget": 300}, 1e-5),
               ("cobyla", {"budget": 500}, 1e-4), ("nlopt-cobyla", {"budget": 500}, 1e-4),
               ("cma-es", {"budget": 1500}, 1e-3), ("nlopt-isres", {"budget": 3000}, 5e-2),
               pytest.param("ngopt", {"budget": 400}, 5e-2, marks=pytest.mark.slow),
               pytest.param("optuna-tpe", {"budget": 120}, 0.3, marks=pytest.mark.slow)]


@pytest.mark.parametrize("solver,kw,tol", CONTESTANTS)
def test_contestants_find_the_constrained_optimum(solver, kw, tol):
    pytest.importorskip(__import__("solvers.registry", fromlist=["x"])._library(
        __import__("solvers.registry", fromlist=["x"]).BUILTIN[solver])[1] or "numpy")
    for name in ("axis_quad", "diag_quad"):
        make, x_star, f_star = KNOWN[name]
        p = make()
        r = SOLVERS[solver](p, seed=3, **kw)
        assert r.solver == solver and r.feasible and in_box(p, r.x), (solver, name, r)
        assert abs(r.f - f_star) <= tol * max(1.0, f_star), (solver, name, r.f)
        ev = p.evaluate(r.x)
        assert ev.feasible and ev.f == pytest.approx(r.f)


def test_pattern_is_stuck_on_diagonal_constraint():
    # Known Hooke-Jeeves/extreme-barrier limitation: from the centre (0.5, 0.5), on
    # x + y = 1, every axial probe is infeasible or worse. Documented, not hidden.
    r = SOLVERS["pattern"](diag_quad())
    assert r.feasible and tuple(r.x) == (0.5, 0.5) and r.f == 2.5


# ---------------------------------------------------------------- undefined regions
# Coordinate searches may stall on the diagonal edge x + y = 1.2 (f_max: at least no worse
# than the centre, f = 0.18); the others should get near the best defined f = 0.08.
@pytest.mark.parametrize("solver,kw,f_max", [("pattern", {}, 0.18), ("pymoo-ps", {"budget": 400}, 0.18),
                                             ("de", {"budget": 600}, 0.09),
                                             ("nomad", {"budget": 120}, 0.09)])
def test_undefined_points_never_returned(solver, kw, f_max):
    p = undef_problem()
    r = SOLVERS[solver](p, seed=2, **kw)
    assert r.feasible and undef_ok(r.x) and 0.08 - 1e-9 <= r.f <= f_max
    none = FunctionProblem(quad_f, [0, 0], [1, 1], defined=never_ok)
    r = SOLVERS[solver](none, seed=2, budget=40)
    assert not r.feasible and r.f == np.inf and r.history == []


def test_nomad_replaces_undefined_start():
    r = SOLVERS["nomad"](undef_problem(), x0=[0.9, 0.9], budget=60, seed=0)
    assert undef_ok(r.info["x0"]) and r.feasible and r.n_evals <= 60


def test_ipopt_recheck_cache_and_counts():
    p = undef_problem()
    r = SOLVERS["ipopt"](p)
    # IPOPT converges to (0.8, 0.8), which the problem says is undefined
    assert r.status == "Solve_Succeeded" and r.x == pytest.approx([0.8, 0.8], abs=1e-6)
    assert not r.feasible and r.f == np.inf
    p = rosen_disk()
    r1 = SOLVERS["ipopt"](p, x0=[-1, 2])
    r2 = SOLVERS["ipopt"](p, x0=[-1, 2])
    assert r1.info["build_s"] > 0 and r2.info["build_s"] == 0.0  # nlpsol cached
    assert p.counter.snapshot() == (r1.n_evals + r2.n_evals, r1.n_grad_evals + r2.n_grad_evals)
    assert r1.history[-1][0] == r1.info["iter_count"] and r1.options["max_iter"] == 3000
    assert SOLVERS["ipopt"](p, budget=2).status == "Maximum_Iterations_Exceeded"
    assert pickle.loads(pickle.dumps(p)).transient == {}


def sqrt_cas():
    x = ca.MX.sym("x", 1)
    return x, ca.sqrt(x[0] - 0.5) + (x[0] - 2) ** 2, None


def test_slsqp_compiled_route_no_value_counts_and_limit():
    # sqrt(x - 0.5) has no value left of 0.5: SLSQP keeps the start, as IPOPT's Invalid_Number_Detected
    p = FunctionProblem(lambda x: float(np.sqrt(x[0] - 0.5) + (x[0] - 2) ** 2), [0.0], [3.0],
                        defined=lambda x: x[0] >= 0.5, casadi=sqrt_cas)
    r = SOLVERS["slsqp"](p, x0=[0.2], route="casadi")
    assert r.status == "no value at the start" and r.x.tolist() == [0.2] and not r.feasible
    assert r.n_grad_evals == 0 and r.info["iter_count"] == 0
    r = SOLVERS["slsqp"](p, x0=[2.5], route="casadi")
    # f' = 1/(2t) + 2(t^2 - 3/2) = 0 with t = sqrt(x - 1/2): 4t^3 - 6t + 1 = 0, the root near t = 1.13
    t = max(np.roots([4, 0, -6, 1]).real)
    assert r.feasible and r.x == pytest.approx([t ** 2 + 0.5], abs=1e-5)
    p = rosen_disk()
    r1, r2 = SOLVERS["slsqp"](p, x0=[-1, 2], route="casadi"), SOLVERS["slsqp"](p, x0=[-1, 2], route="casadi")
    assert r1.x.tolist() == r2.x.tolist()                    # deterministic, functions built once
    assert p.counter.snapshot() == (r1.n_evals + r2.n_evals, r1.n_grad_evals + r2.n_grad_evals)
    assert SOLVERS["slsqp"](p, x0=[-1, 2], budget=2, route="casadi").status == "Iteration limit reached"
    with pytest.raises(SolverInputError):
        SOLVERS["slsqp"](p, maxiter=5)
    with pytest.raises(SolverInputError, match="route"):
        SOLVERS["slsqp"](p, route="fast")
    assert pickle.loads(pickle.dumps(p)).transient == {}


# ---------------------------------------------------------------- multistart
def check_well(r):
    assert r.feasible and well_ok(r.x) and r.x == pytest.approx([0.9873], abs=1e-3)
    starts = r.info["starts"]
    assert len(starts) == r.info["n_starts"]
    assert r.info["n_reached"] == sum(s["feasible"] and abs(s["f"] - r.f) < 1e-6 for s in starts)
    assert 1 <= r.info["n_reached"] < len(starts)  # some starts fall into the undefined well


def test_multistart_sync():
    p = well_problem()
    r = SOLVERS["multistart"](p, n_starts=6, scheduler="sync", seed=3)
    check_well(r)
    assert r.n_evals == p.counter.n_evals and r.info["cluster_startup_s"] == 0.0


@pytest.mark.dask
def test_multistart_local_cluster_and_reused_client():
    from distributed import Client, LocalCluster

    p = well_problem()
    r = SOLVERS["multistart"](p, n_starts=4, n_workers=2, seed=3)
    check_well(r)
    assert r.options["scheduler"] == "LocalCluster" and r.options["n_workers"] == 2
    assert r.info["cluster_startup_s"] > 0 and p.counter.n_evals == r.n_evals
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        a = SOLVERS["multistart"](rosen_disk(), n_starts=4, client=client, seed=0)
        b = SOLVERS["multistart"](rosen_disk(), n_starts=4, scheduler=cluster.scheduler_address)
        assert client.status == "running"  # a passed-in client is not closed
    for res in (a, b):
        assert res.feasible and res.x == pytest.approx([1, 1], abs=1e-3) and res.info["n_reached"] >= 1
