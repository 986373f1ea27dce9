"""Families: the networks whose optima reduce to the same design.

Two feasible networks are in one family if their optima reduce to the same canonical network
(:attr:`NetworkResult.reduces_to`) and their J agree within :data:`FAMILY_RTOL` (relative, to the
family's best). The number of families is the number of distinct optimal designs the atlas holds.
"""
from __future__ import annotations

from dataclasses import dataclass

from .record import NetworkResult

FAMILY_RTOL = 1e-4


@dataclass(frozen=True)
class Family:
    """One optimal design: the reduced network, its best J, and the networks that reach it (best first)."""

    reduces_to: str
    netlist: str
    J: float
    members: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.members)

    def to_dict(self) -> dict:
        return {"reduces_to": self.reduces_to, "netlist": self.netlist, "J": self.J, "size": self.size,
                "members": list(self.members)}


def families(results) -> tuple[Family, ...]:
    """The families of the feasible results, by best J.

    Examples
    --------
    >>> families([])
    ()
    """
    by_name: dict[str, list[NetworkResult]] = {}
    for r in results:
        if r.feasible and r.reduction is not None:
            by_name.setdefault(r.reduction.name, []).append(r)
    out = []
    for name, group in by_name.items():
        group.sort(key=lambda r: (r.J, r.name))
        start = 0
        for i in range(1, len(group) + 1):
            if i == len(group) or group[i].J > group[start].J * (1 + FAMILY_RTOL):
                head = group[start]
                out.append(Family(name, head.reduction.netlist, head.J, tuple(r.name for r in group[start:i])))
                start = i
    return tuple(sorted(out, key=lambda f: (f.J, f.reduces_to)))


def family_of(fams) -> dict[str, int]:
    """{network name: index of its family in ``fams``}."""
    return {m: i for i, f in enumerate(fams) for m in f.members}


__all__ = ["FAMILY_RTOL", "Family", "families", "family_of"]
