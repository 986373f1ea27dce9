"""The smallest network of each bound degree: the question the structure-immittance literature asks.

The passive bound of degree n (:func:`studies.run_bound`) is the best J of any positive-real
admittance of McMillan degree at most n, so no passive network of n reactive elements does
better. For each degree n >= 1 the *smallest* atlas network that attains it is the feasible
network of at most n reactive elements whose optimum is within :data:`ATTAIN_RTOL` (relative) of
the bound, with the fewest elements, then the fewest resistors (then the least J, then the name);
where none does, the network of at most n reactive elements closest to the bound (least J) and its
remaining gap are given instead; networks whose J is within :data:`TIE_RTOL` of that least J are a tie,
which the fewest elements, then resistors, break (a larger network whose extra element sits on a
bound, an open or a short, realises the same optimum and may differ from it only by rounding). A
network of more reactive elements may pass below the bound of n (its degree is higher): it does not
attain that bound, it exceeds it, and is not considered.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from formulations.errors import InputError
from formulations.operating_point import OperatingPoint

#: an atlas optimum "attains" the bound of a degree within this, relative
ATTAIN_RTOL = 1e-4
#: two optima are the same within this, relative (the atlas's engine comparison uses the same)
TIE_RTOL = 1e-6


@dataclass(frozen=True)
class Smallest:
    """The smallest network attaining the bound of ``degree`` (``attains``), or the closest one.

    ``gap`` is J / bound - 1 of the network given (negative beyond the solvers' tolerance would mean that
    the bound's search missed an optimum: the network has at most ``degree`` reactive elements).
    """

    degree: int
    bound_J: float
    attains: bool
    name: str | None
    netlist: str | None
    J: float | None
    values: dict
    n_R: int | None
    n_L: int | None
    n_C: int | None
    gap: float | None

    @property
    def n_elements(self) -> int | None:
        return None if self.name is None else self.n_R + self.n_L + self.n_C

    def to_dict(self) -> dict:
        return {"degree": self.degree, "bound_J": self.bound_J, "attains": self.attains, "name": self.name,
                "netlist": self.netlist, "J": self.J, "values_SI": dict(self.values), "n_elements": self.n_elements,
                "n_R": self.n_R, "n_L": self.n_L, "n_C": self.n_C, "gap": self.gap}


def _load(bound):
    """(operating point dict, {degree: J}) of a BoundResult, a bound.json dict, or its path."""
    if hasattr(bound, "degrees") and hasattr(bound, "point"):
        return bound.point.to_dict(), {d.n: d.J for d in bound.degrees}
    if not isinstance(bound, dict):
        path = Path(bound)
        if not path.is_file():
            raise InputError(f"bound file {path} does not exist")
        try:
            bound = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise InputError(f"bound file {path} is not JSON: {exc}") from None
    try:
        return bound["operating_point"], {int(d["n"]): d["J"] for d in bound["degrees"] if not d.get("active")}
    except (KeyError, TypeError, ValueError):
        raise InputError("the bound is not a bound.json (no operating point and degrees)") from None


def bound_by_degree(bound, point: OperatingPoint, against: str = "the atlas's") -> dict[int, float]:
    """{degree: passive bound J} of ``bound`` (see :func:`_load`), checked to be at ``point`` (the box
    aside: the bound has none; ``against`` names whose point that is, for the error).

    Examples
    --------
    >>> point = OperatingPoint.at()
    >>> bound_by_degree({"operating_point": point.to_dict(), "degrees": [{"n": 1, "J": 0.82}]}, point)
    {1: 0.82}
    """
    theirs, degrees = _load(bound)
    try:
        other = OperatingPoint.from_dict(theirs).replace(box=point.box)
    except (KeyError, TypeError, ValueError, AttributeError):
        raise InputError("the bound is not a bound.json (its operating point is not readable)") from None
    if other.key() != point.key():
        raise InputError(f"the bound was computed at another operating point than {against}")
    return {n: float(J) for n, J in sorted(degrees.items()) if J is not None}


def smallest_networks(networks, bound_J: dict) -> tuple[Smallest, ...]:
    """The :class:`Smallest` of each degree n >= 1 of ``bound_J`` over atlas ``networks`` (dicts of
    ``atlas.json``, i.e. :meth:`NetworkResult.to_dict`; a missing ``n_R`` is one resistor).

    Examples
    --------
    >>> nets = [{"name": "R | C1", "netlist": "a-b:R a-b:C1", "feasible": True, "J": 0.82, "values": {},
    ...          "n_L": 0, "n_C": 1}]
    >>> nets.append({"name": "C1 + (R | L1)", "netlist": "a-c:C1 c-b:R c-b:L1", "feasible": True, "J": 0.81,
    ...              "values": {}, "n_L": 1, "n_C": 1})
    >>> [(x.degree, x.attains, x.name) for x in smallest_networks(nets, {1: 0.82, 2: 0.80})]
    [(1, True, 'R | C1'), (2, False, 'C1 + (R | L1)')]
    """
    feasible = [r for r in networks if r.get("feasible") and r.get("J") is not None]
    size = lambda r: (int(r.get("n_R", 1)) + int(r["n_L"]) + int(r["n_C"]), int(r.get("n_R", 1)))
    out = []
    for n, J_bound in sorted(bound_J.items()):
        if n < 1:
            continue
        of_degree = [r for r in feasible if int(r["n_L"]) + int(r["n_C"]) <= n]
        attaining = [r for r in of_degree if r["J"] <= J_bound * (1 + ATTAIN_RTOL)]
        pick = min(attaining, key=lambda r: (*size(r), r["J"], r["name"]), default=None)
        if pick is None and of_degree:
            J_least = min(r["J"] for r in of_degree)
            tied = [r for r in of_degree if r["J"] <= J_least + abs(J_least) * TIE_RTOL]
            pick = min(tied, key=lambda r: (*size(r), r["J"], r["name"]))
        if pick is None:
            out.append(Smallest(n, J_bound, False, None, None, None, {}, None, None, None, None))
            continue
        out.append(Smallest(n, J_bound, bool(attaining), pick["name"], pick["netlist"], float(pick["J"]),
                            dict(pick.get("values") or {}), int(pick.get("n_R", 1)), int(pick["n_L"]),
                            int(pick["n_C"]), float(pick["J"]) / J_bound - 1))
    return tuple(out)


__all__ = ["ATTAIN_RTOL", "TIE_RTOL", "Smallest", "bound_by_degree", "smallest_networks"]
