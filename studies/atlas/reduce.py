"""What an optimum reduces to: elements at a bound replaced by a short or an open circuit.

An inductor or resistor at its lower bound behaves as a short, a capacitor at its lower bound or a
resistor at its upper bound as an open (:func:`formulations.atlas.reduction_candidates`), here
within :data:`CANDIDATE_DECADES` of the bound: IPOPT stops short of a bound along a direction in
which J is all but flat (an inductor at 1.3e-9 H where the bound is 1e-9), and the J test below,
not the distance, decides whether the element acts as a short or an open. Each
candidate is tried alone on the current network (:func:`formulations.atlas.replace_elements`), the
reduced network is re-evaluated by the numpy path at the remaining values, and the replacement is
kept if J changes by less than :data:`J_RTOL` relative to the optimum's J and no constraint
ratio exceeds 1 by more than :data:`G_TOL`; after a kept replacement the candidates are tried
again, until none is kept. Candidates are tried in name order, so the result is deterministic.

A replacement that leaves the terminals joined ("short") or apart ("open") is never kept: with
the motor terminals locked, or with the network carrying no current, the resistor that is the
loop's only damper is gone, so the loop (masses and springs) is undamped and has no RMS.
"""
from __future__ import annotations

import math

import numpy as np

from formulations.atlas import canonical_name, reduction_candidates, replace_elements
from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint
from formulations.problems.table2 import table2_problem

from .record import Reduction

#: elements within this many decades (log10) of a bound are tried
CANDIDATE_DECADES = 0.5
#: a replacement is kept where J changes by less than this, relative to the optimum's J
J_RTOL = 1e-4
#: ... and no ratio BA/BA_pas, SWS/SWS_pas, DTL/DTL_pas exceeds 1 by more than this
G_TOL = 1e-4
#: why a reduction to a bare short or open is never kept
TERMINAL_REASONS = {
    "short": "motor terminals locked: the loop keeps no damper and has no RMS",
    "open": "the network carries no current: a spring without a damper, the loop has no RMS",
}


def evaluate_network(netlist: Netlist, values: dict, point: OperatingPoint) -> tuple[float | None, np.ndarray | None]:
    """(J, g) of the Table 2 problem for ``netlist`` at ``values`` by the numpy path; (None, None) where
    the loop is not stable."""
    t = table2_problem(netlist, point)
    rms = t.rms([math.log10(values[n]) for n in t.names])
    if rms is None:
        return None, None
    J, g = t.objective_and_constraints(rms)
    return float(J), g


def reduce_optimum(netlist: Netlist, values: dict, J: float, point: OperatingPoint) -> tuple[Reduction, int]:
    """The reduced network of an optimum and the number of evaluations it took.

    Parameters
    ----------
    netlist, values
        The network and its optimal element values (SI).
    J
        The optimum's objective (the reference for :data:`J_RTOL`).
    point
        Operating point (its box decides which elements sit on a bound).

    Examples
    --------
    A resistor in parallel with a capacitor at its lower bound: the capacitor is an open, and the
    resistor alone keeps the same J.

    >>> net, point = Netlist.parse("a-b:R a-b:C1"), OperatingPoint.at()
    >>> J, _ = evaluate_network(net, {"R": 1e-3, "C1": 1e-9}, point)
    >>> reduce_optimum(net, {"R": 1e-3, "C1": 1e-9}, J, point)[0].name
    'R'
    """
    current, vals = netlist, dict(values)
    replaced: dict[str, str] = {}
    rejected: dict[str, str] = {}
    n_evals = 0
    J_now = J
    progress = True
    while progress:
        progress = False
        for name, kind in sorted(reduction_candidates(vals, point.box, CANDIDATE_DECADES).items()):
            reduced = replace_elements(current, {name: kind})
            if isinstance(reduced, str):
                rejected[name] = f"{kind} -> {reduced}: {TERMINAL_REASONS[reduced]}"
                continue
            kept = {k: vals[k] for k in reduced.names}
            J_red, g = evaluate_network(reduced, kept, point)
            n_evals += 1
            if J_red is None:
                rejected[name] = f"{kind}: the reduced loop is not stable"
                continue
            change = abs(J_red - J) / abs(J)
            if change >= J_RTOL or np.max(g) > G_TOL:
                rejected[name] = f"{kind}: J changes by {change:.2e}, max constraint {np.max(g):.2e}"
                continue
            replaced[name] = kind
            for gone in sorted(set(vals) - set(kept) - {name}):
                replaced[gone] = "dropped"  # no longer on any a-b path once `name` is replaced
            rejected.pop(name, None)
            current, vals, J_now = reduced, kept, J_red
            progress = True
            break
    rejected = {k: v for k, v in rejected.items() if k in vals}
    return Reduction(canonical_name(current), current.text(), J_now, replaced, rejected), n_evals


__all__ = ["CANDIDATE_DECADES", "G_TOL", "J_RTOL", "evaluate_network", "reduce_optimum"]
