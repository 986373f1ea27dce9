"""Pareto fronts of comfort (RMS BA) against tyre load (RMS DTL), subject to SWS <= SWS_pas.

The problems are :mod:`formulations.pareto`; this module puts them behind the solver
interface (:class:`ScalarisedProblem`, like :class:`studies.problems.SuspensionProblem`)
and computes the fronts.

Networks (epsilon-constraint, :func:`network_front`)
----------------------------------------------------
1. Anchors: ``min BA`` and ``min DTL`` under the SWS limit, each by IPOPT from the
   given hints plus ``anchor_starts`` scrambled-Sobol starts on Dask. Their BA values
   ``BA_lo``, ``BA_hi`` span the front.
2. Pilot: ``pilot`` epsilon-constraint solves (``min DTL`` s.t. ``BA <= eps``), eps uniform
   in ``[BA_lo, BA_hi]``, each warm-started from its neighbour. It only serves to place the
   final grid: ``points`` values of eps equally spaced in arc length along the pilot front in
   objectives normalised by their ranges (denser where the front bends), the one nearest
   ``BA_pas`` moved onto it (that point is the paper's Table 2 problem, see below).
3. Final sweep from the DTL end downwards, IPOPT with exact CasADi derivatives, each point
   warm-started from its neighbour. Meanwhile every point is protected on Dask by
   ``n_starts`` IPOPT solves from scrambled Sobol starts (the scheme of
   :mod:`solvers.multistart`: problem shipped to the worker, one IPOPT per start).
4. Repair: each eps keeps the best feasible of its sweep and protection solves; any solution
   found anywhere (anchors, pilot, other points) that is feasible for this eps and better is
   used as a warm start for one more solve (and kept if that fails). The optimum value is
   then non-increasing in eps, as it must be.
5. Every point is re-evaluated by :mod:`formulations` (numpy RMS, the arbiter): infeasible
   ones are dropped, and so are the dominated ones.

The conventional suspension (exact 1-D, :func:`passive_front`)
---------------------------------------------------------------
One variable, log10 c over ``PASSIVE_RANGE_NS_PER_M``. Every scalarised problem is solved
exactly: a dense grid (``PASSIVE_GRID`` points) locates the best feasible grid point, then the
constrained boundary next to it (Brent root of the violated constraint) and a bounded scalar
minimisation on the bracketing cell refine it. The eps grid is placed as for networks; the
front is monotone (BA up, DTL down) by construction and checked.

The paper's single-objective optimum
------------------------------------
The Table 2 problem is ``min DTL`` s.t. BA <= BA_pas, SWS <= SWS_pas, DTL <= DTL_pas. Its
solution is the epsilon-constraint point at ``eps = BA_pas`` whenever that point has
DTL <= DTL_pas: that point is marked ``paper_problem`` on every front ("our Table 2 point").
The paper's printed Table 3 RMS values are plotted beside it. (The paper's Table 2 element
values, evaluated in our SI model, give RMS values orders of magnitude off the axes; see the
study report, so they are not plotted.)

Quality
-------
Hypervolume in the objectives normalised by Z0 at the same speed, ``(BA / BA_pas,
DTL / DTL_pas)``, against the single reference point :data:`REFERENCE_POINT` for every front
(:func:`hypervolume`, exact 2-D computation by ``moocore.hypervolume``). Points outside the
reference box add nothing. :func:`dominance` gives the part of a network's front that
dominates the conventional front: the BA range and the DTL reduction at equal BA, against
the exact conventional front.

Peer
----
:func:`nsga2_front`: pymoo NSGA-II on the bi-objective problem
(:class:`formulations.pareto.ParetoProblem`), numpy RMS, constraint SWS <= SWS_pas,
unstable points infeasible; its evaluation budget is reported beside the IPOPT one.
"""
from __future__ import annotations

import contextlib
import csv
import json
import logging
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from formulations import paper
from formulations.networks import PRESETS
from formulations.pareto import OBJECTIVES, ParetoProblem, damper_paths, nondominated, pareto_problem
from formulations.quartercar import OUTPUTS
from solvers import SOLVERS, Result
from solvers.result import jsonable

from .problems import SuspensionProblem

#: Hypervolume reference in (BA / BA_pas, DTL / DTL_pas): 30 % worse than Z0 in comfort, 10 %
#: worse in tyre load. Shared by every front, network or conventional, at any speed.
REFERENCE_POINT = (1.3, 1.1)
#: grid points of the exact 1-D conventional front
PASSIVE_GRID = 401
DEFAULTS = dict(points=30, n_starts=2, anchor_starts=8, budget=300, seed=0)
#: IPOPT options of every solve: constraints met with this margin (ratio units) so that the
#: numpy re-evaluation agrees with CasADi's feasibility
IPOPT_OPTIONS = dict(g_margin=1e-9)
#: a network point dominates the conventional front only by more than this fraction of DTL_conv
#: (a network that reduces to a damper must not "dominate" by rounding)
DOMINANCE_RTOL = 1e-6
#: relative tolerance below which a repair solve is not worth it
REPAIR_RTOL = 1e-7
#: printed RMS per speed: the paper's points on the plots
PRINTED = {20.0: paper.TABLE3, 10.0: paper.TABLE4_10MS, 30.0: paper.TABLE5_30MS}
NETWORKS = tuple(PRESETS)


# -------------------------------------------------------------------------------------------
# solver-facing adapter
# -------------------------------------------------------------------------------------------
class ScalarisedProblem(SuspensionProblem):
    """A :class:`formulations.pareto.Scalarised` problem behind the solvers' interface."""

    def __init__(self, label: str, scalarised):
        super().__init__(label, scalarised.problem.table2, scalarised, f"pareto:{label}:{scalarised.tag}")
        self.scalarised = scalarised


def provenance(pp: ParetoProblem) -> dict:
    """network, netlist, speed, noise intensity, baseline damping (and motor constant)."""
    return SuspensionProblem(pp.label, pp.table2).provenance()


class Budget:
    """Evaluations spent: f/g calls, gradient calls and Hessian calls of every IPOPT solve."""

    def __init__(self):
        self.solves = self.n_evals = self.n_grad_evals = self.n_hess = 0

    def add(self, r: Result) -> Result:
        self.solves += 1
        self.n_evals += int(r.n_evals)
        self.n_grad_evals += int(r.n_grad_evals)
        self.n_hess += int(r.info.get("n_call_nlp_hess_l", 0))
        return r

    def as_dict(self) -> dict:
        return {"solves": self.solves, "n_evals": self.n_evals, "n_grad_evals": self.n_grad_evals,
                "n_hess_evals": self.n_hess, "total": self.n_evals + self.n_grad_evals + self.n_hess}


def _ipopt(problem, x0, budget, seed=0) -> Result:
    """One IPOPT solve; a solver exception becomes a failed Result (one bad start must not stop a front)."""
    try:
        return SOLVERS["ipopt"](problem, x0=x0, budget=budget, seed=seed, **IPOPT_OPTIONS)
    except Exception as exc:  # noqa: BLE001
        return Result(x=np.asarray(x0, float), f=np.inf, g=np.full(problem.n_constraints, np.inf),
                      feasible=False, n_evals=0, status=f"error: {type(exc).__name__}: {exc}", solver="ipopt",
                      seed=seed)


def protect_task(problem, starts, budget, seed) -> list[Result]:
    """IPOPT from each start (runs on a Dask worker; module level so that it pickles)."""
    return [_ipopt(problem, x, budget, seed) for x in starts]


def _sobol(problem, n, seed) -> np.ndarray:
    from solvers.multistart import sobol_starts

    return sobol_starts(problem, n, seed) if n > 0 else np.zeros((0, problem.dim))


@contextlib.contextmanager
def dask_client(scheduler=None, n_workers=None):
    """A Dask client for the protection solves: ``None`` (new LocalCluster, closed afterwards),
    ``"tcp://..."`` (connect), ``"sync"`` (no Dask: yields None) or an existing Client."""
    if scheduler == "sync":
        yield None
        return
    from distributed import Client, LocalCluster

    if isinstance(scheduler, Client):
        yield scheduler
        return
    if scheduler is None:
        n = n_workers or max(1, min(os.cpu_count() or 1, 2))
        cluster = LocalCluster(n_workers=n, processes=True, threads_per_worker=1, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
        return
    if isinstance(scheduler, str) and scheduler.startswith("tcp://"):
        client = Client(scheduler)
        try:
            yield client
        finally:
            client.close()
        return
    raise ValueError(f"scheduler must be None, 'sync' or 'tcp://HOST:PORT', got {scheduler!r}")


class _Protector:
    """Submits protection solves to Dask (or runs them in-process on ``collect``)."""

    def __init__(self, client, budget):
        self.client, self.budget, self.jobs = client, budget, []

    def submit(self, key, problem, starts, seed):
        if self.client is None or not len(starts):
            self.jobs.append((key, None, (problem, starts, seed)))
        else:
            fut = self.client.submit(protect_task, problem, starts, self.budget, seed, pure=False)
            self.jobs.append((key, fut, None))

    def collect(self, on_done=None) -> dict:
        """{key: [Result]} once all are done; ``on_done(n_results)`` after each job."""
        out = {}
        for key, fut, local in self.jobs:
            out[key] = fut.result() if fut is not None else protect_task(local[0], local[1], self.budget, local[2])
            if on_done:
                on_done(len(out[key]))
        self.jobs = []
        return out


# -------------------------------------------------------------------------------------------
# eps placement, points
# -------------------------------------------------------------------------------------------
def eps_grid(pilot_ba, pilot_dtl, n: int, snap_to: float | None = None) -> np.ndarray:
    """``n`` BA bounds, equally spaced in arc length along the piecewise-linear pilot front
    (objectives normalised by their ranges), ascending; the one nearest ``snap_to`` is moved
    onto it when ``snap_to`` lies strictly inside."""
    ba, dtl = np.asarray(pilot_ba, float), np.asarray(pilot_dtl, float)
    order = np.argsort(ba)
    ba, dtl = ba[order], dtl[order]
    lo, hi = ba[0], ba[-1]
    if n < 2 or hi <= lo:
        grid = np.full(max(n, 1), hi)
    else:
        span_d = max(np.ptp(dtl), 1e-300)
        seg = np.hypot(np.diff(ba) / (hi - lo), np.diff(dtl) / span_d)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        grid = np.interp(np.linspace(0.0, s[-1], n), s, ba)
        grid[0], grid[-1] = lo, hi
    if snap_to is not None and n > 2 and grid[0] < snap_to < grid[-1]:
        i = int(np.argmin(np.abs(grid[1:-1] - snap_to))) + 1
        grid[i] = snap_to
        grid = np.sort(grid)
    return grid


def _point(pp: ParetoProblem, x, eps, status, solver, seed, origin) -> dict:
    """A front point, re-evaluated through formulations (the arbiter), with provenance."""
    x = np.clip(np.asarray(x, dtype=float), pp.lower, pp.upper)
    rms = pp.rms(x)
    feasible = rms is not None and pp.feasible(x)
    ratios = pp.ratios(rms) if rms is not None else None
    return {**provenance(pp), "solver": solver, "seed": seed, "origin": origin,
            "eps_BA": None if eps is None else float(eps), "x": x.tolist(), "values": pp.values(x),
            "rms": None if rms is None else {k: float(rms[k]) for k in OUTPUTS},
            "ratios": ratios, "feasible": bool(feasible), "status": status, "paper_problem": False}


def _finish(pp, points, paper_eps, method, budget, wall_s, extra=None) -> dict:
    """Front dict: feasible, non-dominated points sorted by BA; the eps = BA_pas point marked."""
    feas = [p for p in points if p["feasible"]]
    rejected = len(points) - len(feas)
    if feas:
        objs = np.array([[p["rms"]["BA"], p["rms"]["DTL"]] for p in feas])
        mask = nondominated(objs)
        kept = sorted((p for p, m in zip(feas, mask) if m), key=lambda p: p["rms"]["BA"])
    else:
        kept = []
    paper_point = None
    if paper_eps is not None:
        cands = [p for p in feas if p["eps_BA"] is not None and math.isclose(p["eps_BA"], paper_eps, rel_tol=1e-12)]
        if cands:
            paper_point = dict(min(cands, key=lambda p: p["rms"]["DTL"]))
            base = pp.baseline()
            paper_point["meets_table2_problem"] = bool(paper_point["rms"]["DTL"] <= base["DTL"])
            for p in kept:
                if p["x"] == paper_point["x"]:
                    p["paper_problem"] = True
            paper_point["paper_problem"] = True
    out = {**provenance(pp), "label": pp.label, "method": method, "names": list(pp.names),
           "baseline_rms": {k: float(v) for k, v in pp.baseline().items()},
           "points": kept, "n_dominated": len(feas) - len(kept), "n_infeasible": rejected,
           "paper_point": paper_point, "evaluations": budget.as_dict() if isinstance(budget, Budget) else budget,
           "wall_s": wall_s, "hypervolume": hypervolume(front_ratios(kept)), "reference_point": list(REFERENCE_POINT)}
    if extra:
        out.update(extra)
    return out


def front_ratios(points) -> np.ndarray:
    """(n, 2) array of (BA / BA_pas, DTL / DTL_pas) of front points."""
    return np.array([[p["ratios"]["BA"], p["ratios"]["DTL"]] for p in points]).reshape(-1, 2)


def hypervolume(ratios, reference=REFERENCE_POINT) -> float:
    """Hypervolume of (BA/BA_pas, DTL/DTL_pas) points against ``reference`` (minimisation).

    Exact 2-D computation by ``moocore.hypervolume``; points not strictly better than the
    reference in both objectives add nothing.

    >>> hypervolume([[1, 3], [2, 2], [3, 1]], reference=(4, 4))
    6.0
    """
    import moocore

    P = np.asarray(ratios, dtype=float).reshape(-1, 2)
    ref = np.asarray(reference, dtype=float)
    P = P[np.all(np.isfinite(P), axis=1) & np.all(P < ref, axis=1)]
    if not len(P):
        return 0.0
    return float(moocore.hypervolume(P, ref=ref))


# -------------------------------------------------------------------------------------------
# networks: epsilon-constraint with IPOPT
# -------------------------------------------------------------------------------------------
def _hints(pp: ParetoProblem, hints) -> list[np.ndarray]:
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
                  hints=None, progress=None) -> dict:
    """The epsilon-constraint front of one network (see the module docstring).

    Parameters
    ----------
    pp : ParetoProblem
        From :func:`formulations.pareto.pareto_problem`.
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
    prot = _Protector(client, budget)
    base = pp.baseline()

    def adapter(s):
        return ScalarisedProblem(label, s)

    def solve(problem, x0, s=seed):
        r = spent.add(_ipopt(problem, x0, budget, s))
        tick()
        return r

    # 1. anchors
    anchors = {}
    for k, obj in enumerate(OBJECTIVES):
        prob = adapter(pp.anchor(obj))
        prot.submit(obj, prob, _sobol(prob, anchor_starts, seed + 1000 + k), seed + 1000 + k)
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
        extra = {"infeasible": note, "least_SWS_ratio": least,
                 "closest": None if closest is None else _point(pp, closest.x, None, closest.status, "ipopt",
                                                                closest.seed, "closest to feasible"),
                 "settings": {"points": points, "n_starts": n_starts, "anchor_starts": anchor_starts,
                              "budget": budget, "seed": seed}}
        return _finish(pp, [], None, "eps-constraint/ipopt", spent, time.perf_counter() - t0, extra)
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
    n_pilot = pilot if pilot is not None else max(6, points // 3)
    pilot_eps = np.linspace(ba_lo, ba_hi, max(n_pilot, 2))
    pilot_res = eps_solve_sweep(pilot_eps, best["DTL"].x, "pilot")
    pilot_pts = [(pp.rms(r.x)["BA"], r.f * base["DTL"]) for r in pilot_res.values() if r.feasible]
    pilot_pts += [(f[1]["BA"], f[1]["DTL"]) for f in found[:2]]
    pb = np.array(pilot_pts)
    keep = nondominated(pb)
    paper_eps = base["BA"] if ba_lo < base["BA"] < ba_hi else None
    grid = eps_grid(pb[keep, 0], pb[keep, 1], points, snap_to=paper_eps)
    grid[0], grid[-1] = ba_lo, ba_hi

    # 3. protection on Dask, meanwhile the final sweep
    problems = {float(e): adapter(pp.epsilon(float(e))) for e in grid}
    for i, (e, prob) in enumerate(problems.items()):
        prot.submit(e, prob, _sobol(prob, n_starts, seed + i), seed + i)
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

    pts = [_point(pp, r.x, e, r.status, r.solver or "ipopt", r.seed, r.info.get("origin", "sweep"))
           for e, r in sorted(chosen.items())]
    anchor_pts = {obj: _point(pp, best[obj].x, None, best[obj].status, "ipopt", best[obj].seed, f"anchor {obj}")
                  for obj in OBJECTIVES}
    return _finish(pp, pts, paper_eps, "eps-constraint/ipopt", spent, time.perf_counter() - t0,
                   {"anchors": anchor_pts, "eps_grid": [float(e) for e in sorted(problems)],
                    "settings": {"points": points, "n_starts": n_starts, "anchor_starts": anchor_starts,
                                 "budget": budget, "pilot": n_pilot, "seed": seed,
                                 "dask": client is not None, "ipopt": dict(IPOPT_OPTIONS)}})


# -------------------------------------------------------------------------------------------
# the conventional suspension: exact 1-D
# -------------------------------------------------------------------------------------------
class PassiveCurve:
    """Exact scalarised solutions of the 1-D conventional problem (log10 c)."""

    def __init__(self, pp: ParetoProblem, n_grid: int = PASSIVE_GRID):
        if not pp.passive:
            raise ValueError("PassiveCurve needs the conventional suspension (network=None)")
        self.pp, self.base = pp, pp.baseline()
        self.grid = np.linspace(pp.lower[0], pp.upper[0], n_grid)
        self.n_evals = 0
        self.R = np.array([self._rms_row(x) for x in self.grid])

    def _rms_row(self, x) -> np.ndarray:
        self.n_evals += 1
        r = self.pp.rms([x])
        return np.full(3, np.nan) if r is None else np.array([r[k] for k in OUTPUTS])

    def _violation(self, row, eps):
        """max over constraints, ratio units (<= 0 feasible); +inf where not stable."""
        if not np.all(np.isfinite(row)):
            return np.inf
        v = row[1] / self.base["SWS"] - 1.0
        if eps is not None:
            v = max(v, (row[0] - eps) / self.base["BA"])
        return v

    def solve(self, objective: str, eps: float | None = None) -> float | None:
        """Exact argmin (log10 c) of ``objective`` s.t. SWS <= SWS_pas [and BA <= eps]; None if infeasible."""
        from scipy.optimize import brentq, minimize_scalar

        j = {"BA": 0, "DTL": 2}[objective]
        viol = np.array([self._violation(r, eps) for r in self.R])
        vals = np.where(viol <= 0, self.R[:, j], np.inf)
        cands = []
        if np.isfinite(vals).any():
            i = int(np.argmin(vals))
            cands.append(self.grid[i])
            lo_b, hi_b = self.grid[max(i - 1, 0)], self.grid[min(i + 1, len(self.grid) - 1)]
            for jn in (i - 1, i + 1):
                if 0 <= jn < len(self.grid) and viol[jn] > 0:
                    h = lambda x: min(self._violation(self._rms_row(x), eps), 1e6)  # noqa: E731
                    xb = brentq(h, self.grid[i], self.grid[jn], xtol=1e-13, rtol=1e-14)
                    # step back into the feasible side until the arbiter agrees
                    for _ in range(60):
                        if h(xb) <= 0:
                            break
                        xb += 1e-13 * (self.grid[i] - self.grid[jn]) / abs(self.grid[i] - self.grid[jn])
                    cands.append(xb)
                    if jn < i:
                        lo_b = xb
                    else:
                        hi_b = xb
            if hi_b > lo_b:
                def fun(x):
                    row = self._rms_row(x)
                    v = self._violation(row, eps)
                    return row[j] if v <= 0 else self.R[i, j] * (1 + 1e3 * min(v, 1.0)) + 1.0

                res = minimize_scalar(fun, bounds=(lo_b, hi_b), method="bounded",
                                      options={"xatol": 1e-12, "maxiter": 200})
                cands.append(float(res.x))
        if eps is not None:     # the least-BA damper is feasible for every eps >= its BA
            x_ba = self.least_ba()
            if x_ba is not None:
                cands.append(x_ba)
        best, best_v = None, np.inf
        for x in cands:
            row = self._rms_row(x)
            if self._violation(row, eps) <= 0 and row[j] < best_v:
                best, best_v = float(x), row[j]
        return best

    def least_ba(self) -> float | None:
        """log10 c of the least-BA feasible damper (cached)."""
        if not hasattr(self, "_least_ba"):
            self._least_ba = self.solve("BA")
        return self._least_ba

    def dtl_at(self, ba: float) -> float | None:
        """The least DTL (N) any feasible damper reaches with BA <= ``ba``; None if none does."""
        x = self.solve("DTL", ba)
        return None if x is None else float(self.pp.rms([x])["DTL"])


def passive_front(pp: ParetoProblem, points: int = DEFAULTS["points"], n_grid: int = PASSIVE_GRID,
                  progress=None, curve: PassiveCurve | None = None) -> dict:
    """The exact conventional front (sweeping c): eps-constraint in 1-D (module docstring)."""
    if points < 2:
        raise ValueError(f"a front needs at least 2 points, got {points}")
    t0 = time.perf_counter()
    curve = curve or PassiveCurve(pp, n_grid)
    n0 = curve.n_evals
    base = pp.baseline()
    x_ba, x_dtl = curve.least_ba(), curve.solve("DTL")
    if x_ba is None or x_dtl is None:
        raise ValueError("no damper in the range meets SWS <= SWS_pas")
    ba_lo, ba_hi = pp.rms([x_ba])["BA"], pp.rms([x_dtl])["BA"]
    ok = np.array([curve._violation(r, None) <= 0 for r in curve.R])
    pts_grid = curve.R[ok][:, [0, 2]]
    nd = nondominated(pts_grid)
    paper_eps = base["BA"] if ba_lo < base["BA"] < ba_hi else None
    pilot = np.vstack([pts_grid[nd], [[ba_lo, pp.rms([x_ba])["DTL"]], [ba_hi, pp.rms([x_dtl])["DTL"]]]])
    pilot = pilot[(pilot[:, 0] >= ba_lo) & (pilot[:, 0] <= ba_hi)]
    grid = eps_grid(pilot[:, 0], pilot[:, 1], points, snap_to=paper_eps)
    grid[0], grid[-1] = ba_lo, ba_hi
    pts = []
    for e in grid:
        x = x_ba if e == ba_lo else curve.solve("DTL", float(e))
        if x is None:
            x = x_ba
        pts.append(_point(pp, [x], float(e), "exact-1d", "grid+brent", None, "exact-1d"))
        if progress is not None:
            progress.update(1)
    out = _finish(pp, pts, paper_eps, "exact-1d", {"solves": len(grid), "n_evals": curve.n_evals - n0,
                                                   "n_grad_evals": 0, "n_hess_evals": 0,
                                                   "total": curve.n_evals - n0},
                  time.perf_counter() - t0,
                  {"eps_grid": [float(e) for e in grid], "settings": {"points": points, "n_grid": len(curve.grid)},
                   "baseline_point": _point(pp, [math.log10(pp.table2.baseline_damping_Ns_per_m)], None,
                                            "baseline", "-", None, "baseline c_pas")})
    out["monotone"] = is_monotone(out["points"])
    return out


def is_monotone(points) -> bool:
    """BA strictly increasing and DTL strictly decreasing along the points (as sorted by BA)."""
    ba = np.array([p["rms"]["BA"] for p in points])
    dtl = np.array([p["rms"]["DTL"] for p in points])
    return bool(np.all(np.diff(ba) > 0) and np.all(np.diff(dtl) < 0))


# -------------------------------------------------------------------------------------------
# quality against the conventional front
# -------------------------------------------------------------------------------------------
def dominance(front: dict, curve: PassiveCurve, conventional: dict) -> dict:
    """The part of ``front`` that dominates the conventional front, and DTL reductions at equal BA.

    With DTL_conv(b) the exact least DTL of a feasible damper with BA <= b (1-D solve) and
    [BA_c_lo, BA_c_hi] the BA range of the conventional front, a point p dominates some
    conventional point iff BA_p <= BA_c_hi and DTL_p < DTL_conv(max(BA_p, BA_c_lo)); its margin
    is DTL_conv(max(BA_p, BA_c_lo)) - DTL_p. ``ba_range`` runs from the first to the last
    dominating point, each end moved to where the margin, interpolated linearly to the
    neighbouring point, changes sign (and capped at BA_c_hi). The DTL reduction at equal BA,
    ``DTL_conv(BA_p) - DTL_p``, is given for points inside the conventional BA range (N and %).
    """
    pts = front["points"]
    cb = [p["rms"]["BA"] for p in conventional["points"]]
    c_lo, c_hi = min(cb), max(cb)
    ba = np.array([p["rms"]["BA"] for p in pts], dtype=float)
    dtl = np.array([p["rms"]["DTL"] for p in pts], dtype=float)
    conv = np.array([np.nan if b > c_hi else (curve.dtl_at(max(b, c_lo)) or np.nan) for b in ba])
    margin = np.where(np.isfinite(conv), conv - dtl, -np.inf)
    dom = margin > DOMINANCE_RTOL * np.where(np.isfinite(conv), conv, 0.0)
    for i, p in enumerate(pts):
        inside = c_lo <= ba[i] <= c_hi and np.isfinite(conv[i])
        p["dominates_conventional"] = bool(dom[i])
        p["dtl_reduction_N"] = float(margin[i]) if inside else None
        p["dtl_reduction_pct"] = float(100 * margin[i] / conv[i]) if inside else None
    out = {"conventional_BA_range": [c_lo, c_hi], "ba_range": None, "n_dominating": int(dom.sum()),
           "contiguous": None, "max_dtl_reduction_N": None, "max_dtl_reduction_pct": None, "at_BA": None,
           "reaches_below_conventional_BA": bool(len(ba)) and bool(ba.min() < c_lo)}
    idx = np.flatnonzero(dom)
    if len(idx):
        def end(i, j):
            """BA where the margin changes sign between dominating point i and its neighbour j."""
            if not (0 <= j < len(pts)):
                return ba[i]
            if not np.isfinite(margin[j]):     # j lies beyond the conventional range
                if ba[j] <= c_hi:
                    return ba[i]
                # front interpolated at BA_c_hi against the conventional end point
                d_hi = np.interp(c_hi, [ba[i], ba[j]], [dtl[i], dtl[j]])
                return c_hi if d_hi < (curve.dtl_at(c_hi) or -np.inf) else ba[i]
            t = margin[i] / (margin[i] - margin[j])
            return float(ba[i] + t * (ba[j] - ba[i]))

        lo, hi = end(idx[0], idx[0] - 1), end(idx[-1], idx[-1] + 1)
        out["ba_range"] = [float(lo), float(min(hi, c_hi))]
        out["contiguous"] = bool(np.all(np.diff(idx) == 1))
        inside = [i for i in idx if pts[i]["dtl_reduction_N"] is not None]
        if inside:
            k = max(inside, key=lambda i: margin[i])
            out.update(max_dtl_reduction_N=float(margin[k]), max_dtl_reduction_pct=float(100 * margin[k] / conv[k]),
                       at_BA=float(ba[k]))
    pp_pt = front.get("paper_point")
    if pp_pt:
        d = curve.dtl_at(pp_pt["rms"]["BA"])
        out["at_BA_pas"] = {"BA": pp_pt["rms"]["BA"], "DTL": pp_pt["rms"]["DTL"], "DTL_conventional": d,
                            "reduction_N": None if d is None else d - pp_pt["rms"]["DTL"],
                            "reduction_pct": None if d is None else 100 * (d - pp_pt["rms"]["DTL"]) / d}
    return out


# -------------------------------------------------------------------------------------------
# peer: NSGA-II
# -------------------------------------------------------------------------------------------
def nsga2_front(pp: ParetoProblem, n_evals: int, pop_size: int = DEFAULTS["points"], seed: int = 0,
                progress=None) -> dict:
    """pymoo NSGA-II on (BA/BA_pas, DTL/DTL_pas) s.t. SWS <= SWS_pas, ``n_evals`` evaluations."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    t0 = time.perf_counter()
    BIG = 1e6

    class _P(Problem):
        def __init__(self):
            super().__init__(n_var=len(pp.names), n_obj=2, n_ieq_constr=1, xl=pp.lower, xu=pp.upper)

        def _evaluate(self, X, out, *args, **kwargs):
            F, G = np.full((len(X), 2), BIG), np.full((len(X), 1), BIG)
            for i, x in enumerate(X):
                r = pp.evaluate(x)
                if r is not None:
                    F[i], G[i] = r
            out["F"], out["G"] = F, G
            if progress is not None:
                progress.update(len(X))

    res = minimize(_P(), NSGA2(pop_size=pop_size), ("n_eval", int(n_evals)), seed=seed, verbose=False)
    n_done = int(res.algorithm.evaluator.n_eval)
    X = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, len(pp.names)))
    pts = [_point(pp, x, None, "nsga2", "nsga2", seed, "nsga2") for x in X]
    return _finish(pp, pts, None, "nsga2", {"solves": 1, "n_evals": n_done, "n_grad_evals": 0, "n_hess_evals": 0,
                                            "total": n_done},
                   time.perf_counter() - t0, {"settings": {"pop_size": pop_size, "n_evals": int(n_evals),
                                                           "seed": seed}})


# -------------------------------------------------------------------------------------------
# drivers
# -------------------------------------------------------------------------------------------
def _preset_hints(pp: ParetoProblem, network) -> list:
    """Anchor hints: the paper's Table 2 values (presets) and the box centre."""
    hints = [0.5 * (pp.lower + pp.upper)]
    if network in paper.TABLE2_SI:
        v = paper.TABLE2_SI[network]
        hints.append(np.log10([v[n] for n in pp.names]))
    return hints


def _bar(total, desc, progress):
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="solve", file=sys.stderr, disable=not progress, leave=False)


def compute_front(network: str | None, points: int = DEFAULTS["points"], speed: float = 20.0,
                  noise_intensity=None, baseline_damping=None, client=None, n_starts: int = DEFAULTS["n_starts"],
                  seed: int = 0, progress: bool = True, budget: int = DEFAULTS["budget"],
                  anchor_starts: int = DEFAULTS["anchor_starts"]) -> dict:
    """Front of one network (preset or netlist text) or, with ``network=None``, the conventional one."""
    pp = pareto_problem(network, speed, noise_intensity, baseline_damping)
    if network is None:
        with contextlib.closing(_bar(points, "Z0", progress)) as bar:
            return passive_front(pp, points, progress=bar)
    total = (len(_preset_hints(pp, network)) + anchor_starts) * 2 + max(6, points // 3) + points * (1 + n_starts)
    with contextlib.closing(_bar(total, str(network)[:20], progress)) as bar:
        return network_front(pp, points, client, n_starts, anchor_starts, budget, seed,
                             hints=_preset_hints(pp, network), progress=bar)


def analyse(fronts: dict, curve: PassiveCurve) -> dict:
    """Dominance of every network front over the conventional one (``fronts["Z0"]``)."""
    conv = fronts["Z0"]
    return {name: dominance(f, curve, conv) for name, f in fronts.items() if name != "Z0"}


def run_fronts(networks, points=DEFAULTS["points"], speed=20.0, noise_intensity=None, baseline_damping=None,
               n_starts=DEFAULTS["n_starts"], seed=0, progress=True, scheduler=None,
               budget=DEFAULTS["budget"], anchor_starts=DEFAULTS["anchor_starts"]) -> dict:
    """Fronts of ``networks`` (preset names or netlists) plus the conventional one, and their quality.

    One Dask cluster (``scheduler``, see :func:`dask_client`) serves all networks. Returns
    ``{"fronts": {"Z0": ..., name: ...}, "wall_s", "cluster_startup_s", "reference_point", "speed_m_s"}``;
    every network front carries ``dominance`` against the conventional one.
    """
    from tqdm import tqdm

    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise ValueError(f"--points must be an integer >= 2, got {points!r}")
    t0 = time.perf_counter()
    nets = [n for n in networks if n is not None]
    pp0 = pareto_problem(None, speed, noise_intensity, baseline_damping)
    for n in nets:      # bad netlists fail here, before any cluster starts
        pareto_problem(n, speed, noise_intensity, baseline_damping)
    with contextlib.closing(tqdm(total=len(nets) + 1, desc="pareto", unit="front", file=sys.stderr,
                                 disable=not progress)) as bar:
        bar.set_postfix_str("Z0")
        curve = PassiveCurve(pp0)
        fronts = {"Z0": passive_front(pp0, points, curve=curve)}
        bar.update(1)
        t_c = 0.0
        if nets:
            with dask_client(scheduler) as client:
                t_c = time.perf_counter() - t0
                for n in nets:
                    bar.set_postfix_str(str(n)[:24])
                    fronts[n] = compute_front(n, points, speed, noise_intensity, baseline_damping, client,
                                              n_starts, seed, progress, budget, anchor_starts)
                    bar.update(1)
    dom = analyse(fronts, curve)
    for name, d in dom.items():
        fronts[name]["dominance"] = d
    return {"fronts": fronts, "wall_s": time.perf_counter() - t0, "cluster_startup_s": t_c,
            "reference_point": list(REFERENCE_POINT), "speed_m_s": speed}


def summary_rows(run: dict) -> list[dict]:
    rows = []
    for name, f in run["fronts"].items():
        d = f.get("dominance") or {}
        pp_ = f.get("paper_point") or {}
        rows.append({
            "network": name, "netlist": f.get("netlist"), "method": f["method"], "points": len(f["points"]),
            "hypervolume": f["hypervolume"],
            "BA_min": min((p["rms"]["BA"] for p in f["points"]), default=None),
            "DTL_min": min((p["rms"]["DTL"] for p in f["points"]), default=None),
            "table2_BA": (pp_.get("rms") or {}).get("BA"), "table2_DTL": (pp_.get("rms") or {}).get("DTL"),
            "dominates_BA_lo": (d.get("ba_range") or [None, None])[0],
            "dominates_BA_hi": (d.get("ba_range") or [None, None])[1],
            "max_dtl_reduction_N": d.get("max_dtl_reduction_N"),
            "max_dtl_reduction_pct": d.get("max_dtl_reduction_pct"),
            "reduction_at_BA_pas_pct": (d.get("at_BA_pas") or {}).get("reduction_pct"),
            "evaluations": f["evaluations"]["total"], "wall_s": f["wall_s"],
        })
    return rows


def markdown(run: dict) -> str:
    ref = run["reference_point"]
    lines = [f"Fronts at {run['speed_m_s']:g} m/s: minimise RMS BA and RMS DTL subject to SWS <= SWS_pas and the "
             f"element box. Hypervolume in (BA/BA_pas, DTL/DTL_pas) against the reference ({ref[0]:g}, {ref[1]:g}). "
             "'dominates Z0 front' is the BA range where the network's front lies below the exact conventional "
             "front; 'max DTL cut' is the largest DTL reduction at equal BA; 'at BA_pas' the reduction at the "
             "paper's comfort limit (our Table 2 point against the best damper with the same BA).", "",
             "| front | points | hypervolume | BA range (m/s^2) | DTL min (N) | dominates Z0 front, BA (m/s^2) "
             "| max DTL cut | at BA_pas | evaluations | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in summary_rows(run):
        f = run["fronts"][r["network"]]
        bas = [p["rms"]["BA"] for p in f["points"]]
        rng = f"{min(bas):.4f}-{max(bas):.4f}" if bas else "-"
        dom = (f"{r['dominates_BA_lo']:.4f}-{r['dominates_BA_hi']:.4f}" if r["dominates_BA_lo"] is not None
               else ("-" if r["network"] == "Z0" else "none"))
        cut = (f"{r['max_dtl_reduction_N']:.1f} N ({r['max_dtl_reduction_pct']:.1f}%)"
               if r["max_dtl_reduction_N"] is not None else "-")
        at = f"{r['reduction_at_BA_pas_pct']:.2f}%" if r["reduction_at_BA_pas_pct"] is not None else "-"
        lines.append(f"| {r['network']} | {r['points']} | {r['hypervolume']:.5f} | {rng} | "
                     f"{(r['DTL_min'] or float('nan')):.1f} | {dom} | {cut} | {at} | {r['evaluations']} | "
                     f"{r['wall_s']:.1f} |")
    notes = [f"* {name}: {f['infeasible']}." for name, f in run["fronts"].items() if f.get("infeasible")]
    if notes:
        lines += ["", "Networks without a front (no element values found in the box meet SWS <= SWS_pas):", *notes]
    return "\n".join(lines)


# -------------------------------------------------------------------------------------------
# output files
# -------------------------------------------------------------------------------------------
PROVENANCE_FIELDS = ("network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m",
                     "motor_constant", "solver", "seed")


def write_csv(path, fronts: dict) -> Path:
    """One row per front point: provenance, eps, RMS, ratios, element values, flags."""
    names = []
    for f in fronts.values():
        for n in f["names"]:
            if n not in names:
                names.append(n)
    cols = list(PROVENANCE_FIELDS) + ["method", "origin", "status", "feasible", "eps_BA", "BA_m_s2", "SWS_m",
                                      "DTL_N", "BA_ratio", "SWS_ratio", "DTL_ratio", "paper_problem",
                                      "dominates_conventional", "dtl_reduction_N"] + [f"{n}_SI" for n in names]
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for f in fronts.values():
            for p in f["points"]:
                row = [p.get(k) for k in PROVENANCE_FIELDS] + [
                    f["method"], p["origin"], p["status"], p["feasible"], p["eps_BA"], p["rms"]["BA"],
                    p["rms"]["SWS"], p["rms"]["DTL"], p["ratios"]["BA"], p["ratios"]["SWS"], p["ratios"]["DTL"],
                    p["paper_problem"], p.get("dominates_conventional"), p.get("dtl_reduction_N")]
                row += [p["values"].get(n) for n in names]
                w.writerow(["" if v is None else v for v in row])
    return path


def plot(path, fronts: dict, speed: float, title: str | None = None) -> Path:
    """Left: fronts in BA-DTL axes (SI) with the conventional front, Z0, the paper's printed (Table 3)
    and our Table 2 points. Right: DTL reduction of each network front against the conventional
    front at equal BA."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    nets = [n for n in fronts if n != "Z0"]
    has_right = any(f.get("dominance") for f in fronts.values())
    fig, axes = plt.subplots(1, 2 if has_right else 1, figsize=(14.5 if has_right else 8.5, 6.2),
                             gridspec_kw={"width_ratios": [1.35, 1]} if has_right else None, squeeze=False)
    ax, ax2 = axes[0][0], (axes[0][1] if has_right else None)
    colours = plt.get_cmap("tab10")
    printed = PRINTED.get(float(speed), {})
    handles = []
    for k, name in enumerate(nets):
        f, c = fronts[name], colours(k % 10)
        P = np.array([[p["rms"]["BA"], p["rms"]["DTL"]] for p in f["points"]]).reshape(-1, 2)
        short = name if len(name) <= 14 else "netlist"
        style = "--" if f["method"] == "nsga2" else "-"
        if len(P):
            ax.plot(P[:, 0], P[:, 1], style, marker="o", ms=3, lw=1.2, color=c)
            handles.append(Line2D([], [], color=c, ls=style, marker="o", ms=3,
                                  label=f"{short} ({f['method']}), HV {f['hypervolume']:.4f}"))
        else:
            handles.append(Line2D([], [], color=c, ls="", marker="x", label=f"{short}: no feasible front"))
        if f.get("paper_point"):
            q = f["paper_point"]["rms"]
            ax.plot(q["BA"], q["DTL"], "*", ms=13, color=c, mec="k", mew=0.6)
        base_name = name.split(" ")[0]
        if base_name in printed and f["method"] != "nsga2":
            ax.plot(printed[base_name]["BA"], printed[base_name]["DTL"], "X", ms=9, color=c, mec="k", mew=0.6)
        if ax2 is not None and f.get("dominance"):
            R = [(p["rms"]["BA"], p["dtl_reduction_N"]) for p in f["points"] if p.get("dtl_reduction_N") is not None]
            if R:
                R = np.array(R)
                ax2.plot(R[:, 0], R[:, 1], style, marker="o", ms=3, lw=1.2, color=c, label=short)
    if "Z0" in fronts:
        f = fronts["Z0"]
        P = np.array([[p["rms"]["BA"], p["rms"]["DTL"]] for p in f["points"]])
        ax.plot(P[:, 0], P[:, 1], "-", color="k", lw=2.2)
        handles.append(Line2D([], [], color="k", lw=2.2, label=f"conventional front (sweep c), HV "
                                                                 f"{f['hypervolume']:.4f}"))
        b = f["baseline_rms"]
        ax.plot(b["BA"], b["DTL"], "s", color="k", ms=7, mfc="w")
        handles.append(Line2D([], [], ls="", marker="s", color="k", mfc="w",
                              label=f"Z0, c_pas = {f['baseline_damping_Ns_per_m']:g} N s/m"))
        if f.get("paper_point"):
            q = f["paper_point"]["rms"]
            ax.plot(q["BA"], q["DTL"], "*", ms=13, color="k")
            c_best = f["paper_point"]["values"]["c"]
            handles.append(Line2D([], [], ls="", marker="*", ms=12, color="k",
                                  label=f"best damper for the Table 2 problem, c = {c_best:.0f} N s/m"))
        if "Z0" in printed:
            ax.plot(printed["Z0"]["BA"], printed["Z0"]["DTL"], "X", ms=9, color="k", mfc="w")
        ax.axvline(b["BA"], color="0.6", ls=":", lw=1)
    handles += [Line2D([], [], ls="", marker="*", ms=12, color="0.6", mec="k",
                       label="ours: Table 2 problem (eps = BA_pas)"),
                Line2D([], [], ls="", marker="X", ms=9, color="0.6", mec="k", label="paper's Table 3 (printed RMS)")]
    ax.legend(handles=handles, fontsize=7.5, loc="upper right", ncol=1 if len(handles) < 10 else 2)
    ax.set_xlabel("RMS body acceleration BA (m/s$^2$)")
    ax.set_ylabel("RMS dynamic tyre load DTL (N)")
    ax.set_title(title or f"Comfort vs tyre load at {speed:g} m/s, SWS <= SWS_pas (dotted: BA_pas)", fontsize=10)
    ax.grid(True, alpha=0.3)
    if ax2 is not None:
        ax2.axhline(0.0, color="k", lw=1)
        if "Z0" in fronts:
            ax2.axvline(fronts["Z0"]["baseline_rms"]["BA"], color="0.6", ls=":", lw=1)
        ax2.set_xlabel("RMS body acceleration BA (m/s$^2$)")
        ax2.set_ylabel("DTL reduction against the conventional front at equal BA (N)")
        ax2.set_title("Where the networks beat the best damper (above 0)", fontsize=10)
        ax2.grid(True, alpha=0.3)
        if ax2.get_legend_handles_labels()[0]:
            ax2.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_outputs(out_dir, run: dict, stem: str, title=None) -> dict:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": write_csv(out / f"{stem}.csv", run["fronts"]),
             "png": plot(out / f"{stem}.png", run["fronts"], run["speed_m_s"], title),
             "json": out / f"{stem}.json", "summary": out / f"{stem}_summary.md"}
    files["summary"].write_text(markdown(run) + "\n")
    files["json"].write_text(json.dumps(jsonable(run), indent=1))
    return {k: str(v) for k, v in files.items()}


def all_fronts(out_dir, points: int = DEFAULTS["points"], speed: float = 20.0, noise_intensity=None,
               baseline_damping=None, n_starts: int = DEFAULTS["n_starts"], seed: int = 0, progress: bool = True,
               scheduler=None, networks=NETWORKS, run: dict | None = None) -> dict:
    """All nine networks and the conventional front in one run and one figure (the study's entry point).

    Writes ``pareto_all.{csv,png,json}`` and ``pareto_all_summary.md`` to ``out_dir`` and returns a
    JSON-able summary: ``markdown``, ``figures`` (paths relative to the parent of ``out_dir``,
    where the study report lives), ``files``, per-front ``summary`` rows, ``hypervolume`` per front,
    ``wall_s``. ``run`` (from :func:`run_fronts`) skips the computation.
    """
    networks = list(networks)
    bad = [n for n in networks if n not in PRESETS]
    if bad:
        raise ValueError(f"unknown preset(s) {', '.join(bad)}; known: {', '.join(PRESETS)}")
    if run is None:
        run = run_fronts(networks, points, speed, noise_intensity, baseline_damping, n_starts, seed, progress,
                         scheduler)
    files = write_outputs(out_dir, run, "pareto_all", f"Comfort vs tyre load, all networks, {speed:g} m/s "
                                                     "(SWS <= SWS_pas; dotted: BA_pas)")
    out = Path(out_dir)
    rel = os.path.relpath(files["png"], out.parent)
    return jsonable({"markdown": markdown(run), "figures": {"Pareto fronts, all networks": rel},
                     "files": files, "summary": summary_rows(run),
                     "hypervolume": {k: f["hypervolume"] for k, f in run["fronts"].items()},
                     "wall_s": run["wall_s"], "cluster_startup_s": run["cluster_startup_s"],
                     "reference_point": list(REFERENCE_POINT), "speed_m_s": speed, "points": points})
