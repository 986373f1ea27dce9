"""The networks step 3 tries: the atlas's of the function's degree, and the five-element biquadratic set.

:func:`atlas_candidates` takes the irreducible networks of :func:`formulations.atlas.enumerate_networks`
(one resistor today; a reducible network is a smaller one in disguise) with as many reactive
elements as the degree. :func:`biquadratic_candidates` adds, for a non-regular biquadratic (its real
part's minimum at a finite frequency for both Y and 1/Y), the irreducible networks of four or five
elements with two or more resistors where such a function can have a realisation: the five-element
bridges with two reactive elements (Chen, Wang, Li and Chen 2017) and the series-parallel networks
and bridges with three -- not the series-parallel ones with two, whose biquadratics are all regular
(Jiang and Smith 2011; 588 random samples of them here, none non-regular). Named and written as
the atlas names and writes its own.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from formulations.atlas import enumerate_networks
from formulations.atlas.enumerate import bridge_trees, series_parallel_trees
from formulations.atlas.names import name, netlist_text
from formulations.atlas.tree import irreducible


@dataclass(frozen=True)
class Candidate:
    """A network to match: its name and netlist text."""

    name: str
    netlist: str
    n_resistors: int
    n_reactive: int


#: the largest degree whose one-resistor atlas networks are tried: Atlas II goes to five reactive elements,
#: but fitting its 828 irreducible one-resistor networks of five took the synthesis of the degree-5 bound
#: optimum from 2.3 s to 653 s (at load 5), and none matched; a degree-5 function goes from the preamble
#: to Bott-Duffin as before
ATLAS_MAX_DEGREE = 4


@lru_cache(maxsize=None)
def atlas_candidates(degree: int) -> tuple[Candidate, ...]:
    """The irreducible one-resistor atlas networks with ``degree`` reactive elements (none above
    :data:`ATLAS_MAX_DEGREE`)."""
    if not 0 < degree <= ATLAS_MAX_DEGREE:
        return ()
    return tuple(Candidate(n.name, n.netlist, 1, n.n_L + n.n_C) for n in enumerate_networks(degree)
                 if n.irreducible and n.n_L + n.n_C == degree)


#: (resistors, inductors, capacitors) of the multi-resistor networks tried for a biquadratic
BIQUADRATIC_COUNTS = ((3, 1, 1), (3, 2, 0), (3, 0, 2), (2, 2, 1), (2, 1, 2), (2, 3, 0), (2, 0, 3))
#: the matcher's effort on them (starts, iterations, second round): there are many, a match converges fast,
#: and a second round over all of them (64 starts, 400 iterations) took the bound optima's synthesis from
#: 2.9 s to 13 s for no match
BIQUADRATIC_EFFORT = (8, 80, None)


@lru_cache(maxsize=1)
def biquadratic_candidates() -> tuple[Candidate, ...]:
    """Bridges with 2 reactive elements and 3 resistors; networks of 3 reactive elements and 2 resistors."""
    out = []
    for counts in BIQUADRATIC_COUNTS:
        sp_trees = series_parallel_trees(counts) if counts[1] + counts[2] == 3 else ()
        trees = [t for t in tuple(sp_trees) + bridge_trees(counts) if irreducible(t)]
        out += [Candidate(name(t), netlist_text(t), counts[0], counts[1] + counts[2]) for t in trees]
    return tuple(sorted(out, key=lambda c: (c.n_resistors + c.n_reactive, c.n_reactive, c.name)))


def default_candidates(degree: int) -> tuple[Candidate, ...]:
    """What step 3 tries for a function of ``degree`` when the caller gives no networks."""
    return atlas_candidates(degree) + (biquadratic_candidates() if degree == 2 else ())


__all__ = ["ATLAS_MAX_DEGREE", "BIQUADRATIC_COUNTS", "BIQUADRATIC_EFFORT", "Candidate", "atlas_candidates", "biquadratic_candidates", "default_candidates"]
