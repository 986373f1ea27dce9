"""A netlist as a multigraph, and its series-parallel (or bridge) decomposition into a tree.

An edge is ``(node, node, tree)``: the tree (at first an element name) of what sits on it.
"""
from __future__ import annotations

from formulations.atlas.tree import Node, Tree, combine
from formulations.errors import InputError
from formulations.model.netlist import Netlist

def as_netlist(netlist) -> Netlist:
    """A :class:`Netlist` from a Netlist or netlist text."""
    return netlist if isinstance(netlist, Netlist) else Netlist.parse(netlist)


def useful_edges(edges: list, s: str, t: str) -> list:
    """The edges that lie on some simple s-t path (the others carry no current)."""
    adjacency: dict[str, set[str]] = {}
    for u, v, _ in edges:
        adjacency.setdefault(u, set()).add(v)
        adjacency.setdefault(v, set()).add(u)
    on_path: set[frozenset] = set()

    def walk(path, seen):
        node = path[-1]
        if node == t:
            on_path.update(frozenset(p) for p in zip(path, path[1:]))
            return
        for nxt in adjacency.get(node, ()):
            if nxt not in seen:
                walk(path + [nxt], seen | {nxt})

    walk([s], {s})
    return [e for e in edges if frozenset(e[:2]) in on_path]


def _components(edges: list, cut: set) -> list[list]:
    """Edges grouped by connectivity through nodes not in ``cut``."""
    groups: list[tuple[set, list]] = []
    for edge in edges:
        inner = {n for n in edge[:2] if n not in cut}
        hits = [g for g in groups if g[0] & inner]
        nodes, members = set(inner), [edge]
        for g in hits:
            nodes |= g[0]
            members += g[1]
            groups.remove(g)
        groups.append((nodes, members))
    return [members for _, members in groups]


def _side_of(edges: list, s: str, v: str) -> list:
    """Edges reachable from ``s`` without passing ``v``."""
    reach, changed = {s}, True
    while changed:
        changed = False
        for u, w, _ in edges:
            for p, q in ((u, w), (w, u)):
                if p in reach and p != v and q not in reach:
                    reach.add(q)
                    changed = True
    return [e for e in edges if (e[0] in reach and e[0] != v) or (e[1] in reach and e[1] != v)]


def decompose(edges: list, s: str, t: str) -> Tree:
    """Tree (children sorted, bridges as found) of a two-terminal multigraph whose every edge lies on an s-t path."""
    if len(edges) == 1:
        return edges[0][2]
    groups = _components(edges, {s, t})
    if len(groups) > 1:
        return combine("|", [decompose(g, s, t) for g in groups])
    internal = sorted({n for e in edges for n in e[:2]} - {s, t})
    for v in internal:
        near = _side_of(edges, s, v)
        if not any(t in e[:2] for e in near):
            far = [e for e in edges if e not in near]
            return combine("+", [decompose(near, s, v), decompose(far, v, t)])
    return _prime(edges, s, t)


def _prime(edges: list, s: str, t: str) -> Tree:
    """A two-connected piece: collapse series chains and parallel pairs, then it must be a bridge."""
    edges = list(edges)
    while True:
        degree: dict[str, list] = {}
        for e in edges:
            for n in e[:2]:
                degree.setdefault(n, []).append(e)
        chain = next((n for n, es in degree.items() if n not in (s, t) and len(es) == 2), None)
        if chain is not None:
            e1, e2 = degree[chain]
            ends = [n for e in (e1, e2) for n in e[:2] if n != chain]
            edges = [e for e in edges if e not in (e1, e2)] + [(ends[0], ends[1], combine("+", [e1[2], e2[2]]))]
            continue
        pairs: dict[frozenset, list] = {}
        for e in edges:
            pairs.setdefault(frozenset(e[:2]), []).append(e)
        multi = next((es for es in pairs.values() if len(es) > 1), None)
        if multi is None:
            break
        u, v = multi[0][:2]
        edges = [e for e in edges if e not in multi] + [(u, v, combine("|", [e[2] for e in multi]))]
    nodes = sorted({n for e in edges for n in e[:2]} - {s, t})
    if len(edges) != 5 or len(nodes) != 2 or frozenset((s, t)) in {frozenset(e[:2]) for e in edges}:
        raise InputError("the network is neither series-parallel nor a Wheatstone bridge")
    x, y = nodes
    on = {frozenset(e[:2]): e[2] for e in edges}
    positions = [on[frozenset(p)] for p in ((s, x), (s, y), (x, t), (y, t), (x, y))]
    return Node("bridge", tuple(positions))


def network_tree(netlist) -> Tree:
    """Tree (leaves = element names) of a netlist whose every element carries current."""
    net = as_netlist(netlist)
    edges = [(e.node_p, e.node_n, e.name) for e in net.elements]
    useful = useful_edges(edges, "a", "b")
    if len(useful) != len(edges):
        idle = sorted(set(net.names) - {e[2] for e in useful})
        raise InputError(f"element(s) {', '.join(idle)} lie on no path from a to b")
    return decompose(edges, "a", "b")
