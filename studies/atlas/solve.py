"""One network of the atlas: a multi-start on the Table 2 problem, polished by IPOPT, verified and reduced.

Starts (log10 element values, in the problem's parameter order):

* ``starts`` scrambled Sobol points of the box (seeded; :func:`solvers.multistart.sobol_starts`);
* the kind-wise corners: every element of one kind (L, C or R) on the same bound, every
  combination of the kinds present -- at most 2^3 = 8 corners, among them all-lower and
  all-upper, instead of the 2^n corners of the box. They are cheap and they are where the
  optima of the bridges lie: many elements on a bound, same-kind elements on the same one.

Each start is one local solve in this process (the task is the unit of work on Dask), at most
:data:`MAX_ITER` iterations, by the explorer (:data:`EXPLORERS`):

* ``"mixed"`` (default): SLSQP (scipy's active-set SQP with the CasADi graph's exact gradients,
  :mod:`solvers.scipy_slsqp`, its compiled route) from every start; where some end point is feasible, IPOPT from each start
  SLSQP could not finish (a failed line search, incompatible linearised constraints, the
  iteration limit) -- the starts where IPOPT's restoration phase and barrier path find basins
  that SLSQP misses;
* ``"slsqp"``: SLSQP alone; ``"ipopt"``: IPOPT from every start (the atlas until atlas II);
* ``"nested"``: ``"mixed"``, first from the optima of the network's sub-networks (``warm``,
  :mod:`studies.atlas.warm`; :func:`studies.atlas.run_atlas` then solves the set by size), each start
  point itself a candidate, so that no network ends worse than a sub-network whatever the seed; a start
  that ran out of SLSQP iterations near the best goes on from its end point. A start SLSQP left
  unfinished at a KKT point (:data:`KKT_FINISHED`; SLSQP ends most solves at ``ftol=1e-16`` on a failed
  line search once f no longer falls in double precision) is finished, not rescued by IPOPT; the SLSQP
  end points are re-evaluated by numpy only where they could be the best (:func:`_settled`); the
  positive-real verdict comes after the solves, for the records the tables use
  (:mod:`studies.atlas.passivity_check`). Where the polish of a seat a hair outside does not end feasible
  at the seat's level, SLSQP on the accurate route repairs the seat (:data:`REPAIR_OPTIONS`), and where
  that too ends outside, the best feasible end point is polished as well. :data:`NESTED_STARTS` Sobol starts (docs/atlas2.rst measures
  the choices).

Every end point is re-evaluated by the numpy path (``problem.evaluate``), which alone decides J
and feasibility.

Why SLSQP explores. Profiled on the 720 networks, IPOPT's exploring starts were 85 % of a
network's time, and within them the exact Hessian of the Lagrangian (second-order AD through
the Lyapunov solve) half of the evaluation time, IPOPT's own barrier iterations most of the
rest: the optima sit on many bounds at once, which an interior-point method approaches through
a sequence of barrier problems (about 40 iterations a start). SLSQP keeps the box exactly, needs
no Hessian, and costs one value and one Jacobian of ``[J; g]`` (one Lyapunov solve shared by the
objective and the constraints) per iteration, at a fifth of IPOPT's cost per start; alone it
missed a few optima of the wide box, hence the rescue (the atlas II notes compare the explorers).

Routes and polish. The starts explore with the CasADi route :data:`EXPLORE_ROUTE` (``"fast"``: the
graph alone, accurate in the trusted band); the best start is then polished by one IPOPT solve
from its end point on the problem's accurate default route (``"hybrid"``: the graph inside the
band, the refined numpy path with its sensitivities outside it), so the optimum reported is an
IPOPT KKT point where IPOPT saw accurate values and derivatives. Inside the band the hybrid
route's numbers are the graph's own, so an end point there is polished on the graph (no
accurate route to build), and kept if the polish ends inside the band too. ``explore_route="hybrid"`` runs
every start on the accurate route (about twice the time); with ``explorer="ipopt"`` the
starts then need no polish.
"""
from __future__ import annotations

import itertools
import math
import time

import numpy as np

from formulations.atlas import AtlasNetwork
from formulations.errors import InputError
from formulations.h2.lyapunov import in_trusted_band
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.passivity import check_netlist
from formulations.problems import table2 as t2
from formulations.problems.pareto import damper_paths
from dataclasses import replace

from solvers import get_solver
from solvers import scipy_slsqp as slsqp
from solvers.multistart import sobol_starts
from solvers.result import Result

from formulations.problems.robust import robust_problem

from ..problems import RobustSuspensionProblem, SuspensionProblem
from .record import NetworkResult, Passivity
from .reduce import reduce_optimum
from .warm import warm_starts

DEFAULT_STARTS = 16
#: Sobol starts of the nested explorer (its sub-networks' optima and the corners come first)
NESTED_STARTS = 8
DEFAULT_SEED = 0
#: the route of the exploring starts (the polish always runs on the problem's accurate default route)
EXPLORE_ROUTE = "fast"
#: the local solver of the exploring starts (the polish is always IPOPT)
EXPLORER = "mixed"
EXPLORERS = ("mixed", "slsqp", "ipopt", "nested")
#: SLSQP stops when J changes by less than ``ftol`` in a step; at 1e-10 it stopped on plateaus, where an
#: element too small (or too large) to act moves J by less, far from the optimum (2 of 24 starts of
#: C1 | (L1 + (R | C2)) reached it; 12 at 1e-16, i.e. when J no longer changes at all)
SLSQP_OPTIONS = {"ftol": 1e-16, "g_margin": 1e-10, "route": "casadi"}
#: IPOPT iteration limit per start. Converging solves take 30-180 iterations, most under 100; a
#: start that runs longer is mostly wandering where the loop is unstable or in IPOPT's restoration
#: phase on a network without a feasible design, at about 1.5 ms an iteration. On every 12th
#: network of the atlas, 100 gave the same feasibility and the same J (within 1e-4) as 200, in
#: 20 % less time (50.5 s against 63.1 s for the 60 networks; 200 took 25 % less than 500)
MAX_ITER = 100
#: an element is "at a bound" within this many decades of it (as for the reduction candidates)
AT_BOUND_DECADES = 1e-3
#: an explored end point whose summed constraint excess is below this is polished like a feasible one: SLSQP
#: ends on its active constraints to its own tolerance, a hair outside the problem's strict g <= 0
NEAR_FEASIBLE = 1e-6
#: starts within this relative J of the best feasible one "reached" it
REACHED_RTOL = 1e-4
#: the nested explorer drops a feasible start after this many SLSQP iterations if its J is more than
#: DROP_GAP (relative) above the best end point so far and its descent over the last DROP_WINDOW
#: iterations, kept up over the iterations left, would not close the gap
DROP_AFTER, DROP_GAP, DROP_WINDOW = 10, 1e-2, 5
#: the early drop is off: IPOPT must still rescue a dropped start from where it began (the shipped optimum
#: of C1 | (R1 + (R2 | C2 | (C3 + C4))) came from such a rescue), and rescuing the dropped starts cost more
#: than the SLSQP iterations the drop saved (docs/atlas2.rst)
EARLY_DROP = False
#: an SLSQP start that stopped on a failed line search or the iteration limit at a point stationary to
#: this (:func:`solvers.kkt.stationarity`) ended at a local optimum: it is finished, not rescued
KKT_FINISHED = 1e-4
#: where the polish of a near-feasible seat ends outside, SLSQP on the accurate route from the seat, this
#: far inside the constraints: a sub-network's optimum on an active constraint, warm-started with a
#: near-short beside a capacitor (outside the trusted band), is tipped outside by the short's residue,
#: and there the graph's numbers are not the network's and IPOPT's barrier path leaves the basin
REPAIR_OPTIONS = dict(route="problem", g_margin=1e-7, ftol=1e-12, reevaluate=True)
#: the nested explorer continues at most this many starts that ran out of iterations near the best
CONTINUED = 4
NO_DAMPING_PATH = ("every a-b path through the resistor passes a capacitor: no damping path at body "
                   "frequencies, so SWS <= SWS_pas cannot hold")


def kindwise_corners(names, lower, upper) -> list[tuple[str, np.ndarray]]:
    """The corners where all elements of one kind share a bound, labelled e.g. ``"L-C+R-"``.

    Examples
    --------
    >>> [label for label, _ in kindwise_corners(("R", "C1"), [-9, -9], [3, -0.1])]
    ['C-R-', 'C-R+', 'C+R-', 'C+R+']
    """
    kinds = sorted({n[0] for n in names})
    out = []
    for sides in itertools.product("-+", repeat=len(kinds)):
        side = dict(zip(kinds, sides))
        x = np.array([hi if side[n[0]] == "+" else lo for n, lo, hi in zip(names, lower, upper)], float)
        out.append(("".join(k + side[k] for k in kinds), x))
    return out


def start_points(problem, starts: int, seed: int) -> list[tuple[str, np.ndarray]]:
    """(label, x0) of every start: ``sobol0..`` then the kind-wise corners."""
    sobol = sobol_starts(problem, starts, seed) if starts else np.zeros((0, problem.dim))
    return ([(f"sobol{i}", x) for i, x in enumerate(sobol)]
            + kindwise_corners(problem.table2.names, problem.lower, problem.upper))


def at_bounds(values: dict, point: OperatingPoint, decades: float = AT_BOUND_DECADES) -> dict[str, str]:
    """{element: "lower" | "upper"} for the elements within ``decades`` (log10) of a bound.

    >>> at_bounds({"R": 1e3, "C1": 1e-3}, OperatingPoint.at())
    {'R': 'upper'}
    """
    return point.box.at_bounds(values, decades)


def _trusted(table2: t2.Table2, values: dict) -> bool:
    road = table2.road
    A = table2.model.state_space(table2.vehicle, values, road.decay_per_s, road.gain)[0]
    return in_trusted_band(A)


def _dropper(best: list, max_iter: int):
    """The nested explorer's ``stop`` for SLSQP (:data:`DROP_AFTER`): ``best[0]`` is the best feasible J
    of the starts finished so far."""
    seen: list[float] = []

    def stop(f, g, nit) -> bool:
        seen.append(float(f))
        if nit < DROP_AFTER or len(seen) <= DROP_WINDOW or not math.isfinite(best[0]):
            return False
        if not (math.isfinite(f) and np.all(np.asarray(g) <= NEAR_FEASIBLE)):
            return False
        gap = f - best[0]
        if gap <= DROP_GAP * abs(best[0]):
            return False
        rate = (seen[-1 - DROP_WINDOW] - f) / DROP_WINDOW
        return rate * (max_iter - nit) < gap

    return stop


def passivity_of(netlist: Netlist, values: dict) -> Passivity:
    """The positive-real verdict (:func:`formulations.passivity.check_netlist`) of a network at ``values``."""
    verdict = check_netlist(netlist, values)
    return Passivity(verdict.positive_real, verdict.agree, verdict.reason_code.value, verdict.reason)


def _is_settled(r) -> bool:
    return (r.info or {}).get("reevaluated", True)


def _settled(problem, results: list, key) -> int:
    """The index of the best result by ``key`` once the numpy path decides: the best one not yet re-evaluated
    (an SLSQP end point by the graph's values) is re-evaluated in place until the best is a re-evaluated one."""
    while True:
        i = min(range(len(results)), key=key)
        r = results[i]
        if _is_settled(r):
            return i
        ev = problem.evaluate(r.x)
        results[i] = replace(r, f=float(ev.f), g=np.asarray(ev.g, float), feasible=ev.feasible,
                             n_evals=r.n_evals + 1, info={**r.info, "reevaluated": True})


def _stationary(r) -> bool:
    """An SLSQP end point that is a KKT point (:data:`KKT_FINISHED`)."""
    return r.solver == "slsqp" and (r.info or {}).get("kkt", math.inf) <= KKT_FINISHED


def _short_of(end, seat) -> bool:
    """Whether a polish ``end`` (None: it failed) did not reach a feasible point at the ``seat``'s level."""
    return end is None or not end.feasible or end.f > seat.f + REACHED_RTOL * abs(seat.f)


def _rank(r, near: float = 0.0) -> tuple:
    """Best first: feasible (or within ``near`` of it) by J, then by least (finite) violation, then
    undefined points."""
    if r.feasible:
        return (0, r.f)
    g = np.asarray(r.g, float)
    if math.isfinite(r.f) and np.all(np.isfinite(g)):
        excess = float(np.sum(np.maximum(g, 0.0)))
        return (0, r.f) if excess <= near else (1, excess)
    return (2, 0.0)


def solve_network(network: AtlasNetwork, point: OperatingPoint, starts: int = DEFAULT_STARTS,
                  seed: int = DEFAULT_SEED, max_iter: int = MAX_ITER,
                  explore_route: str = EXPLORE_ROUTE, explorer: str = EXPLORER, robust=None,
                  warm=None, check_passivity: bool = True) -> NetworkResult:
    """Optimise, verify and reduce one network at ``point`` (one Dask task; runs in-process).

    Parameters
    ----------
    network
        The network (name, netlist, kinds) of :func:`formulations.atlas.enumerate_networks`.
    point
        Operating point, whose box bounds the search.
    starts, seed
        Number of scrambled Sobol starts and their seed; the kind-wise corners are added.
    max_iter
        Iteration limit per start (and of the polish).
    explore_route
        CasADi route of the starts (module docstring); the best one is polished on the accurate
        default route unless IPOPT explored on it.
    explorer
        ``"slsqp"`` or ``"ipopt"``: the local solver of the starts (module docstring).
    robust
        ``(mode, scenarios)``: design for every scenario (:mod:`formulations.problems.robust`); J is
        then the robust value, the worst case through the epigraph form. The trusted band, the
        polish shortcut and the reduction are judged at the nominal point ``point``; the polish
        always runs on the accurate route.
    warm
        With ``explorer="nested"``: {name: optimal values (SI)} of smaller networks of the set; the
        optima of the network's sub-networks among them are its first starts (:mod:`studies.atlas.warm`).

    Returns
    -------
    NetworkResult
    """
    t0, cpu0 = time.perf_counter(), time.process_time()
    netlist = Netlist.parse(network.netlist)
    if robust is None:
        problem = SuspensionProblem(network.name, t2.table2_problem(netlist, point))
        table2 = problem.table2
        explore = problem if explore_route == table2.route else \
            SuspensionProblem(network.name, replace(table2, route=explore_route))
    else:
        rp = robust_problem(netlist, robust[1], robust[0], point)
        problem = RobustSuspensionProblem(network.name, rp)
        table2 = problem.table2
        explore = problem if explore_route == rp.nominal.route else \
            RobustSuspensionProblem(network.name, rp.with_route(explore_route))
    if explorer not in EXPLORERS:
        raise InputError(f"explorer must be one of {', '.join(EXPLORERS)}, got {explorer!r}")
    nested = explorer == "nested"
    local = "slsqp" if explorer in ("mixed", "nested") else explorer
    # the nested engine re-evaluates by numpy only the SLSQP end points that can decide (:func:`_settled`)
    options = {"slsqp": {**SLSQP_OPTIONS, "reevaluate": not (nested and robust is None)}, "ipopt": {}}
    labelled = start_points(problem, starts, seed)
    if nested and warm is not None and robust is None:
        labelled = warm_starts(network, point, warm.get, table2.names) + labelled
    n_warm = sum(label.startswith("warm:") for label, _ in labelled)
    labels, results, errors, dropped = [], [], [], []
    best_J = [math.inf]

    def attempt(solver, prob, label, x, **extra):
        """One local solve, appended to ``results`` and returned (None where the evaluator failed)."""
        try:
            results.append(get_solver(solver)(prob, x0=x, budget=max_iter, seed=seed, **{**options[solver], **extra}))
            labels.append(label)
            if results[-1].feasible:
                best_J[0] = min(best_J[0], results[-1].f)
            return results[-1]
        except np.linalg.LinAlgError as exc:
            # an evaluator bug at IPOPT's end point: kept with the start that reproduces it and
            # listed in atlas.md
            errors.append({"start": label, "x0": list(map(float, x)), "error": f"{type(exc).__name__}: {exc}"})
            return None

    for label, x in labelled:
        # a sub-network's optimum is never dropped: it is what makes the optimum independent of the seed
        warm_start = label.startswith("warm:")
        extra = {"stop": _dropper(best_J, max_iter)} if nested and EARLY_DROP and not warm_start else {}
        attempt(local, explore, label, x, **extra)
        if warm_start:
            # the start itself stays a candidate: SLSQP's last iterate may end above it (it first moves
            # onto the constraints' margin), and the network must never come out worse than its sub-network
            ev = problem.evaluate(x)
            results.append(Result(x=np.asarray(x, float), f=float(ev.f), g=np.asarray(ev.g, float),
                                  feasible=ev.feasible, n_evals=1, status="start", solver="none", seed=seed))
            labels.append(f"{label}@start")
            if ev.feasible:
                best_J[0] = min(best_J[0], float(ev.f))
    if nested:
        # a start that ran out of iterations near the best goes on from where it stopped (SLSQP's
        # iteration limit, not its basin, ended it): cheaper than a new start
        near = sorted((r.f, i) for i, r in enumerate(results) if r.status == slsqp.ITERATION_LIMIT
                      and _rank(r, NEAR_FEASIBLE)[0] == 0 and r.f <= best_J[0] + DROP_GAP * abs(best_J[0]))
        for _, i in near[:CONTINUED]:
            attempt("slsqp", explore, f"{labels[i]}/more", results[i].x)
    if explorer in ("mixed", "nested") and any(_rank(r, NEAR_FEASIBLE)[0] == 0 for r in results):
        # IPOPT rescues the starts SLSQP could not finish, where the network has a feasible design
        start_of = dict(labelled)
        # (the starts the early drop ended too: IPOPT's barrier path from the same start finds other basins,
        # and in the shipped Atlas II the best of C1 | (R1 + (R2 | C2 | (C3 + C4))) came from one of them)
        unfinished = [label for label, r in zip(labels, results) if label in start_of and r.status not in slsqp.FINISHED
                      and not (nested and _stationary(r))]
        for label in unfinished:
            attempt("ipopt", explore, f"{label}/ipopt", start_of[label])
    if not results:
        raise RuntimeError(f"{network.name}: the evaluator failed at every start: {errors}")
    polished = explore is not problem or explorer != "ipopt"

    def polish(i):
        """IPOPT from end point ``i`` on the accurate route (on the graph where it starts and ends in the band)."""
        label, x = f"{labels[i]}+polish", results[i].x
        if robust is None and explorer != "ipopt" and explore is not problem and _trusted(table2, table2.values(x)):
            # in the trusted band the accurate route's numbers are the graph's own: polishing on the
            # graph saves building the accurate route, and a KKT point inside the band is one of both;
            # one that left the band is dropped (its evaluations stay counted) for the accurate polish
            end = attempt("ipopt", explore, label, x)
            if end is not None and _trusted(table2, table2.values(end.x)):
                return end
            if end is not None:
                dropped.append(results.pop())
                labels.pop()
        return attempt("ipopt", problem, label, x)

    if polished:
        seed_start = _settled(problem, results, lambda i: _rank(results[i], NEAR_FEASIBLE))
        seat = results[seed_start]
        end = polish(seed_start)
        if nested and not seat.feasible and _short_of(end, seat):
            # the seat is a hair outside and its polish did not end feasible at its level
            end = attempt("slsqp", problem, f"{labels[seed_start]}+repair", seat.x, **REPAIR_OPTIONS) or end
        if nested and (end is None or not end.feasible):
            # the near-feasible seat went to a point the numpy path finds outside and its polish stayed
            # outside: the best feasible end point, often another basin, is polished too
            i_feasible = _settled(problem, results, lambda i: _rank(results[i]))
            if results[i_feasible].feasible and i_feasible != seed_start \
                    and not labels[i_feasible].endswith("+polish"):
                polish(i_feasible)
    # the polish wins a tie
    i_best = _settled(problem, results, lambda i: (_rank(results[i]), not labels[i].endswith("+polish")))
    outside = sum(not _trusted(table2, table2.values(r.x)) for r in results if _is_settled(r))
    best = results[i_best]
    values = table2.values(best.x)
    rms = table2.rms(best.x)
    defined = rms is not None and math.isfinite(best.f)
    J = float(best.f) if defined else None
    violation = float(np.sum(np.maximum(best.g, 0.0))) if defined else None
    reached = sum(_rank(r, NEAR_FEASIBLE)[0] == 0 and abs(r.f - best.f) <= REACHED_RTOL * abs(best.f) for r in results) \
        if best.feasible else 0
    n_evals = sum(r.n_evals for r in results + dropped)
    reduction = None
    if best.feasible:
        # a robust optimum reduces at the nominal point: the replacement is a short or an open whatever the scenario
        J_nominal = J if robust is None else table2.objective_and_constraints(rms)[0]
        reduction, n_red = reduce_optimum(netlist, values, J_nominal, point)
        n_evals += n_red
    robust_out = {} if robust is None else problem.summary(best.x)
    if robust_out:
        robust_out["scenarios"] = tuple(robust_out["scenarios"])
    passivity = passivity_of(netlist, values) if check_passivity else None
    reason = None if best.feasible or damper_paths(netlist) else NO_DAMPING_PATH
    return NetworkResult(
        network=network, point=point, starts=int(starts), corners=len(labelled) - int(starts), seed=int(seed),
        max_iter=int(max_iter), feasible=bool(best.feasible), J=J, violation=violation, values=values, rms=rms,
        at_bounds=at_bounds(values, point), in_trusted_band=_trusted(table2, values) if defined else None,
        n_starts_outside_band=int(outside), n_reached=int(reached), n_solves=len(results) + len(errors) + len(dropped), n_evals=int(n_evals),
        wall_s=time.perf_counter() - t0, infeasible_reason=reason, reduction=reduction, passivity=passivity,
        best_start=labels[i_best], n_grad_evals=int(sum(r.n_grad_evals for r in results + dropped)),
        evaluator_errors=tuple(errors), explore_route=explore_route, polished=polished, explorer=explorer,
        cpu_s=time.process_time() - cpu0, n_warm=int(n_warm), **robust_out)

__all__ = ["AT_BOUND_DECADES", "DEFAULT_SEED", "DEFAULT_STARTS", "EXPLORER", "EXPLORERS", "EXPLORE_ROUTE", "MAX_ITER",
           "at_bounds", "kindwise_corners",
           "solve_network", "start_points"]
