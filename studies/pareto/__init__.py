"""Pareto fronts of comfort (RMS BA) against tyre load (RMS DTL), subject to SWS <= SWS_pas.

The problems are :mod:`formulations.problems.pareto`; this package puts them behind the solver
interface (:class:`ScalarisedProblem`, like :class:`studies.problems.SuspensionProblem`)
and computes the fronts.

Modules: :mod:`~studies.pareto.settings` (defaults, tolerances), :mod:`~studies.pareto.results`
(the typed results: :class:`Front`, :class:`FrontPoint`, :class:`Dominance`, :class:`FrontSet`,
with ``to_dict()`` for JSON and CSV), :mod:`~studies.pareto.adapter` (solver interface, budgets,
provenance), :mod:`~studies.pareto.protection` (Dask multi-start), :mod:`~studies.pareto.front`
(eps grid, points, building a :class:`Front`), :mod:`~studies.pareto.network`,
:mod:`~studies.pareto.curve` (the exact 1-D conventional problem), :mod:`~studies.pareto.passive`,
:mod:`~studies.pareto.quality`, :mod:`~studies.pareto.dominance`, :mod:`~studies.pareto.nsga2`,
:mod:`~studies.pareto.output` and :mod:`~studies.pareto.run` (drivers). The public names are
re-exported here. Every driver takes one
:class:`~formulations.operating_point.OperatingPoint` (``point``; None is
:meth:`OperatingPoint.at() <formulations.operating_point.OperatingPoint.at>`).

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
(:class:`formulations.problems.pareto.ParetoProblem`), numpy RMS, constraint SWS <= SWS_pas,
unstable points infeasible; its evaluation budget is reported beside the IPOPT one.
"""
from __future__ import annotations

from .adapter import Budget, ScalarisedProblem, ipopt_solve, provenance
from .curve import PassiveCurve
from .dominance import dominance
from .front import eps_grid, finish, make_point
from .network import network_front
from .nsga2 import nsga2_front
from .output import PROVENANCE_FIELDS, markdown, plot, summary_rows, write_csv, write_outputs
from .passive import passive_front
from .protection import Protector, dask_client, protect_task, sobol
from .quality import front_ratios, hypervolume, is_monotone
from .results import AtBAPas, Dominance, Evaluations, Front, FrontPoint, FrontSet, PointMark
from .run import all_fronts, analyse, compute_front, preset_hints, run_fronts
from .settings import (DEFAULTS, DOMINANCE_RTOL, IPOPT_OPTIONS, NETWORKS, PASSIVE_GRID, PRINTED, REFERENCE_POINT,
                       REPAIR_RTOL)

__all__ = [
    # settings
    "DEFAULTS", "DOMINANCE_RTOL", "IPOPT_OPTIONS", "NETWORKS", "PASSIVE_GRID", "PRINTED", "REFERENCE_POINT",
    "REPAIR_RTOL",
    # typed results
    "AtBAPas", "Dominance", "Evaluations", "Front", "FrontPoint", "FrontSet", "PointMark",
    # adapter, protection
    "Budget", "ScalarisedProblem", "ipopt_solve", "provenance", "Protector", "dask_client", "protect_task", "sobol",
    # fronts
    "eps_grid", "finish", "make_point", "network_front", "PassiveCurve", "passive_front", "nsga2_front",
    # quality
    "dominance", "front_ratios", "hypervolume", "is_monotone",
    # outputs
    "PROVENANCE_FIELDS", "markdown", "plot", "summary_rows", "write_csv", "write_outputs",
    # drivers
    "all_fronts", "analyse", "compute_front", "preset_hints", "run_fronts",
]
