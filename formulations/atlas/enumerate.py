"""Every network of one resistor and at most four reactive elements, each once."""
from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass
from functools import lru_cache

from formulations.atlas.names import canonical_name, name, netlist_text
from formulations.atlas.tree import Node, Tree, bridge, irreducible, key
from formulations.errors import InputError
from formulations.paper.presets import PRESETS

MAX_REACTIVE = 4
_KINDS = "RLC"


@dataclass(frozen=True)
class AtlasNetwork:
    """One network of the atlas: its canonical name, netlist and structure flags."""

    name: str
    netlist: str
    n_L: int
    n_C: int
    series_parallel: bool
    irreducible: bool
    paper_name: str | None

    def to_dict(self) -> dict:
        return asdict(self)


def _sub_counts(counts):
    """The nonzero count vectors strictly below ``counts`` (what one of >= 2 children can hold)."""
    return [c for c in itertools.product(*(range(n + 1) for n in counts)) if 0 < sum(c) < sum(counts)]


@lru_cache(maxsize=None)
def _rooted(counts: tuple, op: str) -> tuple:
    """Canonical trees with kind counts ``counts`` (R, L, C) whose root is ``op`` (the leaf, for
    a single element). Each multiset of children is built once: children are picked in
    non-decreasing order of their index in ``items``."""
    if sum(counts) == 1:
        return (_KINDS[counts.index(1)],)
    other = "|" if op == "+" else "+"
    items = [(sub, t) for sub in _sub_counts(counts) for t in _rooted(sub, other)]
    out = []

    def pick(start, left, chosen):
        if not any(left):
            if len(chosen) >= 2:
                out.append(Node(op, tuple(chosen)))
            return
        for i in range(start, len(items)):
            sub, t = items[i]
            if all(a <= b for a, b in zip(sub, left)):
                pick(i, tuple(b - a for a, b in zip(sub, left)), chosen + [t])

    pick(0, counts, [])
    # children were picked in item order; a tree lists them in the canonical order
    return tuple(sorted((Node(op, tuple(sorted(n.children, key=key))) for n in out), key=key))


def series_parallel_trees(counts: tuple) -> tuple:
    """All canonical series-parallel trees with (R, L, C) counts ``counts``."""
    if sum(counts) == 1:
        return _rooted(counts, "+")
    return _rooted(counts, "+") + _rooted(counts, "|")


def bridge_trees(counts: tuple) -> tuple:
    """All canonical bridges of five single elements with (R, L, C) counts ``counts``."""
    if sum(counts) != 5:
        return ()
    letters = "".join(k * n for k, n in zip(_KINDS, counts))
    return tuple(sorted({bridge(p, name) for p in set(itertools.permutations(letters))}, key=name))


@lru_cache(maxsize=1)
def _paper_names() -> dict:
    return {canonical_name(text): z for z, text in PRESETS.items()}


def _network(tree: Tree, n_l: int, n_c: int, sp: bool) -> AtlasNetwork:
    text = name(tree)
    return AtlasNetwork(text, netlist_text(tree), n_l, n_c, sp, irreducible(tree), _paper_names().get(text))


def enumerate_networks(max_reactive: int = MAX_REACTIVE) -> tuple[AtlasNetwork, ...]:
    """Every network of exactly one resistor and 0..``max_reactive`` inductors and capacitors.

    Ordered by number of reactive elements, then by number of inductors, then by name.

    Examples
    --------
    >>> [n.name for n in enumerate_networks(1)]
    ['R', 'R + C1', 'R | C1', 'R + L1', 'R | L1']
    """
    if isinstance(max_reactive, bool) or not isinstance(max_reactive, int) or not 0 <= max_reactive <= MAX_REACTIVE:
        raise InputError(f"max_reactive must be an integer from 0 to {MAX_REACTIVE}, got {max_reactive!r}")
    return _enumerate(max_reactive)


@lru_cache(maxsize=None)
def _enumerate(max_reactive: int) -> tuple[AtlasNetwork, ...]:
    out = []
    for k in range(max_reactive + 1):
        for n_l in range(k + 1):
            counts = (1, n_l, k - n_l)
            group = [_network(t, n_l, k - n_l, True) for t in series_parallel_trees(counts)]
            group += [_network(t, n_l, k - n_l, False) for t in bridge_trees(counts)]
            out.extend(sorted(group, key=lambda n: n.name))
    return tuple(out)
