"""Comfort against tyre load: the bi-objective version of the Table 2 problem.

The paper minimises the dynamic tyre load alone. Here both RMS body acceleration
(BA, m/s^2) and RMS dynamic tyre load (DTL, N) are minimised, subject to the
working-space limit SWS <= SWS_pas of the conventional suspension Z0 and the element
box of :class:`formulations.problems.table2.Table2`:

    min (BA / BA_pas, DTL / DTL_pas)   s.t.  SWS / SWS_pas - 1 <= 0,   lower <= x <= upper,

in the log10 element values ``x`` (the Table 2 decision vector). The paper's
``DTL <= DTL_pas`` constraint is dropped: the front runs on into the region where a
network buys body acceleration with tyre load.

Two scalarisations (everything is reused from :class:`~formulations.problems.table2.Table2`:
bounds, element values, numpy RMS, baseline, and its CasADi expressions):

* :meth:`ParetoProblem.epsilon` -- epsilon-constraint: ``min DTL / DTL_pas`` s.t.
  ``(BA - eps) / BA_pas <= 0`` and the SWS limit. With ``eps = BA_pas`` it is the
  paper's Table 2 problem (whose third constraint DTL <= DTL_pas is then inactive
  wherever a network improves on Z0);
* :meth:`ParetoProblem.anchor` -- one objective alone under the SWS limit (the two
  ends of the front).

The conventional suspension is the same problem in the single variable log10 c of the
damper (:func:`pareto_problem` with ``network=None``; its range is the box's damper bound,
by default 10 .. 1e5 N s/m).

Nothing here knows about solvers: :mod:`studies.pareto` puts these behind the solver
interface.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from formulations.errors import InputError
from formulations.h2.lyapunov import RMS
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.problems.table2 import CONSTRAINTS as TABLE2_CONSTRAINTS
from formulations.problems.table2 import Table2, table2_problem

OBJECTIVES = ("BA", "DTL")


@dataclass(frozen=True)
class ParetoProblem:
    """``min (BA, DTL)`` normalised by Z0, s.t. SWS <= SWS_pas, over the Table 2 box.

    :meth:`epsilon` and :meth:`anchor` scalarise it (behind a solver:
    :class:`studies.ScalarisedProblem`).

    Parameters
    ----------
    table2 : Table2
        The suspension, operating point and box (shared with the Table 2 problem).
    label : str, optional
        Name of the network in results.

    Examples
    --------
    >>> p = pareto_problem("Z7")
    >>> p.names
    ('C1', 'R', 'L1', 'C2', 'L2')
    >>> pareto_problem(None).names
    ('c',)
    """

    table2: Table2
    label: str = ""

    # -- delegated to Table2 -------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        return self.table2.names

    @property
    def lower(self) -> np.ndarray:
        return self.table2.lower_log10

    @property
    def upper(self) -> np.ndarray:
        return self.table2.upper_log10

    @property
    def passive(self) -> bool:
        return self.table2.model.network is None

    def baseline(self) -> RMS:
        return self.table2.baseline()

    def values(self, x) -> dict:
        return self.table2.values(x)

    def rms(self, x) -> RMS | None:
        return self.table2.rms(x)

    # -- the bi-objective problem ----------------------------------------------------------
    def ratios(self, rms: RMS) -> RMS:
        return rms.ratios(self.baseline())

    def objectives(self, rms: RMS) -> np.ndarray:
        """(BA / BA_pas, DTL / DTL_pas)."""
        r = self.ratios(rms)
        return np.array([r[k] for k in OBJECTIVES])

    def constraints(self, rms: RMS) -> np.ndarray:
        """[SWS / SWS_pas - 1] (<= 0 feasible)."""
        return np.array([self.ratios(rms)["SWS"] - 1.0])

    def evaluate(self, x) -> tuple[np.ndarray, np.ndarray] | None:
        """(objectives, constraints) at x, or None where the loop is not stable."""
        rms = self.rms(x)
        if rms is None:
            return None
        return self.objectives(rms), self.constraints(rms)

    def feasible(self, x, tol: float = 0.0) -> bool:
        """Stable, inside the box and SWS <= SWS_pas (1 + tol)."""
        x = np.asarray(x, dtype=float)
        if np.any(x < self.lower) or np.any(x > self.upper):
            return False
        out = self.evaluate(x)
        return out is not None and bool(np.all(out[1] <= tol))

    def casadi_ratios(self):
        """(x, {BA, SWS, DTL: ratio to Z0}) as CasADi expressions, from :meth:`Table2.casadi_nlp`."""
        x, j, g = self.table2.casadi_nlp()
        idx = {k: i for i, k in enumerate(TABLE2_CONSTRAINTS)}
        return x, {"BA": g[idx["BA"]] + 1.0, "SWS": g[idx["SWS"]] + 1.0, "DTL": j}

    # -- scalarisations --------------------------------------------------------------------
    def epsilon(self, eps_BA: float) -> "Scalarised":
        """min DTL s.t. BA <= eps_BA (m/s^2), SWS <= SWS_pas."""
        return epsilon(self, eps_BA)

    def anchor(self, objective: str) -> "Scalarised":
        """min one objective ("BA" or "DTL") s.t. SWS <= SWS_pas."""
        return anchor(self, objective)


def epsilon(problem, eps_BA: float) -> "Scalarised":
    """``min DTL`` s.t. BA <= eps_BA (m/s^2), SWS <= SWS_pas, for any problem with ``baseline()``,
    ``ratios(rms)`` and ``casadi_ratios()`` (a :class:`ParetoProblem`, or the immittance bound's
    :class:`~formulations.bound.BoundProblem`)."""
    if not (math.isfinite(eps_BA) and eps_BA > 0):
        raise InputError(f"the BA bound must be positive and finite, got {eps_BA}")
    return Scalarised(problem, "DTL", float(eps_BA))


def anchor(problem, objective: str) -> "Scalarised":
    """``min objective`` ("BA" or "DTL") s.t. SWS <= SWS_pas, for the problems of :func:`epsilon`."""
    if objective not in OBJECTIVES:
        raise InputError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    return Scalarised(problem, objective, None)


@dataclass(frozen=True)
class Scalarised:
    """``min objective / base`` s.t. [``(BA - eps_BA) / BA_pas <= 0``,] ``SWS / SWS_pas - 1 <= 0``.

    ``problem`` is anything with ``baseline()``, ``ratios(rms)`` and ``casadi_ratios()``.
    """

    problem: ParetoProblem
    objective: str = "DTL"
    eps_BA: float | None = None

    @property
    def constraint_names(self) -> tuple[str, ...]:
        return ("SWS",) if self.eps_BA is None else ("BA<=eps", "SWS")

    @property
    def tag(self) -> str:
        return f"min {self.objective}" + ("" if self.eps_BA is None else f" BA<={self.eps_BA:.6g}")

    def objective_and_constraints(self, rms: RMS) -> tuple[float, np.ndarray]:
        r = self.problem.ratios(rms)
        g = [r["SWS"] - 1.0]
        if self.eps_BA is not None:
            g.insert(0, r["BA"] - self.eps_BA / self.problem.baseline()["BA"])
        return r[self.objective], np.array(g)

    def casadi_nlp(self):
        """(x, f, g) in the log10 variables, built on the Table 2 expressions."""
        import casadi as cs

        x, r = self.problem.casadi_ratios()
        g = [r["SWS"] - 1.0]
        if self.eps_BA is not None:
            g.insert(0, r["BA"] - self.eps_BA / self.problem.baseline()["BA"])
        return x, r[self.objective], cs.vertcat(*g)


def pareto_problem(network, point: OperatingPoint | None = None) -> ParetoProblem:
    """The problem for a preset name, a netlist (or its text), or ``None`` (the damper c of Z0).

    The damper's range is the ``damping_Ns_per_m`` bound of the operating point's box.

    Parameters
    ----------
    network : str, Netlist or None
        A preset name, a netlist or its text, or ``None`` for the damper.
    point : OperatingPoint, optional
        Default ``OperatingPoint()``.

    Returns
    -------
    ParetoProblem

    Raises
    ------
    NetlistError
        (an :class:`InputError`) for an unknown preset name or a malformed netlist.

    Examples
    --------
    >>> p = pareto_problem("Z7")
    >>> p.label, p.epsilon(1.0).constraint_names
    ('Z7', ('BA<=eps', 'SWS'))
    """
    label = "Z0" if network is None else (network.text() if isinstance(network, Netlist) else network)
    return ParetoProblem(table2_problem(network, point), label)


def damper_paths(netlist) -> list[tuple[str, ...]]:
    """Simple a-b paths (element names) through a resistor and no capacitor.

    Through the motor a capacitor is an inerter of at most k_t k_e * 0.8 F (about 0.8 kg):
    a resistor in series with one cannot damp the body. A network with no such path has no
    damping path at body frequencies, so it cannot meet SWS <= SWS_pas.

    >>> from formulations.paper.presets import resolve
    >>> damper_paths(resolve("Z7"))
    [('R', 'L2', 'L1')]
    >>> damper_paths(resolve("Z1"))
    []
    """
    elements = list(netlist.elements)
    out = []

    def walk(node, used_nodes, path):
        if node == "b":
            kinds = {elements[i].kind for i in path}
            if "R" in kinds and "C" not in kinds:
                out.append(tuple(elements[i].name for i in path))
            return
        for i, e in enumerate(elements):
            if i in path or node not in (e.node_p, e.node_n):
                continue
            nxt = e.node_n if e.node_p == node else e.node_p
            if nxt not in used_nodes:
                walk(nxt, used_nodes | {nxt}, path + [i])

    walk("a", {"a"}, [])
    return out


def nondominated(points) -> np.ndarray:
    """Boolean mask of the rows of ``points`` (n x 2, minimised) that no other row dominates.

    Duplicates keep their first occurrence only.

    >>> nondominated([[1, 3], [2, 2], [2, 3], [3, 1], [1, 3]]).tolist()
    [True, True, False, True, False]
    """
    P = np.asarray(points, dtype=float).reshape(-1, 2)
    keep = np.zeros(len(P), dtype=bool)
    best = np.inf
    # sort by first objective, then second; sweep keeping strict improvements in the second
    for i in np.lexsort((P[:, 1], P[:, 0])):
        if np.all(np.isfinite(P[i])) and P[i, 1] < best:
            keep[i], best = True, P[i, 1]
    return keep
