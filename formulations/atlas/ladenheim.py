"""The Ladenheim catalogue, rebuilt from the atlas's enumeration by two rules.

Ladenheim (1948; derived in full by Morelli, Cambridge thesis 2019, and Morelli and Smith, *Passive
Network Synthesis: An Approach to Classification*, SIAM 2019) lists the 108 networks of at most
two reactive elements and at most three resistors that realise the biquadratic impedances
(A s^2 + B s + C) / (D s^2 + E s + F), once every network that realises the same family of
functions as a smaller network has been removed. Starting from every network of 0..3 resistors
and 0..2 reactive elements (:func:`formulations.atlas.enumerate_networks` with ``min_resistors=0``,
each once up to isomorphism and the order of series blocks), the rules applied here are:

1. **Series-parallel merge.** Two elements of one kind in series or in parallel are one element
   (:attr:`AtlasNetwork.irreducible`): the network realises the family of the network with one
   element fewer.
2. **Family dimension.** A network of n elements whose realisable family has dimension below n
   (the rank of the Jacobian of its impedance, sampled at :data:`SAMPLES`, with respect to its
   element values, at generic values) has a redundant element: a continuum of element values
   realise each of its impedances, and its family is that of a smaller network (Morelli and Smith,
   Sec. 5.1: the networks of four resistors and one reactive element, which realise only bilinear
   functions; the Zobel-equivalent networks; the networks whose impedance has a coefficient among
   A, C, D, F forced to zero, and the bridges Y-Delta-equivalent to them).

The family dimension is exact: Z(s) and its derivatives dZ/dp_k = -dy_k(s) (v_i - v_j)^2 (v the
node voltages of a unit current into a, y_k the element's admittance) in rational arithmetic,
the rank by fraction-exact elimination, at two seeded random rational points (the generic rank
is the largest; it drops only on a set of measure zero). Sampling Z at m >= 5 points keeps the
rank of the coefficient map: a biquadratic that vanishes at five points is zero.
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from formulations.atlas.enumerate import AtlasNetwork, enumerate_networks
from formulations.atlas.graph import as_netlist

#: the sample frequencies of Z(s) (rational, away from every pole of a positive-real function)
SAMPLES = tuple(Fraction(k, 3) for k in (1, 2, 4, 5, 7, 9, 11, 13))
#: the published size of the catalogue
PUBLISHED_SIZE = 108
REDUCIBLE = "series-parallel merge: two same-kind elements in one series or parallel group"
REDUNDANT = "family dimension {d} below its {n} elements: a smaller network realises its family"


def _admittance(kind: str, value: Fraction, s: Fraction) -> Fraction:
    return {"R": 1 / value, "L": 1 / (s * value), "C": s * value}[kind]


def _d_admittance(kind: str, value: Fraction, s: Fraction) -> Fraction:
    return {"R": -1 / value ** 2, "L": -1 / (s * value ** 2), "C": s}[kind]


def _solve(matrix: list, rhs: list) -> list:
    """Gaussian elimination in exact arithmetic (the nodal matrix of a connected network is regular)."""
    n = len(rhs)
    m = [row[:] + [r] for row, r in zip(matrix, rhs)]
    for col in range(n):
        pivot = next(r for r in range(col, n) if m[r][col] != 0)
        m[col], m[pivot] = m[pivot], m[col]
        for r in range(n):
            if r != col and m[r][col] != 0:
                f = m[r][col] / m[col][col]
                m[r] = [a - f * b for a, b in zip(m[r], m[col])]
    return [m[i][n] / m[i][i] for i in range(n)]


def _rank(rows: list) -> int:
    m = [r[:] for r in rows]
    rank, cols = 0, len(m[0]) if m else 0
    for col in range(cols):
        pivot = next((r for r in range(rank, len(m)) if m[r][col] != 0), None)
        if pivot is None:
            continue
        m[rank], m[pivot] = m[pivot], m[rank]
        for r in range(len(m)):
            if r != rank and m[r][col] != 0:
                f = m[r][col] / m[rank][col]
                m[r] = [a - f * b for a, b in zip(m[r], m[rank])]
        rank += 1
    return rank


def impedance_jacobian(netlist, values: dict, s: Fraction) -> tuple[Fraction, list]:
    """Z(s) between a and b and its derivatives in the element values (netlist order), exactly.

    Examples
    --------
    >>> z, dz = impedance_jacobian("a-c:R c-b:L1", {"R": Fraction(2), "L1": Fraction(3)}, Fraction(1))
    >>> z, dz                      # Z = R + s L
    (Fraction(5, 1), [Fraction(1, 1), Fraction(1, 1)])
    """
    net = as_netlist(netlist)
    nodes = ["a", *net.internal_nodes]
    index = {n: i for i, n in enumerate(nodes)}
    g = [[Fraction(0)] * len(nodes) for _ in nodes]
    for e in net.elements:
        y = _admittance(e.kind, values[e.name], s)
        for p, q in ((e.node_p, e.node_n), (e.node_n, e.node_p)):
            if p in index:
                g[index[p]][index[p]] += y
                if q in index:
                    g[index[p]][index[q]] -= y
    v = _solve(g, [Fraction(1)] + [Fraction(0)] * (len(nodes) - 1))
    volt = lambda n: Fraction(0) if n == "b" else v[index[n]]
    dz = [-_d_admittance(e.kind, values[e.name], s) * (volt(e.node_p) - volt(e.node_n)) ** 2 for e in net.elements]
    return v[0], dz


def family_dimension(netlist, seed: int = 0) -> int:
    """The dimension of the family of impedances a network realises (at generic element values).

    Examples
    --------
    >>> family_dimension("a-c:R1 c-b:R2")            # two resistors in series: one resistance
    1
    >>> family_dimension("a-c:R1 c-b:L1 a-b:R2")     # (R1 + s L1) | R2: three free parameters
    3
    """
    net = as_netlist(netlist)
    rng = random.Random(seed)
    best = 0
    for _ in range(2):
        values = {n: Fraction(rng.randint(2, 97), rng.randint(2, 97)) for n in net.names}
        best = max(best, _rank([impedance_jacobian(net, values, s)[1] for s in SAMPLES]))
    return best


@dataclass(frozen=True)
class Ladenheim:
    """The catalogue rebuilt: the networks kept and, for each removed one, the rule that removed it."""

    kept: tuple[AtlasNetwork, ...]
    removed: tuple[tuple[AtlasNetwork, str], ...]
    dimension: dict

    def by_elements(self) -> dict[int, int]:
        """{number of elements: networks kept}."""
        out: dict[int, int] = {}
        for n in self.kept:
            out[n.n_elements] = out.get(n.n_elements, 0) + 1
        return dict(sorted(out.items()))

    def redundant(self) -> list[AtlasNetwork]:
        """The irreducible networks removed by the family-dimension rule."""
        return [n for n, why in self.removed if why != REDUCIBLE]

    def to_dict(self) -> dict:
        return {"kept": [n.name for n in self.kept], "by_elements": self.by_elements(),
                "removed": [{"name": n.name, "rule": why} for n, why in self.removed],
                "published_size": PUBLISHED_SIZE}


@lru_cache(maxsize=1)
def ladenheim() -> Ladenheim:
    """The Ladenheim catalogue from the enumeration by the two rules of the module docstring.

    Examples
    --------
    >>> cat = ladenheim()
    >>> len(cat.kept), cat.by_elements()
    (108, {1: 3, 2: 6, 3: 16, 4: 34, 5: 49})
    """
    kept, removed, dims = [], [], {}
    for net in enumerate_networks(max_reactive=2, max_resistors=3, min_resistors=0):
        if not net.irreducible:
            removed.append((net, REDUCIBLE))
            continue
        d = dims[net.name] = family_dimension(net.netlist)
        if d < net.n_elements:
            removed.append((net, REDUNDANT.format(d=d, n=net.n_elements)))
        else:
            kept.append(net)
    return Ladenheim(tuple(kept), tuple(removed), dims)


__all__ = ["Ladenheim", "PUBLISHED_SIZE", "REDUCIBLE", "SAMPLES", "family_dimension", "impedance_jacobian",
           "ladenheim"]
