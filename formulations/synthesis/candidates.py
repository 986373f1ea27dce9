"""The networks step 3 tries: the atlas's of the function's degree, and the five-element biquadratic set.

:func:`atlas_candidates` takes the irreducible networks of :func:`formulations.atlas.enumerate_networks`
(one resistor today; a reducible network is a smaller one in disguise) with as many reactive
elements as the degree. :func:`biquadratic_candidates` adds, for degree two, every irreducible
series-parallel network and five-element bridge of four or five elements with two or more
resistors and two or three reactive elements -- the classes in which the non-regular biquadratics
of Jiang and Smith (2011) and of Chen, Wang, Li and Chen (2017) have their five-element
realisations -- named and written as the atlas names and writes its own.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from formulations.atlas import enumerate_networks
from formulations.atlas.enumerate import MAX_REACTIVE, bridge_trees, series_parallel_trees
from formulations.atlas.names import name, netlist_text
from formulations.atlas.tree import irreducible


@dataclass(frozen=True)
class Candidate:
    """A network to match: its name and netlist text."""

    name: str
    netlist: str
    n_resistors: int
    n_reactive: int


@lru_cache(maxsize=None)
def atlas_candidates(degree: int) -> tuple[Candidate, ...]:
    """The irreducible atlas networks with ``degree`` reactive elements (none above the atlas's four)."""
    if not 0 < degree <= MAX_REACTIVE:
        return ()
    return tuple(Candidate(n.name, n.netlist, 1, n.n_L + n.n_C) for n in enumerate_networks(degree)
                 if n.irreducible and n.n_L + n.n_C == degree)


#: (resistors, inductors, capacitors) of the multi-resistor networks tried for a biquadratic
BIQUADRATIC_COUNTS = ((2, 1, 1), (2, 2, 0), (2, 0, 2), (3, 1, 1), (3, 2, 0), (3, 0, 2),
                      (2, 2, 1), (2, 1, 2), (2, 3, 0), (2, 0, 3))


@lru_cache(maxsize=1)
def biquadratic_candidates() -> tuple[Candidate, ...]:
    """Series-parallel networks and bridges of 4-5 elements, >= 2 resistors, 2-3 reactive, irreducible."""
    out = []
    for counts in BIQUADRATIC_COUNTS:
        trees = [t for t in series_parallel_trees(counts) + bridge_trees(counts) if irreducible(t)]
        out += [Candidate(name(t), netlist_text(t), counts[0], counts[1] + counts[2]) for t in trees]
    return tuple(sorted(out, key=lambda c: (c.n_resistors + c.n_reactive, c.n_reactive, c.name)))


def default_candidates(degree: int) -> tuple[Candidate, ...]:
    """What step 3 tries for a function of ``degree`` when the caller gives no networks."""
    return atlas_candidates(degree) + (biquadratic_candidates() if degree == 2 else ())


__all__ = ["BIQUADRATIC_COUNTS", "Candidate", "atlas_candidates", "biquadratic_candidates", "default_candidates"]
