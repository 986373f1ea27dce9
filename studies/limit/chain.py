"""One chain of limit fronts (passive: the positive-real admittances; active: any stable one), degree by
degree, on Dask: anchors, the shared BA grid, the epsilon-constraint points, repair and refinement.

Every solve is a :func:`~studies.limit.solve.solve_start` task checkpointed in the run's store; the
starts of a batch depend only on stored results, so a resumed run rebuilds the same batches and
finds them solved. The steps, for a degree n and each branch of the form:

* **anchors** ``min BA`` and ``min DTL`` s.t. SWS <= SWS_pas, from ``anchor_starts`` random points,
  the retuned damper (n = 0), the bound's optimum of degree n (where given), the anchors of degree
  n-1 padded (exactly and nudged) and, for the active chain, the passive anchor; the best of each is
  polished;
* **points** ``min DTL`` s.t. BA <= eps for each eps of the grid strictly between the anchors' BA:
  from the front point of degree n-1 at the same eps padded (exactly: the front of degree n is
  then never above the one of degree n-1; and nudged), the design of every network of n reactive
  elements at the same eps put into the form (:func:`formulations.bound.embed.network_point`), and
  ``starts`` random points. At the Table 2 eps (BA_pas) the passive chain adds the bound's optimum of
  degree n (:mod:`.seeds`: a feasible start there, so the point is never above the bound's J), or,
  without one, ``table2_starts`` random points. The active chain starts each eps from the passive
  point of the same degree, branch and eps, exactly in the active form (:func:`formulations.bound.form.to_active`;
  the active box holds the passive one's image, so the active front is never above the passive one),
  instead of random points; random points only where the passive front has no point;
* **sweep** from the DTL end down, each eps warm-started from its neighbour's best;
* **repair** each eps from any solution found (any eps, any start) that is feasible there and better;
* **polish** the best of the branches at IPOPT's tight tolerance;
* **refine** where a point of the front below (degree n-1, the passive front for the active chain) or
  of a network of n reactive elements is not weakly dominated by the front (within
  :data:`~studies.limit.settings.RTOL`): the limit solve missed its optimum there, so it is solved
  again at that point's eps (or, for an anchor, at its BA: a new eps, which the higher degrees
  inherit), started from that point's design -- a network's admittance put into the form
  (:func:`formulations.bound.embed.network_point`).
"""
from __future__ import annotations

import zlib

import numpy as np

from formulations.bound import BRANCHES, BoundSpec, bound_problem, branches
from formulations.problems.pareto import OBJECTIVES

from ..bound.engine import NUDGE
from ..bound.record import digest
from .record import eps_key, solve_key
from .settings import REFINE_ROUNDS, REPAIR_RTOL, RTOL
from .solve import EXPLORE_TOL, POLISH_TOL, network_digest

POLISH = "polish"


def dominated(q, points, rtol: float = RTOL) -> bool:
    """(BA, DTL) ``q`` is weakly dominated by one of ``points`` within the relative tolerance.

    >>> dominated((1.0, 2.0), [(0.9, 2.0000001)], rtol=1e-6), dominated((1.0, 2.0), [(1.1, 1.0)])
    (True, False)
    """
    return any(b <= q[0] * (1 + rtol) and d <= q[1] * (1 + rtol) for b, d in points)


def padding_sources(spec: BoundSpec) -> list[str]:
    """Branches of degree n-1 that pad into ``spec`` (proper -> both, improper -> improper)."""
    n = spec.degree - 1
    if n < 0:
        return []
    return [b for b in branches(n) if b == "proper" or spec.improper]


class Chain:
    """The fronts of one chain, built degree by degree by :meth:`run_degree` (see the module notes).

    ``engine`` supplies ``batch(jobs) -> [LimitSolve]`` (the store and the task runner), the
    settings and the operating point.
    """

    def __init__(self, engine, active: bool, passive: "Chain | None" = None, seeds: dict | None = None):
        self.e, self.active, self.passive = engine, active, passive
        self.seeds = {} if active else dict(seeds or {})  # degree -> BoundSeed (passive chain)
        self.anchor: dict[tuple, object] = {}       # (n, branch, objective) -> best LimitSolve
        self.chosen: dict[tuple, object] = {}       # (n, branch, eps_key) -> best LimitSolve
        self.eps: dict[int, list[float]] = {}       # n -> the eps solved at degree n
        self.found: dict[tuple, list] = {}          # (n, branch) -> feasible solutions of any eps
        self.extra: set[float] = set()              # refinement eps, for the degrees above
        self.refined: dict[int, int] = {}           # n -> eps added by refinement

    # -- bookkeeping ---------------------------------------------------------------------------
    def spec(self, n: int, branch: str) -> BoundSpec:
        return BoundSpec(n, branch, self.active)

    def job(self, spec, objective, eps, label, x0, tol=EXPLORE_TOL):
        s = self.e
        start_id = network_digest(*x0) if isinstance(x0, tuple) else digest(x0)
        key = solve_key(spec, objective, eps, label, s.seed, s.point, s.max_iter, tol, start_id)
        return key, (spec, s.point, objective, eps, label, x0, s.seed, s.max_iter, tol)

    def file(self, rec):
        """Keep a solved record: best per anchor and per eps, every feasible one as a repair source."""
        n, b = rec.spec.degree, rec.spec.branch
        if not (rec.feasible and rec.f is not None):
            return
        self.found.setdefault((n, b), []).append(rec)
        key = (n, b, rec.objective) if rec.eps_BA is None else (n, b, eps_key(rec.eps_BA))
        table = self.anchor if rec.eps_BA is None else self.chosen
        cur = table.get(key)
        if cur is None or rec.f < cur.f:
            table[key] = rec

    def run(self, jobs):
        for rec in self.e.batch(jobs):
            self.file(rec)

    def rng(self, n, branch, tag) -> np.random.Generator:
        return np.random.default_rng([self.e.seed, n, BRANCHES.index(branch), int(self.active),
                                      zlib.crc32(str(tag).encode())])

    def randoms(self, spec, k, tag):
        prob = bound_problem(spec, self.e.point)
        rng = self.rng(spec.degree, spec.branch, tag)
        return [(f"random{i}", np.asarray(prob.random_start(rng), float)) for i in range(k)]

    def padded(self, spec, rec, label, nudge: bool = True):
        """``rec`` (of a smaller or passive spec) padded into ``spec``: exactly, and (``nudge``) nudged."""
        prob = bound_problem(spec, self.e.point)
        x = np.asarray(prob.pad(np.asarray(rec.x, float), rec.spec), float)
        out = [(label, x)]
        # at the exact pad the new parameters are stationary (beta enters squared, a new state is
        # uncontrollable and unobservable): IPOPT needs a nudge to leave the smaller spec's optimum
        if nudge and spec != rec.spec:
            rng = self.rng(spec.degree, spec.branch, label + eps_key(rec.eps_BA))
            out.append((label + "~", np.clip(x + NUDGE * (1 + np.abs(x)) * rng.standard_normal(x.size),
                                             prob.lower, prob.upper)))
        return out

    def best_anchor(self, n, objective):
        recs = [self.anchor.get((n, b, objective)) for b in branches(n)]
        recs = [r for r in recs if r is not None]
        return min(recs, key=lambda r: r.f) if recs else None

    def best_at(self, n, eps):
        recs = [self.chosen.get((n, b, eps_key(eps))) for b in branches(n)]
        recs = [r for r in recs if r is not None]
        return min(recs, key=lambda r: r.f) if recs else None

    def range(self, n) -> tuple[float, float] | None:
        lo, hi = self.best_anchor(n, "BA"), self.best_anchor(n, "DTL")
        return None if lo is None or hi is None else (lo.ba, max(hi.ba, lo.ba))

    # -- anchors -------------------------------------------------------------------------------
    def anchors(self, n: int):
        s = self.e
        jobs = []
        for b in branches(n):
            spec = self.spec(n, b)
            prob = bound_problem(spec, s.point)
            for obj in OBJECTIVES:
                starts = self.randoms(spec, s.anchor_starts, f"anchor {obj}")
                if n == 0 and not self.active:
                    starts.append(("damper", np.asarray(prob.damper_start(s.z0.damping_Ns_per_m), float)))
                starts += self.seed_starts(spec)
                for src in padding_sources(spec):
                    rec = self.anchor.get((n - 1, src, obj))
                    if rec is not None:
                        starts += self.padded(spec, rec, f"pad:{src}")
                if self.active and self.passive is not None:
                    rec = self.passive.anchor.get((n, b, obj))
                    if rec is not None:
                        starts += self.padded(spec, rec, "passive")
                jobs += [self.job(spec, obj, None, lab, x0) for lab, x0 in starts]
        self.run(jobs)
        self.run([self.job(self.spec(n, b), obj, None, POLISH, np.asarray(r.x, float), POLISH_TOL)
                  for b in branches(n) for obj in OBJECTIVES if (r := self.anchor.get((n, b, obj))) is not None])

    # -- the epsilon-constraint points of one degree ---------------------------------------------
    def seed_starts(self, spec) -> list:
        """The bound's optimum of this degree, where it is of this branch (exactly: it is in this form)."""
        seed = self.seeds.get(spec.degree)
        return [("bound", np.asarray(seed.x, float))] if seed is not None and seed.spec == spec else []

    def is_table2(self, e) -> bool:
        return self.e.table2_eps is not None and eps_key(e) == eps_key(self.e.table2_eps)

    def point_starts(self, spec, e):
        """The independent starts of eps ``e``: padded from degree n-1, the bound's optimum (Table 2 eps),
        the passive point (active chain; random points only where there is none), random."""
        n, out = spec.degree, []
        for src in padding_sources(spec):
            rec = self.chosen.get((n - 1, src, eps_key(e))) or self.anchor.get((n - 1, src, "BA"))
            if rec is not None:
                out += self.padded(spec, rec, f"pad:{src}")
        k = self.e.starts
        if self.active and self.passive is not None:
            rec = self.passive.chosen.get((n, spec.branch, eps_key(e)))
            if rec is not None:
                # not stationary in the active form (no nudge needed), and kept if IPOPT does no better
                out += self.padded(spec, rec, "passive", nudge=False)
                k = 0
        elif self.is_table2(e):
            out += self.seed_starts(spec)
            if n not in self.seeds:
                k = max(k, self.e.table2_starts)
        out += self.randoms(spec, k, eps_key(e))
        return out

    def solve_points(self, n, eps_values):
        """Independent starts, the warm-started sweep, repair and polish at ``eps_values`` (degree n)."""
        eps_values = sorted(set(eps_values))
        if not eps_values:
            return
        jobs = [self.job(self.spec(n, b), "DTL", e, lab, x0) for e in eps_values for b in branches(n)
                for lab, x0 in self.point_starts(self.spec(n, b), e)]
        self.run(jobs)
        self.sweep(n, eps_values, "sweep")
        self.repair(n, eps_values)
        self.run([self.job(self.spec(n, r.spec.branch), "DTL", e, POLISH, np.asarray(r.x, float), POLISH_TOL)
                  for e in eps_values if (r := self.best_at(n, e)) is not None])

    def sweep(self, n, eps_values, label):
        """Down the eps values, each warm-started from the best so far at the one above (the first from
        the branch's least-DTL anchor)."""
        start = {b: self.anchor.get((n, b, "DTL")) for b in branches(n)}
        for e in sorted(eps_values, reverse=True):
            self.run([self.job(self.spec(n, b), "DTL", e, label, np.asarray(r.x, float))
                      for b, r in start.items() if r is not None])
            start = {b: self.chosen.get((n, b, eps_key(e))) or r for b, r in start.items()}

    def repair(self, n, eps_values):
        jobs = []
        for b in branches(n):
            found = self.found.get((n, b), [])
            for e in eps_values:
                cur = self.chosen.get((n, b, eps_key(e)))
                ok = [r for r in found if r.ba <= e * (1 - 1e-12)]
                if not ok:
                    continue
                src = min(ok, key=lambda r: r.dtl)
                if cur is None or src.dtl < cur.dtl * (1 - REPAIR_RTOL):
                    jobs.append(self.job(self.spec(n, b), "DTL", e, "repair", np.asarray(src.x, float)))
        self.run(jobs)

    def front_points(self, n) -> list:
        """The solved points of degree n (best of the branches per eps, and the anchors)."""
        recs = [self.best_at(n, e) for e in self.eps.get(n, [])]
        recs += [self.best_anchor(n, obj) for obj in OBJECTIVES]
        return [r for r in recs if r is not None]

    def run_degree(self, n: int, grid, others=()):
        """The front of degree n on ``grid`` (and the refinement eps of the degrees below).

        ``others`` are (BA, DTL, design, eps) of network points the front must dominate besides the
        front of degree n-1's (design: ``(netlist, values)``; eps: the BA bound they solved, or None).
        """
        span = self.range(n)
        if span is None:
            self.eps[n] = []
            return
        lo, hi = span
        eps_values = sorted(e for e in set(map(float, grid)) | self.extra if lo < e < hi)
        self.eps[n] = list(eps_values)
        self.solve_points(n, eps_values)
        self.refine(n, others)

    def refine(self, n, others):
        """Where a point below or of a network is not weakly dominated by the front: solve again at its
        eps (when the front has it), else at its BA (a new eps, which the degrees above inherit), or
        the least-BA anchor if it lies left of it, each started from that point's design."""
        self.refined[n] = 0
        for _ in range(REFINE_ROUNDS):
            pts = [(r.ba, r.dtl) for r in self.front_points(n)]
            cands = [(r.ba, r.dtl, r, r.eps_BA) for r in (self.front_points(n - 1) if n >= 1 else [])]
            if self.active and self.passive is not None:
                cands += [(r.ba, r.dtl, r, r.eps_BA) for r in self.passive.front_points(n)]
            cands += list(others)
            lo, known = self.range(n)[0], {eps_key(e) for e in self.eps[n]}
            todo = {}
            for ba, dtl, src, eps in cands:
                if not dominated((ba, dtl), pts):
                    e = float(eps) if eps is not None and eps_key(eps) in known else float(ba)
                    todo.setdefault(e, []).append(src)
            if not todo:
                return
            jobs = []
            for e, srcs in todo.items():
                objective, eps = ("BA", None) if e < lo else ("DTL", e)
                for b in branches(n):
                    spec = self.spec(n, b)
                    for k, src in enumerate(srcs):
                        jobs += [self.job(spec, objective, eps, f"refine:{lab}", x0)
                                 for lab, x0 in self.designs(spec, src, k)]
                    below = [r for x in self.eps[n] if x < e and (r := self.chosen.get((n, b, eps_key(x))))]
                    if eps is not None and below:
                        jobs.append(self.job(spec, "DTL", e, "refine:below", np.asarray(below[-1].x, float)))
            self.run(jobs)
            new = sorted(e for e in todo if e >= lo)
            self.run([self.job(self.spec(n, r.spec.branch), "DTL", e, POLISH, np.asarray(r.x, float), POLISH_TOL)
                      for e in new if (r := self.best_at(n, e)) is not None])
            self.run([self.job(self.spec(n, b), "BA", None, POLISH, np.asarray(r.x, float), POLISH_TOL)
                      for b in branches(n) if (r := self.anchor.get((n, b, "BA"))) is not None])
            added = [e for e in new if eps_key(e) not in known]
            self.eps[n] = sorted(set(self.eps[n]) | set(added))
            self.extra |= set(added)
            self.refined[n] += len(added)

    def designs(self, spec, src, k):
        """The starts ``src`` gives ``spec``: a network's design as is (put into the form on the worker),
        a record padded where its spec fits (exactly and nudged)."""
        if isinstance(src, tuple):
            return [(f"net{k}", src)]
        fits = src.spec.n_states <= spec.n_states and (spec.improper or not src.spec.improper) \
            and (spec.active or not src.spec.active)
        return self.padded(spec, src, "pad") if fits else []


__all__ = ["Chain", "POLISH", "dominated", "padding_sources"]
