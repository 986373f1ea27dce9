"""What a network becomes when elements at a bound act as shorts or opens."""
from __future__ import annotations

import math

from formulations.atlas.graph import as_netlist, useful_edges
from formulations.errors import InputError
from formulations.model.netlist import Netlist
from formulations.operating_point import ElementBox

SHORT, OPEN = "short", "open"


def replace_elements(netlist, replacements: dict[str, str]) -> Netlist | str:
    """The network with each named element replaced by a short or an open circuit.

    Elements that no longer lie on any a-b path, or whose two ends became one node, are
    dropped; the others keep their names.

    Returns
    -------
    Netlist or str
        The reduced netlist, ``"short"`` if a and b are joined, ``"open"`` if they are apart.

    Examples
    --------
    >>> replace_elements("a-c:L1 c-b:R a-b:C1", {"L1": "short"}).text()
    'a-b:R a-b:C1'
    >>> replace_elements("a-c:L1 c-b:R a-b:C1", {"C1": "short"})
    'short'
    """
    net = as_netlist(netlist)
    unknown = sorted(set(replacements) - set(net.names))
    if unknown:
        raise InputError(f"no element(s) {', '.join(unknown)} in the network; it has {', '.join(net.names)}")
    bad = {k: v for k, v in replacements.items() if v not in (SHORT, OPEN)}
    if bad:
        raise InputError(f"replacements must be 'short' or 'open', got {bad}")
    parent: dict[str, str] = {}

    def root(node):
        while parent.get(node, node) != node:
            node = parent[node]
        return node

    for e in net.elements:
        if replacements.get(e.name) == SHORT:
            p, q = sorted((root(e.node_p), root(e.node_n)), key=lambda n: (n not in ("a", "b"), n))
            parent[q] = p
    if root("a") == root("b"):
        return SHORT
    kept = [(root(e.node_p), root(e.node_n), e.name) for e in net.elements if e.name not in replacements]
    kept = useful_edges([e for e in kept if e[0] != e[1]], "a", "b")
    if not kept:
        return OPEN
    return Netlist.parse(" ".join(f"{u}-{v}:{name}" for u, v, name in kept))


def reduction_candidates(values: dict[str, float], box: ElementBox, decades: float = 1e-3) -> dict[str, str]:
    """Elements at a bound and what they behave as there.

    An inductor or resistor at its lower bound is a short; a capacitor at its lower bound
    or a resistor at its upper bound is an open. "At a bound" is within ``decades``
    (in log10) of it.

    Examples
    --------
    >>> box = ElementBox.named("paper")
    >>> reduction_candidates({"L1": 1e-9, "C1": 0.8, "R": 1e3}, box) == {"L1": "short", "R": "open"}
    True
    """
    out = {}
    for element, value in values.items():
        lo, hi = box.bounds(element)
        v = float(value)
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"value of {element} must be positive and finite, got {value!r}")
        at_lower = math.log10(v / lo) <= decades
        at_upper = math.log10(hi / v) <= decades
        kind = element[0]
        if at_lower and kind in "LR":
            out[element] = SHORT
        elif (at_lower and kind == "C") or (at_upper and kind == "R"):
            out[element] = OPEN
    return out
