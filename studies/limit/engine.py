"""The limit fronts on Dask: for each McMillan degree n the front of comfort (RMS BA) against tyre load
(RMS DTL), SWS <= SWS_pas, of the best positive-real admittance of degree n (and of the best stable
one: the active chain), the fronts of the best atlas networks and the paper's nine beside them,
their gaps and the checks; checkpointed per solve, resumable.

Order of a run (the chains are :class:`~studies.limit.chain.Chain`):

1. the passive anchors of every degree, degree by degree (each warm-started from the one below);
2. the shared BA grid: a pilot sweep at the largest degree from its least-DTL anchor, then
   ``points`` BA bounds equally spaced in arc length along it (:func:`studies.pareto.eps_grid`; DTL
   capped at the hypervolume reference), one moved onto BA_pas (the Table 2 point), spanning the
   least BA of the largest degree to the largest BA of any degree's least-DTL anchor;
3. the network fronts on that grid (:func:`studies.pareto.network_front`: its anchors, then the
   grid's BA bounds between them), so that a network and the limit share their eps values;
4. the passive fronts, degree by degree, each point started from the front below at the same eps (the
   Table 2 eps also from the bound's optimum of its degree, :mod:`.seeds`), then refined where a point
   of the front below or of a network of n reactive elements is not dominated (started from that
   point's design);
5. with ``active``: the same for any stable admittance, started from the passive points exactly (the
   grid extended to the active anchors' BA range; random starts where the passive front has no point);
6. the verdict on every front point's admittance, the gaps and the checks.
"""
from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from formulations.bound import BoundSpec
from formulations.errors import InputError
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.passivity import Admittance
from formulations.problems.pareto import nondominated, pareto_problem
from formulations.problems.retuned import best_damper

from ..bound.compare import load_atlas
from ..bound.record import digest, spec_key
from ..cluster import TaskRunner
from ..pareto.curve import PassiveCurve
from ..pareto.front import eps_grid
from ..pareto.quality import hypervolume
from ..pareto.settings import REFERENCE_POINT
from . import gaps as G
from .chain import Chain
from .networks import NetworkStore, best_networks, network_fronts
from .result import LimitFront, LimitPoint, LimitResult, NetworkGap
from .seeds import bound_seeds
from .settings import BOUND_RTOL, DEFAULTS, NETWORK_SETTINGS, RTOL
from .solve import MAX_ITER, judge, solve_start
from .store import LimitStore, VerdictRecord, VerdictStore, open_store

DEFAULT_OUT = "results/pareto"


def judge_record(spec: BoundSpec, point: OperatingPoint, x) -> VerdictRecord:
    """:func:`~studies.limit.solve.judge` as a stored record (one Dask task)."""
    return VerdictRecord(spec, point, digest(x), judge(spec, point, x))


class _Engine:
    """What the chains share: settings, the store, the task runner and the progress bar."""

    def __init__(self, point, settings, store, runner, bar, z0):
        self.point, self.store, self.runner, self.bar, self.z0 = point, store, runner, bar, z0
        self.seed, self.max_iter = settings["seed"], settings["max_iter"]
        self.starts, self.anchor_starts = settings["starts"], settings["anchor_starts"]
        self.table2_starts = settings["table2_starts"]
        #: the grid's eps at BA_pas (the Table 2 point), once the grid is known
        self.table2_eps = None
        self.counts = {"solved": 0, "resumed": 0}

    def batch(self, jobs) -> list:
        """The records of ``jobs`` ((key, args) pairs), solving those not stored yet."""
        unique = dict(jobs)
        todo = [(k, a) for k, a in unique.items() if k not in self.store]
        self.counts["resumed"] += len(unique) - len(todo)
        self.bar.update(len(unique) - len(todo))
        for rec in self.runner.completed(solve_start, [a for _, a in todo]):
            self.store.add(rec)
            self.counts["solved"] += 1
            self.bar.update(1)
        return [self.store.get(k) for k in unique]


def _validate(max_degree, points, starts, anchor_starts, max_iter, per_degree, table2_starts):
    for name, v, low in (("max_degree", max_degree, 0), ("points", points, 2), ("starts", starts, 0),
                         ("anchor_starts", anchor_starts, 0), ("max_iter", max_iter, 1),
                         ("per_degree", per_degree, 0), ("table2_starts", table2_starts, 0)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
            raise InputError(f"{name} must be an integer >= {low}, got {v!r}")


def _grid(chain: Chain, top: int, points: int, base) -> np.ndarray:
    """The shared BA grid: ``points`` bounds in arc length along a pilot sweep of degree ``top``, the
    pilot's DTL capped at the hypervolume reference (REFERENCE_POINT[1] DTL_pas): the steep
    least-BA end, where DTL rises far above that, would otherwise take most of the points from the
    part of the front that networks reach and the hypervolume measures."""
    spans = [s for n in range(top + 1) if (s := chain.range(n)) is not None]
    if not spans:
        raise InputError("no degree has a feasible admittance (SWS <= SWS_pas is met by none)")
    lo, hi = min(s[0] for s in spans), max(s[1] for s in spans)
    pilot = [float(e) for e in np.linspace(lo, hi, max(4, points // 3) + 2)[1:-1]]
    chain.sweep(top, pilot, "pilot")
    pts = [(r.ba, r.dtl) for e in pilot if (r := chain.best_at(top, e)) is not None]
    pts += [(r.ba, r.dtl) for n in range(top + 1) for obj in ("BA", "DTL") if (r := chain.best_anchor(n, obj))]
    P = np.array(pts)
    P = P[nondominated(P)]
    P = P[(P[:, 0] >= lo) & (P[:, 0] <= hi)]
    grid = eps_grid(P[:, 0], np.minimum(P[:, 1], REFERENCE_POINT[1] * base["DTL"]), points, snap_to=base["BA"])
    grid[0], grid[-1] = lo, hi
    return np.unique(grid)


def _extend(grid: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """``grid`` continued at its own mean spacing to cover [lo, hi] (the active chain's wider range)."""
    step = float(np.mean(np.diff(grid))) if len(grid) > 1 else max(hi - lo, 1e-9)
    extra = []
    if lo < grid[0]:
        k = max(1, min(len(grid) // 2, math.ceil((grid[0] - lo) / step)))
        extra += list(np.linspace(lo, grid[0], k + 1)[:-1])
    if hi > grid[-1]:
        k = max(1, min(len(grid) // 2, math.ceil((hi - grid[-1]) / step)))
        extra += list(np.linspace(grid[-1], hi, k + 1)[1:])
    return np.unique(np.concatenate([grid, extra]))


def _network_points(fronts: dict, nets, n: int) -> list:
    """(BA, DTL, (netlist, values), eps) of every front point of the networks of n reactive elements."""
    return [(p.ba, p.dtl, (net.netlist, dict(p.values)), p.eps_BA)
            for net in nets if net.reactive == n and net.label in fronts for p in fronts[net.label].front.points]


def run_limit(max_degree: int = DEFAULTS["max_degree"], points: int = DEFAULTS["points"],
              point: OperatingPoint | None = None, active: bool = False, scheduler=None, out_dir=DEFAULT_OUT,
              progress: bool = True, seed: int = DEFAULTS["seed"], starts: int = DEFAULTS["starts"],
              anchor_starts: int = DEFAULTS["anchor_starts"], max_iter: int = MAX_ITER, atlas=None,
              networks: bool = True, per_degree: int = DEFAULTS["per_degree"], nine: bool = True,
              network_settings: dict | None = None, bound=None, table2_starts: int = DEFAULTS["table2_starts"],
              write: bool = True) -> LimitResult:
    """The limit fronts of degrees 0..``max_degree`` and the network fronts beside them.

    For each McMillan degree n the front of RMS body acceleration against RMS dynamic tyre load
    (SWS <= SWS_pas) of the best positive-real admittance of degree n: no passive network of n
    reactive elements (any number of resistors, transformers included) lies below it. See
    :mod:`studies.limit` for the method.

    Parameters
    ----------
    max_degree : int, default 4
        Largest McMillan degree (6 is the full run).
    points : int, default 30
        BA bounds of the shared grid (each degree solves those inside its range).
    point : OperatingPoint, optional
        Default :meth:`OperatingPoint.at`; the element box plays no part in the limit fronts.
    active : bool, default False
        Also the active fronts: any stable admittance of degree n (the price of passivity).
    scheduler : None, str, optional
        ``None`` a local Dask cluster, ``"tcp://HOST:PORT"`` or ``"sync"`` (:mod:`studies.cluster`).
    out_dir : path or None, default "results/pareto"
        Checkpoints ``limit.jsonl``, ``verdicts.jsonl``, ``networks.jsonl`` and, with ``write``, the
        outputs (:func:`studies.limit.write_outputs`); ``None`` keeps nothing (no resume).
    progress : bool
        A tqdm bar on stderr.
    seed, starts, anchor_starts, max_iter : int
        Seed of the random starts, random starts per point and branch (of the active chain: only where
        the passive front has no point at that eps) and per anchor, IPOPT's iteration limit.
    atlas : sequence, optional
        ``atlas.json`` paths or dicts (paper box, wide box): their best networks of each K are
        fronted; without, the shipped ones (:mod:`studies.limit.data`).
    networks : bool, default True
        Front the best atlas networks and, from degree 4, the paper's nine.
    per_degree : int, default 1
        Best networks fronted per number of reactive elements and box.
    nine : bool, default True
        The paper's presets (four reactive elements) beside the degree-4 front.
    network_settings : dict, optional
        ``n_starts``, ``anchor_starts``, ``budget`` of the network fronts (default
        :data:`~studies.limit.settings.NETWORK_SETTINGS`).
    bound : optional
        :func:`studies.run_bound` at this operating point (a :class:`studies.BoundResult`, the dict of
        its ``bound.json`` or that file's path): its optimum of each degree starts that degree's Table 2
        point (eps = BA_pas) and its anchors, and the Table 2 points are checked against its J.
    table2_starts : int, default 16
        Random starts per branch at the Table 2 eps of a degree the bound does not seed.
    write : bool, default True
        Write the output files into ``out_dir``.

    Returns
    -------
    LimitResult

    Raises
    ------
    formulations.InputError
        A setting out of range, an unreadable atlas or bound file (or a bound at another operating
        point), or no feasible admittance at all.

    Examples
    --------
    The damper's front (degree 0) and the first-order one, no networks, in this process:

    >>> r = run_limit(max_degree=1, points=3, starts=0, anchor_starts=0, table2_starts=0, networks=False,
    ...               scheduler="sync", out_dir=None, progress=False)
    >>> [f.degree for f in r.fronts], r.checks["nested"]["ok"]
    ([0, 1], True)
    """
    t0, load0 = time.perf_counter(), _load_avg()
    _validate(max_degree, points, starts, anchor_starts, max_iter, per_degree, table2_starts)
    point = point if point is not None else OperatingPoint.at()
    seeds = bound_seeds(bound, point) if bound is not None else {}
    atlases = [load_atlas(a) for a in (atlas or ())]
    nets, notes = best_networks(atlases, max_degree, per_degree, point, nine) if networks else ([], [])
    settings = {"max_degree": int(max_degree), "points": int(points), "starts": int(starts),
                "anchor_starts": int(anchor_starts), "max_iter": int(max_iter), "seed": int(seed),
                "active": bool(active), "per_degree": int(per_degree), "networks": bool(networks),
                "table2_starts": int(table2_starts), "bound_seeds": {n: sd.J for n, sd in sorted(seeds.items())},
                "network_settings": {**NETWORK_SETTINGS, **(network_settings or {}), "seed": int(seed)}}
    out = Path(out_dir) if out_dir is not None else None
    store = open_store(LimitStore, None if out is None else out / "limit.jsonl")
    vstore = open_store(VerdictStore, None if out is None else out / "verdicts.jsonl")
    nstore = open_store(NetworkStore, None if out is None else out / "networks.jsonl")
    base = pareto_problem(None, point).baseline()
    z0 = best_damper(point)
    stage_s = {}
    bar = tqdm(desc="limit", unit="solve", disable=not progress, leave=False)
    with TaskRunner(scheduler) as runner:
        try:
            eng = _Engine(point, settings, store, runner, bar, z0)
            passive = Chain(eng, False, seeds=seeds)
            t = time.perf_counter()
            for n in range(max_degree + 1):
                bar.set_postfix_str(f"anchors n={n}")
                passive.anchors(n)
            grid = _grid(passive, max_degree, points, base)
            eng.table2_eps = next((float(e) for e in grid if math.isclose(e, base["BA"], rel_tol=1e-12)), None)
            stage_s["anchors_and_grid"] = time.perf_counter() - t
            t = time.perf_counter()
            bar.set_postfix_str("network fronts")
            fronts = network_fronts(nets, grid, point, runner.client() if nets else None, nstore,
                                    settings["network_settings"])
            stage_s["network_fronts"] = time.perf_counter() - t
            t = time.perf_counter()
            for n in range(max_degree + 1):
                bar.set_postfix_str(f"passive n={n}")
                passive.run_degree(n, grid, _network_points(fronts, nets, n))
            stage_s["passive_fronts"] = time.perf_counter() - t
            act, agrid = None, np.zeros(0)
            if active:
                t = time.perf_counter()
                act = Chain(eng, True, passive)
                for n in range(max_degree + 1):
                    bar.set_postfix_str(f"active anchors n={n}")
                    act.anchors(n)
                spans = [s for n in range(max_degree + 1) if (s := act.range(n)) is not None]
                agrid = _extend(grid, min(s[0] for s in spans), max(s[1] for s in spans)) if spans else grid
                for n in range(max_degree + 1):
                    bar.set_postfix_str(f"active n={n}")
                    act.run_degree(n, agrid)
                stage_s["active_fronts"] = time.perf_counter() - t
            t = time.perf_counter()
            bar.set_postfix_str("verdicts")
            verdicts = _verdicts([passive] + ([act] if act else []), max_degree, point, runner, vstore)
            stage_s["verdicts"] = time.perf_counter() - t
        finally:
            bar.close()
        startup, label = runner.startup_s, (runner.label if runner.used else "none: every solve resumed")
    lim = tuple(_front(passive, n, base, verdicts) for n in range(max_degree + 1))
    alim = tuple(_front(act, n, base, verdicts) for n in range(max_degree + 1)) if act else ()
    gaps = tuple(_gap(fronts[net.label], net, lim) for net in nets if net.label in fronts)
    checks = _checks(lim, alim, gaps, point, {n: sd.J for n, sd in seeds.items()})
    result = LimitResult(point=point, settings=settings, grid=tuple(map(float, grid)),
                         active_grid=tuple(map(float, agrid)), fronts=lim, active=alim, networks=gaps,
                         checks=checks, baseline_rms={k: float(v) for k, v in base.items()},
                         z0_star={"damping_Ns_per_m": z0.damping_Ns_per_m, "J": z0.J,
                                  "rms": None if z0.rms is None else {k: float(z0.rms[k]) for k in ("BA", "SWS", "DTL")}},
                         reference_point=tuple(REFERENCE_POINT), notes=tuple(notes),
                         n_solved=eng.counts["solved"], n_resumed=eng.counts["resumed"],
                         wall_s=time.perf_counter() - t0, cluster_startup_s=startup, scheduler=label,
                         stage_s=stage_s, load_avg=None if load0 is None or (load1 := _load_avg()) is None
                         else (load0, load1))
    if write and out is not None:
        from .output import write_outputs  # matplotlib: only when files are written

        write_outputs(result, out)
    return result


def _load_avg() -> tuple[float, float, float] | None:
    try:
        return tuple(round(v, 2) for v in os.getloadavg())
    except (AttributeError, OSError):  # not every system tells
        return None


def _verdicts(chains, max_degree, point, runner, vstore) -> dict:
    """{(spec key, x digest): verdict dict} of every front point of ``chains``."""
    jobs = {}
    for chain in chains:
        for n in range(max_degree + 1):
            for r in chain.front_points(n):
                rec = VerdictRecord(r.spec, point, digest(r.x), {})
                if rec.key() not in vstore:
                    jobs[rec.key()] = (r.spec, point, np.asarray(r.x, float))
    for rec in runner.completed(judge_record, list(jobs.values())):
        vstore.add(rec)
    return {k[0:1] + k[2:]: r.verdict for k, r in vstore.records.items()}


def _front(chain: Chain, n: int, base, verdicts) -> LimitFront:
    recs = chain.front_points(n)
    keep = nondominated(np.array([[r.ba, r.dtl] for r in recs])) if recs else []
    pts = []
    for r, k in sorted(zip(recs, keep), key=lambda t: t[0].ba):
        if not k:
            continue
        v = verdicts.get((spec_key(r.spec), digest(r.x)), {})
        ratios = r.rms.ratios(base)
        pts.append(LimitPoint(spec=r.spec, eps_BA=r.eps_BA, anchor=r.objective if r.eps_BA is None else None,
                              origin=r.label, kept=r.kept, x=r.x, rms=r.rms.to_dict(),
                              ratios={k_: float(ratios[k_]) for k_ in ("BA", "SWS", "DTL")},
                              admittance=({"num": v["num"], "den": v["den"], "degree": v["degree"]} if v else None),
                              positive_real=v.get("positive_real"), verdict=v.get("reason"),
                              table2=r.eps_BA is not None and math.isclose(r.eps_BA, base["BA"], rel_tol=1e-12)))
    hv = hypervolume([[p.ratios["BA"], p.ratios["DTL"]] for p in pts])
    t2 = next((p for p in pts if p.table2), None)
    return LimitFront(n, chain.active, tuple(pts), hv, t2, chain.refined.get(n, 0), len(chain.eps.get(n, [])))


def _admittance(netlist: str, values: dict) -> dict | None:
    try:
        num, den = Admittance.from_netlist(Netlist.parse(netlist), values).coefficients()
    except InputError:
        return None
    return {"num": num, "den": den}


def _gap(nf, net, lim) -> NetworkGap:
    front = nf.front
    limit = lim[net.reactive] if net.reactive < len(lim) else None
    pairs = [(p.ba, p.dtl) for p in front.points]
    s = G.summary(limit.pairs, pairs) if limit is not None and pairs else \
        {"gaps": [], "below": [], "max_gap": None, "mean_gap": None, "max_gap_at": None, "reach": None,
         "reach_BA_range": None, "end_gaps": {}, "max_dtl_gap": None}
    end = None
    if s["max_gap_at"] is not None and limit.points:
        end = G.end_of(s["max_gap_at"]["BA"], limit.points[0].ba, limit.points[-1].ba)
    return NetworkGap(network=net, front=front, gaps=tuple(s["gaps"]), max_gap=s["max_gap"], mean_gap=s["mean_gap"],
                      max_gap_at=s["max_gap_at"], end=end, reach=s["reach"], reach_BA_range=s["reach_BA_range"],
                      below=tuple(s["below"]), admittances=tuple(_admittance(net.netlist, p.values)
                                                                 for p in front.points),
                      end_gaps=s["end_gaps"], max_dtl_gap=s["max_dtl_gap"])


def _checks(lim, alim, gaps, point, bound_J) -> dict:
    """The run's checks (each with ``ok``): nesting, networks below their limit, degree 0 against the
    damper's exact 1-D front, the active fronts below the passive ones, the verdicts, the Table 2
    points (against ``bound_J`` where given)."""
    nest = {f"{a.degree}->{b.degree}": G.nested(a.pairs, b.pairs) for a, b in zip(lim, lim[1:])}
    below = {g.network.label: list(g.below) for g in gaps}
    curve = PassiveCurve(pareto_problem(None, point), n_grid=161)
    diffs = []
    for p in lim[0].points if lim else ():
        ref = curve.dtl_at(p.eps_BA if p.eps_BA is not None else p.ba * (1 + 1e-12))
        if ref is not None:
            diffs.append(p.dtl / ref - 1.0)
    act = {}
    for a in alim:
        p = lim[a.degree]
        act[a.degree] = [q for q in range(len(p.points)) if not G.dominated((p.points[q].ba, p.points[q].dtl),
                                                                            a.pairs)]
    pr = [(f.degree, k) for f in lim for k, p in enumerate(f.points) if p.positive_real is not True]
    t2 = {f.degree: None if f.table2 is None else f.table2.ratios["DTL"] for f in lim}
    out = {"rtol": RTOL,
           "nested": {"ok": not any(nest.values()), "undominated": nest},
           "networks_below": {"ok": not any(below.values()), "undominated": below},
           "damper": {"ok": bool(diffs) and max(abs(d) for d in diffs) <= RTOL,
                      "max_rel_diff": max((abs(d) for d in diffs), default=None), "points": len(diffs)},
           "positive_real": {"ok": not pr, "not_positive_real": pr},
           "table2_J": t2}
    if alim:
        out["active_below_passive"] = {"ok": not any(act.values()), "undominated": act}
    if bound_J:
        rel = {int(n): (t2.get(int(n)) / J - 1.0) if t2.get(int(n)) is not None and J else None
               for n, J in bound_J.items() if int(n) in t2}
        out["bound"] = {"ok": all(r is not None and abs(r) <= BOUND_RTOL for r in rel.values()),
                        "rtol": BOUND_RTOL, "bound_J": dict(bound_J), "rel_diff": rel}
    return out


__all__ = ["DEFAULT_OUT", "judge_record", "run_limit"]
