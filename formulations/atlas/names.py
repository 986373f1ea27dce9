"""Human-readable names and netlists of canonical trees.

``"+"`` is series, ``"|"`` parallel; a composite child is parenthesised; a bridge is
``bridge(ac=.., ad=.., cb=.., db=.., cd=..)`` with the element (or sub-network) on each of
the positions a-c, a-d, c-b, d-b, c-d. Elements are numbered per kind in order of
appearance (``L1, L2, ..``, ``C1, ..``); a lone resistor is ``R``, several are ``R1, R2, ..``.
"""
from __future__ import annotations

import itertools
from collections import Counter
from functools import lru_cache

from formulations.atlas.graph import network_tree
from formulations.atlas.tree import Node, Tree, canonical, kinds, leaves
from formulations.paper.presets import EDGES

_POSITIONS = tuple(e.replace("-", "") for e in EDGES)


def label(tree: Tree) -> Tree:
    """The tree with its kind leaves renamed ``R``/``R1``.., ``L1``.., ``C1``.. in reading order.

    Examples
    --------
    >>> label(Node("|", ("R", Node("+", ("L", "C")))))
    Node(op='|', children=('R', Node(op='+', children=('L1', 'C1'))))
    """
    lone_r = Counter(leaf[0] for leaf in leaves(tree))["R"] == 1
    counters = {k: itertools.count(1) for k in "RLC"}

    def walk(t):
        if isinstance(t, str):
            return "R" if t == "R" and lone_r else f"{t}{next(counters[t])}"
        return Node(t.op, tuple(walk(c) for c in t.children))

    return walk(tree)


def render(tree: Tree) -> str:
    """The text of a labelled tree."""
    if isinstance(tree, str):
        return tree
    if tree.op == "bridge":
        return "bridge(" + ", ".join(f"{p}={_wrapped(c)}" for p, c in zip(_POSITIONS, tree.children)) + ")"
    return f" {tree.op} ".join(_wrapped(c) for c in tree.children)


def _wrapped(tree: Tree) -> str:
    text = render(tree)
    return f"({text})" if isinstance(tree, Node) and tree.op != "bridge" else text


@lru_cache(maxsize=1 << 16)
def name(tree: Tree) -> str:
    """The name of a tree of kind leaves, e.g. ``"R | (L1 + C1)"``.

    Examples
    --------
    >>> name(Node("|", ("R", Node("+", ("L", "C")))))
    'R | (L1 + C1)'
    """
    return render(label(tree))


def _node_names():
    for letter in "cdefghijklmnopqrstuvwxyz":
        yield letter
    for i in itertools.count(1):
        yield f"n{i}"


def netlist_text(tree: Tree) -> str:
    """Netlist text (terminals ``a``, ``b``) of a tree, element names as in :func:`name`.

    Examples
    --------
    >>> netlist_text(Node("|", ("R", Node("+", ("L", "C")))))
    'a-b:R a-c:L1 c-b:C1'
    """
    nodes, edges = _node_names(), []

    def emit(t, u, v):
        if isinstance(t, str):
            edges.append(f"{u}-{v}:{t}")
        elif t.op == "|":
            for c in t.children:
                emit(c, u, v)
        elif t.op == "+":
            ends = [u, *(next(nodes) for _ in t.children[1:]), v]
            for c, p, q in zip(t.children, ends, ends[1:]):
                emit(c, p, q)
        else:
            x, y = next(nodes), next(nodes)
            for c, (p, q) in zip(t.children, ((u, x), (u, y), (x, v), (y, v), (x, y))):
                emit(c, p, q)

    emit(label(tree), "a", "b")
    return " ".join(edges)


def canonical_name(netlist) -> str:
    """The canonical name of a series-parallel or bridge netlist (Netlist or text).

    Isomorphic networks -- up to node and element names, the order of series blocks and
    parallel branches, and a swap of the terminals -- get the same name.

    Examples
    --------
    >>> canonical_name("a-x:C7 x-b:L3 b-a:R")
    'R | (L1 + C1)'
    """
    return name(canonical(kinds(network_tree(netlist)), name))
