"""Every atlas optimum evaluated again in exact rational arithmetic (:mod:`formulations.h2.exact`).

The numpy path is accurate on the nine presets over the paper's box, but not on every network
there: where a tiny resistor sits beside a capacitor (R C ~ 1e-16 s) the outputs are differences
of states scaled by 1/R and lose up to 5 digits inside the paper's box and all of them in the wide
box, and a multi-start optimiser seeks such points out (they look good). So each optimum is
evaluated exactly as well. Where the two agree to :data:`EXACT_RTOL` nothing changes; where they
do not, the record takes the exact RMS, J and feasibility -- the truth about the design the
optimiser found -- and keeps the numpy path's RMS beside them. The checks are a checkpoint of
their own (``atlas_exact.jsonl``), so a run with solves from before the check is checked without
solving again. For the explorers of :data:`REPAIRED_EXPLORERS`, a record the numpy path finds feasible
and the exact check does not is moved back inside on exact numbers (:mod:`.exact_repair`); the record
then takes the repaired values, marked ``+exact`` in its ``best_start``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

from formulations.h2.lyapunov import RMS
from formulations.model.netlist import Netlist
from formulations.problems import table2 as t2
from solvers.problem import Evaluation

from ..store import JsonlStore
from .record import NetworkResult

#: the largest relative difference of the numpy RMS from the exact one that leaves a record as it is
EXACT_RTOL = 1e-6
#: the explorers whose records the exact check repairs (the shipped runs' explorer keeps its records)
REPAIRED_EXPLORERS = ("nested",)


@dataclass(frozen=True)
class ExactCheck:
    """The exact RMS at one record's optimum (``None`` where the exact loop is not stable)."""

    result_key: tuple
    rms: RMS | None
    max_rel_error: float | None
    cpu_s: float
    #: ``{"values", "rms"}`` of the exact repair (:mod:`.exact_repair`) where one was made and succeeded
    repaired: dict | None = None

    def key(self) -> tuple:
        return self.result_key

    @property
    def agrees(self) -> bool:
        return self.max_rel_error is not None and self.max_rel_error <= EXACT_RTOL

    def to_dict(self) -> dict:
        out = {"result_key": list(self.result_key), "rms": None if self.rms is None else self.rms.to_dict(),
               "max_rel_error": self.max_rel_error, "cpu_s": self.cpu_s}
        if self.repaired is not None:
            out["repaired"] = {"values": dict(self.repaired["values"]), "rms": self.repaired["rms"].to_dict()}
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "ExactCheck":
        rep = d.get("repaired")
        return cls(_tuples(d["result_key"]), None if d["rms"] is None else RMS.from_dict(d["rms"]),
                   None if d["max_rel_error"] is None else float(d["max_rel_error"]), float(d["cpu_s"]),
                   None if rep is None else {"values": dict(rep["values"]), "rms": RMS.from_dict(rep["rms"])})


def _tuples(x):
    """JSON's lists back to the key's tuples, at every depth."""
    return tuple(_tuples(v) for v in x) if isinstance(x, list) else x


class ExactStore(JsonlStore):
    """The exact checks, keyed by the result key of the record they check."""

    kind = ExactCheck


def exact_rms_at(netlist: Netlist, values: dict, point) -> RMS | None:
    """The exact RMS of ``netlist`` at ``values`` (SI) in ``point``'s loop (None where it is not stable)."""
    from formulations.h2.exact import exact_rms

    ex = exact_rms(netlist, values, vehicle=point.vehicle, road=point.road)
    return None if ex is None else RMS(ex["BA"], ex["SWS"], ex["DTL"])


def check(result: NetworkResult) -> ExactCheck:
    """The exact RMS at ``result``'s values and the numpy path's largest relative difference from it."""
    t0 = time.process_time()
    point = result.point
    rms = exact_rms_at(Netlist.parse(result.netlist), result.values, point)
    if rms is None or result.rms is None:
        err = None if (rms is None) != (result.rms is None) else 0.0
    else:
        err = max(abs(result.rms[k] / rms[k] - 1.0) for k in rms)
    repaired = None
    if result.explorer in REPAIRED_EXPLORERS and result.feasible and not _feasible(result, rms):
        from .exact_repair import repair

        found = repair(result.netlist, result.values, point)
        repaired = None if found is None else {"values": found[0], "rms": found[1]}
    return ExactCheck(result.key(), rms, err, time.process_time() - t0, repaired)


def _evaluation(result: NetworkResult, rms: RMS) -> Evaluation:
    problem = t2.table2_problem(Netlist.parse(result.netlist), result.point)
    return Evaluation(*problem.objective_and_constraints(rms))


def _feasible(result: NetworkResult, rms: RMS | None) -> bool:
    return rms is not None and _evaluation(result, rms).feasible


def apply(result: NetworkResult, exact: ExactCheck | None) -> NetworkResult:
    """``result`` with the exact check attached; where the numpy path was off, the exact RMS, J and
    feasibility in place of its own."""
    if exact is None:
        return result
    if exact.repaired is None and (exact.agrees or (exact.rms is None and result.rms is None)):
        return replace(result, exact_rel_error=exact.max_rel_error)
    numeric = None if result.rms is None else result.rms.to_dict()
    err = exact.max_rel_error if exact.max_rel_error is not None else math.inf
    if exact.repaired is not None:
        ev = _evaluation(result, exact.repaired["rms"])
        return replace(result, values=dict(exact.repaired["values"]), rms=exact.repaired["rms"], J=float(ev.f),
                       feasible=ev.feasible, violation=float(ev.violation), best_start=f"{result.best_start}+exact",
                       exact_rel_error=err, numeric_rms=numeric)
    if exact.rms is None:
        return replace(result, feasible=False, J=None, violation=None, rms=None, exact_rel_error=math.inf,
                       numeric_rms=numeric, reduction=None)
    ev = _evaluation(result, exact.rms)
    return replace(result, feasible=ev.feasible, J=float(ev.f), violation=float(ev.violation), rms=exact.rms,
                   exact_rel_error=err, numeric_rms=numeric, reduction=result.reduction if ev.feasible else None)


__all__ = ["EXACT_RTOL", "REPAIRED_EXPLORERS", "ExactCheck", "ExactStore", "apply", "check", "exact_rms_at"]
