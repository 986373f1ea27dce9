"""The limit fronts' search: every passive point of the box is an active point of the box (so the active
front is never above the passive one), the bound's optimum starts the Table 2 point (so it is never above
the bound's J), ``--bound`` refuses what it cannot use, and a changed box is not read from a checkpoint."""

import json

import numpy as np
import pytest

from formulations.bound import BoundSpec, bound_problem
from formulations.bound.form import scaled_realisation, to_active
from formulations.operating_point import OperatingPoint
from studies.bound import run_bound
from studies.cli import main
from studies.limit import run_limit
from studies.limit.record import LimitSolve, solve_key
from studies.limit.store import LimitStore

POINT = OperatingPoint.at()
OMEGA = np.array([0.05, 0.5, 3.0, 20.0, 150.0, 2e3])


def response(spec, x, omega=OMEGA):
    """The scaled immittance C (pI - A)^-1 B + D + b p of a realisation, by direct solves."""
    A, B, C, D, b = scaled_realisation(spec, [float(v) for v in x])
    n = spec.n_states
    A, B, C = np.array(A, float).reshape(n, n), np.array(B, float).reshape(n, 1), np.array(C, float).reshape(1, n)
    return np.array([((C @ np.linalg.solve(1j * w * np.eye(n) - A, B))[0, 0] if n else 0.0) + D + b * 1j * w
                     for w in omega])


def corners_and_randoms(p, k, rng):
    """Points of the box of ``p``: random corners, and random points inside."""
    pts = [np.where(rng.random(p.dim) < 0.5, p.lower, p.upper) for _ in range(k)]
    return pts + [p.lower + rng.random(p.dim) * (p.upper - p.lower) for _ in range(k)]


@pytest.mark.parametrize("spec", [BoundSpec(1), BoundSpec(2), BoundSpec(3), BoundSpec(3, "improper")])
def test_every_passive_point_of_the_box_is_an_active_point_of_the_box(spec):
    passive, active = bound_problem(spec), bound_problem(BoundSpec(spec.degree, spec.branch, True))
    for x in corners_and_randoms(passive, 40, np.random.default_rng(spec.degree)):
        xa = to_active(spec, x)
        assert np.all(xa >= active.lower) and np.all(xa <= active.upper), (x, xa)
        y = response(spec, x)
        np.testing.assert_allclose(response(active.spec, xa), y, rtol=0, atol=1e-9 * np.max(np.abs(y)))


def test_the_first_order_optimum_the_old_active_box_cut_off():
    """A point of the passive degree-1 front of the full run (pole at 24 w0, c_1 = G^2 - P^2 = 39 > 30):
    in the active box, with the same RMS."""
    spec = BoundSpec(1)
    x = np.array([4.919, -0.004, -6.258, 0.788])
    xa = to_active(spec, x)
    active = bound_problem(BoundSpec(1, active=True))
    assert xa[1] > 30 and np.all(xa >= active.lower) and np.all(xa <= active.upper)
    a, b = active.rms(xa), bound_problem(spec).rms(x)
    for k in ("BA", "SWS", "DTL"):
        assert a[k] == pytest.approx(b[k], rel=1e-10)


@pytest.fixture(scope="module")
def seeded():
    """A weak search (no random starts, 40 IPOPT iterations) seeded by the bound: what it gets right
    comes from the warm starts, not from the search."""
    bound = run_bound(max_degree=1, starts=2, active=False, scheduler="sync", out_dir=None)
    return bound, run_limit(max_degree=1, points=5, starts=0, anchor_starts=0, table2_starts=0, max_iter=40,
                            active=True, networks=False, bound=bound, scheduler="sync", out_dir=None, progress=False)


@pytest.mark.slow
def test_the_active_front_is_never_above_the_passive_one(seeded):
    _, r = seeded
    assert r.checks["active_below_passive"]["ok"]
    for f in r.fronts:
        act = r.front(f.degree, active=True)
        for p in act.points:                       # each active point re-evaluated here by the numpy path
            rms = bound_problem(p.spec).rms(p.x)
            assert p.spec.active and rms["DTL"] == pytest.approx(p.dtl, rel=1e-12)
        for q in f.points:
            assert any(p.ba <= q.ba * (1 + 1e-9) and p.dtl <= q.dtl * (1 + 1e-9) for p in act.points), \
                (f.degree, q.ba, q.dtl)


@pytest.mark.slow
def test_the_seeded_table2_point_is_the_bounds_optimum(seeded):
    bound, r = seeded
    assert r.checks["bound"]["ok"] and r.settings["bound_seeds"]
    for f, d in zip(r.fronts, bound.degrees):
        rel = f.table2.ratios["DTL"] / d.J - 1.0
        assert -1e-6 <= rel <= 1e-12, (f.degree, rel)   # never above the bound's J (it is a start)


def _bound_file(tmp_path, J_shift=0.0) -> str:
    """A bound.json of degree 0 at the default point (``hmdv bound --max-degree 0``), its J shifted."""
    d = run_bound(max_degree=0, starts=1, active=False, scheduler="sync", out_dir=None).to_dict()
    d["degrees"][0]["J"] += J_shift
    path = tmp_path / "bound.json"
    path.write_text(json.dumps(d))
    return str(path)


@pytest.mark.parametrize("extra, shift, message", [
    (["--speed", "30"], 0.0, "another operating point"),
    ([], 1e-3, "a bound of another model or version"),
    ([], None, "is not JSON"),
])
def test_cli_bound_refuses_a_file_it_cannot_use(tmp_path, capsys, extra, shift, message):
    path = _bound_file(tmp_path, shift or 0.0)
    if shift is None:
        (tmp_path / "bound.json").write_text("{not json")
    rc = main(["pareto", "--limit", "--max-degree", "0", "--bound", path, *extra, "--scheduler", "sync",
               "--no-progress", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.startswith("hmdv pareto: error:") and "\n" not in err and message in err


def test_a_checkpoint_line_of_another_box_is_not_reused(tmp_path):
    """A line written before the box was recorded (the active box was smaller then) is read, but no
    solve of today has its key: it is solved again."""
    spec = BoundSpec(1, active=True)
    rec = LimitSolve(spec, POINT, "BA", None, "random0", 0, 300, 1e-6, "abc", (1.0, 0.0, 1.0), 1.0, True, None,
                     "ipopt", 1, 0.0, 0.0, "ok", "")
    line = rec.to_dict()
    del line["box"]
    path = tmp_path / "limit.jsonl"
    path.write_text(json.dumps(line) + "\n")
    store = LimitStore(path)
    today = solve_key(spec, "BA", None, "random0", 0, POINT, 300, 1e-6, "abc")
    assert store.all()[0].box == "" and len(store.records) == 1 and today not in store
    assert today[:-1] == store.all()[0].key()[:-1]      # only the box differs
