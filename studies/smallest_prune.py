"""Sound pruning for the smallest-network search: what a network's graph alone says about the functions it realises.

By the matrix-tree theorem the admittance of a network with terminals a, b is Y = T(G) / T(G/ab): T(H) is the sum,
over the spanning trees of H, of the product of the tree's element admittances (1/R, 1/(sL), sC), and G/ab is the
graph with a and b merged. Times s^(number of inductors), a tree contributes a positive multiple of s^k with
k = (capacitors in the tree) + (inductors not in it). At any positive element values the coefficient of s^k is a
sum of positive terms, so it is nonzero exactly when some tree has that k: the sets of powers present in the
numerator and denominator (:func:`supports`) are fixed by the graph.

A target N/D (coprime, McMillan degree n) is then out of reach of a network, for every choice of values, when
(:func:`verdict`):

* ``"one kind"``: the network has reactive elements of one kind only (an RC or RL function has real, simple,
  interlaced poles and zeros) and the target has a pole or zero off the real axis;
* ``"degree"``: the span of powers, max - min over numerator and denominator together, is below n (the degree of
  Y is at most that span: a loop of capacitors or a cut of inductors lowers it below the reactive count);
* ``"ends"``: the orders of Y at s = 0 and at infinity (lowest and highest power of the numerator minus those of
  the denominator) differ from the target's;
* ``"inner"``: the span equals n but the powers present are not the target's: with span n no common factor
  can cancel (Y would fall below degree n), so the numerator and denominator are the target's up to one constant
  factor and have exactly the target's nonzero coefficients.

With more reactive elements than the target's degree (K > n: ``--reactive`` of :mod:`.smallest_search`) a network
realises the target only if a common factor P of its numerator and denominator cancels at the values: the target
being coprime, N = s^lo P c t_num and D = s^lo P c t_den (lo the lowest power in N and D together, c a constant).
Each rule stays sound there:

* ``"one kind"``: an RC or RL function's poles and zeros are real; those left after a cancellation are among them;
* ``"degree"``: N / s^lo and D / s^lo have degree at most the span, and a cancellation only lowers it;
* ``"ends"``: the lowest and highest coefficients of N and D are sums of positive terms, nonzero at every value,
  so the orders of Y at s = 0 and infinity are the graph's whatever cancels (they are Y's, not its form's);
* ``"inner"``: with span n, N / s^lo and D / s^lo have degree at most n and their quotient degree n, so P is a
  constant: nothing cancels, whatever K. Span n below K needs a loop of capacitors or a cut of inductors, and
  occurs (four seven-element networks of six reactive elements against the degree-2 optimum).
"""
from __future__ import annotations

import itertools

import numpy as np

from formulations.model.netlist import Netlist

#: the pruning rules, in the order they are applied (:func:`verdict`)
RULES = ("one kind", "degree", "ends", "inner")


def _tree_powers(edges: list, n_nodes: int, n_l: int) -> set[int]:
    """The powers k (see the module docstring) of the spanning trees of a graph of ``edges`` ``(u, v, kind)`` on
    nodes 0 .. n_nodes - 1 (self-loops are in no tree)."""
    edges = [e for e in edges if e[0] != e[1]]
    out = set()
    for tree in itertools.combinations(edges, n_nodes - 1):
        if _spans(tree, n_nodes):
            out.add(n_l + sum((k == "C") - (k == "L") for _, _, k in tree))
    return out


def _spans(tree, n_nodes: int) -> bool:
    """True if the n_nodes - 1 edges of ``tree`` have no cycle (so they span the nodes)."""
    parent = list(range(n_nodes))

    def root(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for u, v, _ in tree:
        ru, rv = root(u), root(v)
        if ru == rv:
            return False
        parent[ru] = rv
    return True


def supports(netlist: str) -> tuple[set[int], set[int]]:
    """``(numerator powers, denominator powers)`` of Y = T(G) / T(G/ab), times s^(inductors), at any positive values.

    >>> supports("a-b:R1 a-b:C1")      # Y = 1/R + sC
    ({0, 1}, {0})
    >>> supports("a-c:R1 c-b:L1 c-b:C1")      # R + (L | C): Y = (1 + s^2 LC) / (R + sL + s^2 RLC)
    ({0, 2}, {0, 1, 2})
    """
    net = Netlist.parse(netlist)
    nodes = ["a", "b", *net.internal_nodes]
    index = {n: i for i, n in enumerate(nodes)}
    edges = [(index[e.node_p], index[e.node_n], e.kind) for e in net.elements]
    n_l = sum(k == "L" for _, _, k in edges)
    merged = [(0 if u == 1 else u, 0 if v == 1 else v, k) for u, v, k in edges]
    # merged: b folded into a, the node numbers 0, 2, 3, ... relabelled 0 .. len - 2
    relabel = {old: new for new, old in enumerate(sorted({0, *range(2, len(nodes))}))}
    merged = [(relabel[u], relabel[v], k) for u, v, k in merged]
    return _tree_powers(edges, len(nodes), n_l), _tree_powers(merged, len(nodes) - 1, n_l)


def _powers(coefficients) -> set[int]:
    """Powers of the nonzero coefficients (highest power first)."""
    top = len(coefficients) - 1
    return {top - i for i, c in enumerate(coefficients) if c != 0}


def target_structure(f) -> dict:
    """What :func:`verdict` needs of a target ``f`` (anything with ``num``, ``den``, highest power first, coprime):
    its powers, McMillan degree and whether a pole or zero is off the real axis."""
    num, den = _powers(f.num), _powers(f.den)
    rts = [r for p in (f.num, f.den) if len(p) > 1 for r in np.roots([float(c) for c in p])]
    # a double real root comes out as a pair 1e-8 off the axis: not counted (no RC or RL function has one either)
    return {"num": num, "den": den, "degree": max(max(num), max(den)) - min(min(num), min(den)),
            "complex": any(abs(r.imag) > 1e-6 * abs(r) for r in rts)}


def verdict(netlist: str, target: dict) -> str | None:
    """The first rule of :data:`RULES` by which ``netlist`` cannot realise ``target`` (:func:`target_structure`),
    or None (fit it).

    >>> t = target_structure(type("F", (), {"num": (1, 1, 1), "den": (1, 2, 3)}))
    >>> verdict("a-c:R1 c-b:L1 c-b:C1", t), verdict("a-b:R1 a-b:L1", t), verdict("a-c:R1 c-d:L1 d-b:C1", t)
    ('inner', 'one kind', 'ends')
    """
    kinds = {el.kind for el in Netlist.parse(netlist).elements}
    if target["complex"] and len(kinds & {"L", "C"}) < 2:
        return "one kind"
    num, den = supports(netlist)
    span = max(max(num), max(den)) - min(min(num), min(den))
    if span < target["degree"]:
        return "degree"
    t_num, t_den = target["num"], target["den"]
    if (min(num) - min(den), max(num) - max(den)) != (min(t_num) - min(t_den), max(t_num) - max(t_den)):
        return "ends"
    if span == target["degree"]:
        low = min(min(num), min(den)) - min(min(t_num), min(t_den))
        if {k - low for k in num} != t_num or {k - low for k in den} != t_den:
            return "inner"
    return None


__all__ = ["RULES", "supports", "target_structure", "verdict"]
