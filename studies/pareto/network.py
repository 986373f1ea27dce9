"""Epsilon-constraint front of a network: IPOPT sweep with exact derivatives, protected on Dask, repaired."""
from __future__ import annotations

import time

import numpy as np

from formulations.problems.pareto import OBJECTIVES, ParetoProblem, damper_paths, nondominated
from solvers import Result

from .adapter import Budget, ScalarisedProblem, ipopt_solve
from .front import eps_grid, finish, make_point
from .protection import Protector, sobol
from .results import Front
from .settings import DEFAULTS, IPOPT_OPTIONS, REPAIR_RTOL


def _hints(pp: ParetoProblem, hints) -> list[np.ndarray]:
    """The hints that fit the problem, clipped to its box."""
    out = []
    for h in hints or ():
        h = np.clip(np.asarray(h, dtype=float).ravel(), pp.lower, pp.upper)
        if h.shape == pp.lower.shape:
            out.append(h)
    return out


def _best(results) -> Result | None:
    feas = [r for r in results if r.feasible and np.isfinite(r.f)]
    return min(feas, key=lambda r: r.f) if feas else None


def network_front(pp: ParetoProblem, points: int = DEFAULTS["points"], client=None,
                  n_starts: int = DEFAULTS["n_starts"], anchor_starts: int = DEFAULTS["anchor_starts"],
                  budget: int = DEFAULTS["budget"], seed: int = DEFAULTS["seed"], pilot: int | None = None,
                  hints=None, progress=None, grid=None) -> Front:
    """The epsilon-constraint front of one network (see :mod:`studies.pareto`).

    Parameters
    ----------
    pp : ParetoProblem
        From :func:`formulations.problems.pareto.pareto_problem`.
    points : int
        Number of eps values (front points before the non-dominance filter).
    client : distributed.Client or None
        Where the protection solves run; None runs them in-process after the sweep.
    n_starts, anchor_starts : int
        Sobol starts per point and per anchor.
    budget : int
        IPOPT ``max_iter`` of every solve.
    pilot : int, optional
        Pilot solves that place the grid (default ``max(6, points // 3)``).
    hints : list of array_like, optional
        Extra IPOPT starts for the anchors (log10 values).
    grid : sequence of float, optional
        BA bounds (m/s^2) to use instead of a pilot's: those strictly between the anchors' BA are
        solved (``points`` and ``pilot`` then play no part), so that fronts share their eps
        values (:mod:`studies.limit`).
    progress : tqdm or None
        Updated once per solve.
    """
    if points < 2:
        raise ValueError(f"a front needs at least 2 points, got {points}")
    if pp.passive:
        raise ValueError("network_front needs a network; use passive_front for Z0")
    t0 = time.perf_counter()
    label, spent = pp.label, Budget()
    tick = (lambda n=1: progress.update(n)) if progress is not None else (lambda n=1: None)
    prot = Protector(client, budget)
    base = pp.baseline()

    def adapter(s):
        return ScalarisedProblem(label, s)

    def solve(problem, x0, s=seed):
        r = spent.add(ipopt_solve(problem, x0, budget, s))
        tick()
        return r

    # 1. anchors
    anchors = {}
    for k, obj in enumerate(OBJECTIVES):
        prob = adapter(pp.anchor(obj))
        prot.submit(obj, prob, sobol(prob, anchor_starts, seed + 1000 + k), seed + 1000 + k)
        anchors[obj] = [solve(prob, h) for h in _hints(pp, hints)]
    for obj, rs in prot.collect(lambda n: tick(n)).items():
        for r in rs:
            spent.add(r)
        anchors[obj] += rs
    best = {obj: _best(rs) for obj, rs in anchors.items()}
    if best["BA"] is None or best["DTL"] is None:   # e.g. an inerter in series on every path: no damping
        g_sws = [r.g[-1] for rs in anchors.values() for r in rs if np.all(np.isfinite(r.g))]
        least = min(g_sws) + 1.0 if g_sws else None
        closest = min((r for rs in anchors.values() for r in rs if np.all(np.isfinite(r.g))),
                      key=lambda r: r.g[-1], default=None)
        note = (f"no feasible point: SWS <= SWS_pas is not met from any start (least SWS/SWS_pas found "
                f"{least:.4g})" if least is not None else "no feasible point: no start gave a stable loop")
        if not damper_paths(pp.table2.model.network):
            note += ("; structurally so: every a-b path through the resistor also passes a capacitor, i.e. an "
                     "inerter of at most k_t k_e * 0.8 F (about 0.8 kg) in series with the damper")
        closest_pt = None if closest is None else make_point(pp, closest.x, None, closest.status, "ipopt",
                                                             closest.seed, "closest to feasible")
        return finish(pp, [], None, "eps-constraint/ipopt", spent.spent(), time.perf_counter() - t0,
                      infeasible=note, least_SWS_ratio=least, closest=closest_pt,
                      settings={"points": points, "n_starts": n_starts, "anchor_starts": anchor_starts,
                                "budget": budget, "seed": seed})
    found = []      # (x, rms) of every feasible solution seen, judged by formulations

    def remember(x):
        if pp.feasible(x):
            found.append((np.asarray(x, float), pp.rms(x)))

    for obj in OBJECTIVES:
        remember(best[obj].x)
    if len(found) < 2:
        raise ValueError(f"{label}: the anchors are not feasible when re-evaluated")
    ba_lo, ba_hi = found[0][1]["BA"], found[1][1]["BA"]
    if ba_hi < ba_lo:   # min DTL already at minimal BA: a single-point front
        ba_hi = ba_lo

    def eps_solve_sweep(eps_values, x_start, origin):
        """Descending warm-started sweep; returns {eps: Result}."""
        out, x = {}, x_start
        for e in sorted(eps_values, reverse=True):
            r = solve(adapter(pp.epsilon(e)), x)
            r.info["origin"] = origin
            out[e] = r
            if r.feasible:
                x = r.x
                remember(r.x)
        return out

    # 2. pilot and grid
    paper_eps = base["BA"] if ba_lo < base["BA"] < ba_hi else None
    if grid is None:
        n_pilot = pilot if pilot is not None else max(6, points // 3)
        pilot_eps = np.linspace(ba_lo, ba_hi, max(n_pilot, 2))
        pilot_res = eps_solve_sweep(pilot_eps, best["DTL"].x, "pilot")
        pilot_pts = [(pp.rms(r.x)["BA"], r.f * base["DTL"]) for r in pilot_res.values() if r.feasible]
        pilot_pts += [(f[1]["BA"], f[1]["DTL"]) for f in found[:2]]
        pb = np.array(pilot_pts)
        keep = nondominated(pb)
        grid = eps_grid(pb[keep, 0], pb[keep, 1], points, snap_to=paper_eps)
        grid[0], grid[-1] = ba_lo, ba_hi
    else:
        n_pilot = 0
        inner = sorted({float(e) for e in grid if ba_lo < e < ba_hi})
        grid = np.array([ba_lo, *inner, ba_hi])
        paper_eps = paper_eps if paper_eps in inner else None

    # 3. protection on Dask, meanwhile the final sweep
    problems = {float(e): adapter(pp.epsilon(float(e))) for e in grid}
    for i, (e, prob) in enumerate(problems.items()):
        prot.submit(e, prob, sobol(prob, n_starts, seed + i), seed + i)
    sweep = eps_solve_sweep(list(problems), best["DTL"].x, "sweep")
    protection = prot.collect(lambda n: tick(n))

    # 4. merge and repair
    chosen = {}
    for e in problems:
        cands = [sweep[e]]
        for r in protection.get(e, []):
            spent.add(r)
            r.info["origin"] = "protection"
            cands.append(r)
            if r.feasible:
                remember(r.x)
        chosen[e] = _best(cands) or sweep[e]
    for e in sorted(problems):
        cur = chosen[e].f if chosen[e].feasible else np.inf
        ok = [(x, rms) for x, rms in found if rms["BA"] <= e]
        if not ok:
            continue
        x_b, rms_b = min(ok, key=lambda t: t[1]["DTL"])
        f_b = rms_b["DTL"] / base["DTL"]
        if f_b < cur - REPAIR_RTOL * max(1.0, abs(f_b)):
            r = solve(problems[e], x_b)
            r.info["origin"] = "repair"
            if r.feasible and r.f <= f_b:
                chosen[e] = r
                remember(r.x)
            else:   # the start itself is a better feasible point than what the solves gave
                ev = problems[e].evaluate(x_b)
                chosen[e] = Result(x=np.asarray(x_b), f=ev.f, g=ev.g, feasible=ev.feasible, n_evals=1,
                                   status="repair: start kept", solver="ipopt", seed=seed,
                                   info={"origin": "repair"})

    pts = [make_point(pp, r.x, e, r.status, r.solver or "ipopt", r.seed, r.info.get("origin", "sweep"))
           for e, r in sorted(chosen.items())]
    anchor_pts = {obj: make_point(pp, best[obj].x, None, best[obj].status, "ipopt", best[obj].seed, f"anchor {obj}")
                  for obj in OBJECTIVES}
    return finish(pp, pts, paper_eps, "eps-constraint/ipopt", spent.spent(), time.perf_counter() - t0,
                  anchors=anchor_pts, eps_grid=tuple(float(e) for e in sorted(problems)),
                  settings={"points": points, "n_starts": n_starts, "anchor_starts": anchor_starts,
                            "budget": budget, "pilot": n_pilot, "seed": seed,
                            "dask": client is not None, "ipopt": dict(IPOPT_OPTIONS)})
