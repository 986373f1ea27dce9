"""Every network of 1..3 resistors, 0..5 reactive elements and at most six elements, each once.

A canonical tree (:mod:`.tree`) is a leaf, a series or a parallel node, or a bridge whose five
arms are any networks. Up to six elements these are *all* two-terminal networks whose every
element carries current: the graph of such a network with the terminal pair joined by one more
edge is two-connected, its three-connected components have at least six edges with that one, and
the only one with at most seven is K4 -- the Wheatstone bridge, whose arms may hold sub-networks
(a bridge with an element in series with one arm) and which may sit in series or in parallel with
more (a bridge with an element across its terminals: K4 with the terminals on two of its nodes).
The first other component (the wheel on five nodes) needs seven elements.
"""
from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass
from functools import lru_cache

from formulations.atlas.names import canonical_name, name, netlist_text
from formulations.atlas.tree import Node, Tree, bridge, irreducible, key
from formulations.errors import InputError
from formulations.paper.presets import PRESETS

#: the largest set the enumerator builds (the ranges of its three arguments)
MAX_REACTIVE = 5
MAX_RESISTORS = 3
MAX_ELEMENTS = 6
_KINDS = "RLC"
_BRIDGE_ARMS = 5


@dataclass(frozen=True)
class AtlasNetwork:
    """One network of the atlas: its canonical name, netlist and structure flags.

    ``series_parallel`` is False for a network with a bridge anywhere in it; ``n_R`` is the number
    of resistors (1 for every network of the one-resistor atlas, the default).
    """

    name: str
    netlist: str
    n_L: int
    n_C: int
    series_parallel: bool
    irreducible: bool
    paper_name: str | None
    n_R: int = 1

    @property
    def n_reactive(self) -> int:
        return self.n_L + self.n_C

    @property
    def n_elements(self) -> int:
        return self.n_R + self.n_L + self.n_C

    def to_dict(self) -> dict:
        return asdict(self)


def _sub_counts(counts):
    """The nonzero count vectors strictly below ``counts`` (what one of >= 2 children can hold)."""
    return [c for c in itertools.product(*(range(n + 1) for n in counts)) if 0 < sum(c) < sum(counts)]


def _fits(sub, left) -> bool:
    return all(a <= b for a, b in zip(sub, left))


def _minus(left, sub) -> tuple:
    return tuple(b - a for a, b in zip(sub, left))


@lru_cache(maxsize=None)
def _rooted(counts: tuple, op: str) -> tuple:
    """Canonical trees with kind counts ``counts`` (R, L, C) whose root is ``op``: ``"leaf"``,
    ``"+"``, ``"|"`` or ``"bridge"``. Each multiset of children of a series or parallel node is
    built once: children are picked in non-decreasing order of their index in ``items``."""
    n = sum(counts)
    if op == "leaf":
        return (_KINDS[counts.index(1)],) if n == 1 else ()
    if op == "bridge":
        return _bridges(counts)
    if n < 2:
        return ()
    blocks = ("leaf", "|" if op == "+" else "+", "bridge")
    groups = [(sub, trees) for sub in _sub_counts(counts)
              if (trees := [t for root in blocks for t in _rooted(sub, root)])]
    out = []

    def pick(group, first, left, chosen):
        # (group, first): the smallest (count vector, tree) index a next child may take
        if not any(left):
            if len(chosen) >= 2:
                out.append(Node(op, tuple(sorted(chosen, key=key))))
            return
        for g in range(group, len(groups)):
            sub, trees = groups[g]
            if _fits(sub, left):
                rest = _minus(left, sub)
                for i in range(first if g == group else 0, len(trees)):
                    pick(g, i, rest, chosen + [trees[i]])

    pick(0, 0, counts, [])
    return tuple(sorted(out, key=key))


@lru_cache(maxsize=None)
def _all(counts: tuple) -> tuple:
    """Every canonical tree with kind counts ``counts``."""
    return tuple(t for op in ("leaf", "+", "|", "bridge") for t in _rooted(counts, op))


def _arm_counts(counts, arms):
    """Ordered ways to share ``counts`` among ``arms`` arms, each non-empty."""
    if arms == 1:
        yield (counts,)
        return
    for sub in itertools.product(*(range(n + 1) for n in counts)):
        if 0 < sum(sub) <= sum(counts) - (arms - 1):
            for rest in _arm_counts(_minus(counts, sub), arms - 1):
                yield (sub, *rest)


@lru_cache(maxsize=None)
def _bridges(counts: tuple) -> tuple:
    """Every canonical bridge with kind counts ``counts`` (arms: any canonical trees)."""
    if sum(counts) < _BRIDGE_ARMS:
        return ()
    found = set()
    for shares in _arm_counts(counts, _BRIDGE_ARMS):
        for arms in itertools.product(*(_all(c) for c in shares)):
            found.add(bridge(arms, name))
    return tuple(sorted(found, key=key))


def series_parallel_trees(counts: tuple) -> tuple:
    """All canonical series-parallel trees with (R, L, C) counts ``counts``."""
    return tuple(t for t in _all(tuple(counts)) if _series_parallel(t))


def bridge_trees(counts: tuple) -> tuple:
    """All canonical trees with (R, L, C) counts ``counts`` that hold a bridge."""
    return tuple(t for t in _all(tuple(counts)) if not _series_parallel(t))


def _series_parallel(tree: Tree) -> bool:
    return isinstance(tree, str) or (tree.op != "bridge" and all(_series_parallel(c) for c in tree.children))


@lru_cache(maxsize=1)
def _paper_names() -> dict:
    return {canonical_name(text): z for z, text in PRESETS.items()}


def _network(tree: Tree, counts: tuple) -> AtlasNetwork:
    text = name(tree)
    n_r, n_l, n_c = counts
    return AtlasNetwork(text, netlist_text(tree), n_l, n_c, _series_parallel(tree), irreducible(tree),
                        _paper_names().get(text), n_r)


def _check(label: str, value, low: int, high: int):
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise InputError(f"{label} must be an integer from {low} to {high}, got {value!r}")


def enumerate_networks(max_reactive: int = 4, max_resistors: int = 1, max_elements: int | None = None, *,
                       min_resistors: int = 1) -> tuple[AtlasNetwork, ...]:
    """Every network of ``min_resistors``..``max_resistors`` resistors, 0..``max_reactive``
    inductors and capacitors and at most ``max_elements`` elements.

    Parameters
    ----------
    max_reactive : int, default 4
        0..5.
    max_resistors : int, default 1
        1..3 (the default is the one-resistor atlas: ``enumerate_networks(4)`` is its 720 networks).
    max_elements : int, optional
        1..6; default ``max_reactive + max_resistors`` capped at 6.
    min_resistors : int, default 1
        0..``max_resistors`` (0 adds the lossless networks, e.g. for the Ladenheim catalogue).

    Returns
    -------
    tuple of AtlasNetwork
        Ordered by number of resistors, of reactive elements, of inductors, then by name: the
        networks of fewer resistors are a prefix.

    Examples
    --------
    >>> [n.name for n in enumerate_networks(1)]
    ['R', 'R + C1', 'R | C1', 'R + L1', 'R | L1']
    >>> [n.name for n in enumerate_networks(0, 2)]
    ['R', 'R1 + R2', 'R1 | R2']
    """
    _check("max_reactive", max_reactive, 0, MAX_REACTIVE)
    _check("max_resistors", max_resistors, 1, MAX_RESISTORS)
    _check("min_resistors", min_resistors, 0, max_resistors)
    if max_elements is None:
        max_elements = min(max_reactive + max_resistors, MAX_ELEMENTS)
    _check("max_elements", max_elements, 1, MAX_ELEMENTS)
    return _enumerate(max_reactive, max_resistors, max_elements, min_resistors)


@lru_cache(maxsize=None)
def _enumerate(max_reactive: int, max_resistors: int, max_elements: int, min_resistors: int) -> tuple:
    out = []
    for n_r in range(min_resistors, max_resistors + 1):
        for k in range(max_reactive + 1):
            if not 0 < n_r + k <= max_elements:
                continue
            for n_l in range(k + 1):
                counts = (n_r, n_l, k - n_l)
                out.extend(sorted((_network(t, counts) for t in _all(counts)), key=lambda n: n.name))
    return tuple(out)


__all__ = ["AtlasNetwork", "MAX_ELEMENTS", "MAX_REACTIVE", "MAX_RESISTORS", "bridge_trees", "enumerate_networks",
           "series_parallel_trees"]
