"""The bound's optima as starts of the limit fronts: the Table 2 point of the front of degree n (BA <=
BA_pas, the point of least DTL) is the bound's problem without its DTL <= DTL_pas constraint, so the
bound's optimum of degree n (:func:`studies.run_bound`) is a feasible start there, in the same form."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from formulations.bound import BoundSpec, bound_problem
from formulations.errors import InputError
from formulations.operating_point import OperatingPoint

from ..atlas.smallest import bound_by_degree
from ..files import read_json

#: the J a seed's x gives at the operating point must be its file's J within this (a bound of another
#: model or version is refused, not used)
SEED_RTOL = 1e-9


@dataclass(frozen=True)
class BoundSeed:
    """The bound's optimum of one degree: its J (DTL / DTL_pas at BA <= BA_pas, SWS <= SWS_pas), the
    branch that won (``spec``) and its parameters ``x`` in the bound's passive form."""

    degree: int
    J: float
    spec: BoundSpec
    x: tuple[float, ...]

    def to_dict(self) -> dict:
        return {"degree": self.degree, "J": self.J, "branch": self.spec.branch, "x": list(self.x)}


def _as_dict(bound) -> dict:
    if hasattr(bound, "to_dict") and hasattr(bound, "degrees"):
        return bound.to_dict()
    if isinstance(bound, dict):
        return bound
    if isinstance(bound, (str, Path)):
        return read_json(bound, "bound file")
    raise InputError(f"the bound must be a BoundResult, a bound.json dict or its path, got {type(bound).__name__}")


def bound_seeds(bound, point: OperatingPoint) -> dict[int, BoundSeed]:
    """{degree: :class:`BoundSeed`} of the passive chain of ``bound`` (a :class:`studies.BoundResult`, the
    dict of its ``bound.json`` or that file's path), checked to be at ``point`` (the element box aside:
    the bound has none) and each optimum re-evaluated there (its J within :data:`SEED_RTOL`).

    Raises
    ------
    formulations.InputError
        Not a bound result, another operating point, or an optimum whose parameters do not give its J.

    Examples
    --------
    >>> import numpy as np
    >>> point = OperatingPoint.at()
    >>> x = bound_problem(BoundSpec(0), point).damper_start(860.6)           # the baseline damper: J = 1
    >>> seeds = bound_seeds({"operating_point": point.to_dict(),
    ...                      "degrees": [{"n": 0, "J": 1.0, "branch": "proper", "x": x.tolist()}]}, point)
    >>> seeds[0].spec, round(seeds[0].J, 12)
    (BoundSpec(degree=0, branch='proper', active=False), 1.0)
    """
    data = _as_dict(bound)
    J = bound_by_degree(data, point, "the limit fronts'")
    out = {}
    for d in data["degrees"]:
        if d.get("active") or d.get("J") is None or d.get("x") is None:
            continue
        try:
            n, spec = int(d["n"]), BoundSpec(int(d["n"]), d.get("branch") or "proper")
            x = np.asarray(d["x"], dtype=float)
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"the bound's degree entry is not readable ({type(exc).__name__}: {exc})") from None
        prob = bound_problem(spec, point)
        if x.shape != (prob.dim,):
            raise InputError(f"the bound's optimum of degree {n} has {x.size} parameters, {spec} has {prob.dim}")
        rms = prob.rms(x)
        got = None if rms is None else prob.objective_and_constraints(rms)[0]
        if got is None or not math.isclose(got, J[n], rel_tol=SEED_RTOL):
            raise InputError(f"the bound's optimum of degree {n} gives J {got} here, not its {J[n]!r}: "
                             "a bound of another model or version")
        out[n] = BoundSeed(n, float(J[n]), spec, tuple(float(v) for v in x))
    return out


__all__ = ["SEED_RTOL", "BoundSeed", "bound_seeds"]
