"""One start of a limit-front solve (one Dask task), and the verdict on a front point's admittance.

A worker builds each scalarised problem's CasADi graph and IPOPT solver once (:data:`_CACHE`, per
process; the closed loop's H2 graph is shared by every scalarisation of a spec, so a new BA bound
costs only the solver's build, about 0.01-0.04 s).
"""
from __future__ import annotations

import hashlib
import json
import math
from collections import OrderedDict

import numpy as np

from formulations.bound import BoundSpec, bound_problem
from formulations.bound.embed import network_point
from formulations.errors import InputError
from formulations.operating_point import OperatingPoint
from solvers import get_solver
from solvers.problem import BaseProblem, Evaluation

from ..bound.record import box_key, digest, spec_key
from ..bound.solve import EXPLORE_TOL, POLISH_TOL
from ..pareto.settings import IPOPT_OPTIONS
from .record import LimitSolve

#: IPOPT iteration limit per start
MAX_ITER = 300
#: the problems a worker keeps built
CACHE_SIZE = 96
_CACHE: "OrderedDict[tuple, LimitSearch]" = OrderedDict()

__all__ = ["EXPLORE_TOL", "MAX_ITER", "POLISH_TOL", "LimitSearch", "judge", "network_digest", "search",
           "solve_start"]


class LimitSearch(BaseProblem):
    """A scalarised limit problem (:meth:`formulations.bound.BoundProblem.epsilon` or ``anchor``) behind
    the solvers' interface: ``evaluate`` is the numpy path, IPOPT works on the CasADi graph."""

    def __init__(self, scalarised):
        self.scalarised, self.bound = scalarised, scalarised.problem
        s = self.bound.spec
        super().__init__(f"limit:{s.degree}:{s.branch}:{'active' if s.active else 'passive'}:{scalarised.tag}",
                         self.bound.lower, self.bound.upper, len(scalarised.constraint_names))

    def _evaluate(self, x):
        rms = self.bound.rms(x)
        if rms is None:
            return Evaluation.undefined(self.n_constraints)
        f, g = self.scalarised.objective_and_constraints(rms)
        return Evaluation(float(f), g, True)

    def _build_casadi(self):
        return self.scalarised.casadi_nlp()


def search(spec: BoundSpec, point: OperatingPoint, objective: str, eps_BA: float | None) -> LimitSearch:
    """The scalarised problem, built once per process."""
    key = (spec_key(spec), point.key(), objective, eps_BA)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    bound = bound_problem(spec, point)
    prob = LimitSearch(bound.anchor(objective) if eps_BA is None else bound.epsilon(eps_BA))
    _CACHE[key] = prob
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return prob


def network_digest(netlist: str, values: dict) -> str:
    """The fingerprint of a start that is a network's design (netlist and element values).

    >>> len(network_digest("a-b:R", {"R": 1.0}))
    12
    """
    text = json.dumps([netlist, sorted((k, float(v)) for k, v in values.items())])
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def _better(a, b) -> bool:
    if a.feasible != b.feasible:
        return a.feasible
    return a.feasible and a.f < b.f


def solve_start(spec: BoundSpec, point: OperatingPoint, objective: str, eps_BA: float | None, label: str, x0,
                seed: int = 0, max_iter: int = MAX_ITER, tol: float = EXPLORE_TOL) -> LimitSolve:
    """Solve one start (runs in-process; one Dask task).

    Parameters
    ----------
    spec, point
        The admittances searched and the operating point.
    objective, eps_BA
        ``"DTL"`` with a BA bound (m/s^2), or an anchor objective with ``eps_BA=None``.
    label
        The start's name (``sweep``, ``pad``, ``random2``, ``net:<name>``, ``polish`` ...).
    x0
        The start in the spec's parameters, or ``(netlist, values)``: a network's design, put into
        the form here (:func:`formulations.bound.embed.network_point`) so that the conversion runs on
        the worker too.
    seed, max_iter, tol
        Recorded seed, IPOPT's iteration limit and tolerance.

    Returns
    -------
    LimitSolve
        A start that cannot be built (a network the spec cannot hold) is a record with
        ``feasible=False`` and the reason in ``status``.
    """
    prob = search(spec, point, objective, eps_BA)
    if isinstance(x0, tuple) and len(x0) == 2 and isinstance(x0[0], str):
        start_id = network_digest(*x0)
        try:
            x0 = network_point(spec, x0[0], x0[1], point)
        except InputError as exc:
            return LimitSolve(spec, point, objective, eps_BA, label, int(seed), int(max_iter), float(tol), start_id,
                              (), None, False, None, "none", 0, 0.0, 0.0, f"no start: {exc}", box_key(spec))
    else:
        start_id = digest(x0)
    x0 = np.clip(np.asarray(x0, float), prob.lower, prob.upper)
    res = get_solver("ipopt")(prob, x0=x0, budget=max_iter, seed=seed, tol=tol, **IPOPT_OPTIONS)
    end, x, kept = prob.evaluate(res.x), res.x, "ipopt"
    start = prob.evaluate(x0)
    if _better(start, end) or (start.feasible and end.feasible and start.f <= end.f):
        end, x, kept = start, x0, "start"
    rms = prob.bound.rms(x) if end.ok else None
    defined = rms is not None and math.isfinite(end.f)
    build_s = float(res.info.get("build_s", 0.0))
    return LimitSolve(spec, point, objective, eps_BA, label, int(seed), int(max_iter), float(tol), start_id,
                      tuple(float(v) for v in x), float(end.f) if defined else None, bool(end.feasible),
                      rms if defined else None, kept, int(res.info.get("iter_count", -1)),
                      max(res.wall_s - build_s, 0.0), build_s, res.status, box_key(spec))


def judge(spec: BoundSpec, point: OperatingPoint, x) -> dict:
    """The admittance of a front point and the project's positive-real verdict on it (one Dask task):
    ``{"num", "den", "degree", "positive_real", "reason"}``."""
    adm = bound_problem(spec, point).admittance(np.asarray(x, float))
    v = adm.verdict()
    return {"num": list(adm.num), "den": list(adm.den), "degree": adm.degree,
            "positive_real": bool(v.positive_real), "reason": v.reason}
