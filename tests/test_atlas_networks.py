"""The set of networks of the atlas: counts, names, netlists and reductions.

Every expected value is a literal from issue 10, a generating-function count
(:mod:`formulations.atlas.count`, which builds no structure), or a brute force written here:
explicit graphs with exact rational nodal analysis, and an evaluator of the names' formulas.
"""
import itertools
import random
import re
from fractions import Fraction

import numpy as np
import pytest

from formulations.atlas import (AtlasNetwork, canonical_name, enumerate_networks, reduction_candidates,
                                replace_elements)
from formulations.atlas.count import bridge_counts, irreducible_counts, series_parallel_counts
from formulations.errors import InputError
from formulations.model.netlist import Netlist
from formulations.operating_point import ElementBox
from formulations.paper.presets import PRESETS, symmetry_classes

# -- independent tools ----------------------------------------------------------------------

VALUE_POOLS = {"R": [Fraction(3, 2), Fraction(7, 3)],
               "L": [Fraction(2, 3), Fraction(5, 7), Fraction(11, 13), Fraction(17, 19)],
               "C": [Fraction(7, 5), Fraction(13, 17), Fraction(3, 11), Fraction(19, 23)]}
EXACT_S = (Fraction(1, 3), Fraction(5, 2))


def exact_admittance(edges, values, s):
    """Y between a and b of ``edges`` [(node, node, name)] by nodal analysis in exact arithmetic."""
    law = {"R": lambda v: 1 / v, "L": lambda v: 1 / (s * v), "C": lambda v: s * v}
    unknown = ["a"] + sorted({n for e in edges for n in e[:2]} - {"a", "b"})
    index = {n: i for i, n in enumerate(unknown)}
    size = len(unknown)
    m = [[Fraction(0)] * size for _ in range(size)]
    for p, q, name in edges:
        y = law[name[0]](values[name])
        for u, w in ((p, q), (q, p)):
            if u in index:
                m[index[u]][index[u]] += y
                if w in index:
                    m[index[u]][index[w]] -= y
    # Schur complement onto node a: eliminate the internal nodes one by one
    for k in range(size - 1, 0, -1):
        pivot = m[k][k]
        for i in range(k):
            factor = m[i][k] / pivot
            for j in range(k):
                m[i][j] -= factor * m[k][j]
    return m[0][0]


def admittance_invariant(edges):
    """The set of (Y(s1), Y(s2)) over every way to give the elements the kinds' pool values.

    Equal for two networks that differ only in element names; with these values, different for
    electrically different networks.
    """
    names = [e[2] for e in edges]
    by_kind = {k: [n for n in names if n[0] == k] for k in "RLC"}
    out = set()
    for perms in itertools.product(*(itertools.permutations(VALUE_POOLS[k][:len(v)]) for k, v in by_kind.items())):
        values = {n: x for group, perm in zip(by_kind.values(), perms) for n, x in zip(group, perm)}
        out.add(tuple(exact_admittance(edges, values, s) for s in EXACT_S))
    return frozenset(out)


def edges_of(text):
    return [(e.node_p, e.node_n, e.name) for e in Netlist.parse(text).elements]


def on_some_path(edges):
    """True if every edge lies on a simple a-b path (brute force over simple paths)."""
    used = set()

    def walk(node, seen, path_edges):
        if node == "b":
            used.update(path_edges)
            return
        for i, (p, q, _) in enumerate(edges):
            for u, w in ((p, q), (q, p)):
                if u == node and w not in seen:
                    walk(w, seen | {w}, path_edges + [i])

    walk("a", {"a"}, [])
    return len(used) == len(edges)


def explicit_graphs(kinds):
    """Every two-terminal multigraph carrying the elements ``kinds`` (one per edge), each edge on
    an a-b path, with internal nodes n0, n1, .. all used."""
    out = set()
    for m in range(len(kinds)):
        nodes = ["a", "b"] + [f"n{i}" for i in range(m)]
        for pairs in itertools.combinations_with_replacement(itertools.combinations(nodes, 2), len(kinds)):
            if {n for p in pairs for n in p} != set(nodes):
                continue
            for assignment in set(itertools.permutations(kinds)):
                graph = tuple(sorted((p, q, k) for (p, q), k in zip(pairs, assignment)))
                if graph not in out and on_some_path(graph):
                    out.add(graph)
    return out


def literal_class(graph):
    """Canonical form under graph isomorphisms keeping the terminal pair (swap allowed)."""
    internal = sorted({n for e in graph for n in e[:2]} - {"a", "b"})
    forms = []
    for perm in itertools.permutations(internal):
        for swap in (False, True):
            rename = dict(zip(internal, perm)) | ({"a": "b", "b": "a"} if swap else {})
            forms.append(tuple(sorted((*sorted((rename.get(p, p), rename.get(q, q))), k) for p, q, k in graph)))
    return min(forms)


def named(graph):
    """Netlist edges with element names R, L1, L2, .. C1, .. in edge order."""
    counters = {k: itertools.count(1) for k in "RLC"}
    return [(p, q, k if k == "R" else f"{k}{next(counters[k])}") for p, q, k in graph]


_TOKEN = re.compile(r"bridge\(|[a-d]{2}=|[()+|,]|[RLC]\d*")


def parse_name(name):
    """A name read as a formula: leaf names, or (op, [children]) with op "+", "|" or "bridge"."""
    tokens = _TOKEN.findall(name)
    assert "".join(tokens) == name.replace(" ", ""), name
    pos = 0

    def expr():
        nonlocal pos
        terms, ops = [term()], set()
        while pos < len(tokens) and tokens[pos] in "+|":
            ops.add(tokens[pos])
            pos += 1
            terms.append(term())
        assert len(ops) <= 1, name
        return (ops.pop(), terms) if ops else terms[0]

    def term():
        nonlocal pos
        tok = tokens[pos]
        pos += 1
        if tok == "(":
            t = expr()
            assert tokens[pos] == ")"
            pos += 1
            return t
        if tok == "bridge(":
            arms = []
            for i, label in enumerate(("ac=", "ad=", "cb=", "db=", "cd=")):
                assert tokens[pos] == label
                pos += 1
                arms.append(expr())
                assert tokens[pos] == ("," if i < 4 else ")")
                pos += 1
            return ("bridge", arms)
        return tok

    tree = expr()
    assert pos == len(tokens)
    return tree


def tree_admittance(tree, values, s):
    """+ adds impedances, | adds admittances, a bridge solves its two node equations."""
    if isinstance(tree, str):
        v = values[tree]
        return {"R": 1 / v, "L": 1 / (s * v), "C": s * v}[tree[0]]
    op, children = tree
    ys = [tree_admittance(c, values, s) for c in children]
    if op == "+":
        return 1 / sum(1 / y for y in ys)
    return sum(ys) if op == "|" else bridge_admittance(*ys)


def name_admittance(name, values, s):
    return tree_admittance(parse_name(name), values, s)


def random_netlist(tree, rng):
    """A netlist of a parsed name with the blocks of every series connection and the branches of
    every parallel one in random order, and every bridge in a random one of its four orientations."""
    nodes, edges = itertools.count(), []

    def emit(t, u, v):
        if rng.random() < 0.5:
            u, v = v, u
        if isinstance(t, str):
            edges.append(f"{u}-{v}:{t}")
            return
        op, children = t
        if op == "bridge":
            x, y = f"m{next(nodes)}", f"m{next(nodes)}"
            if rng.random() < 0.5:
                x, y = y, x
            for c, (p, q) in zip(children, ((u, x), (u, y), (x, v), (y, v), (x, y))):
                emit(c, p, q)
            return
        children = rng.sample(children, len(children))
        if op == "|":
            for c in children:
                emit(c, u, v)
            return
        ends = [u, *(f"m{next(nodes)}" for _ in children[1:]), v]
        for c, p, q in zip(children, ends, ends[1:]):
            emit(c, p, q)

    emit(tree, "a", "b")
    rng.shuffle(edges)
    return " ".join(edges)


def bridge_admittance(ac, ad, cb, db, cd):
    """a at 1 V, b at 0 V: solve the two node equations of c and d by Cramer's rule."""
    m11, m12, m22 = ac + cb + cd, -cd, ad + db + cd
    det = m11 * m22 - m12 * m12
    vc = (ac * m22 - m12 * ad) / det
    vd = (m11 * ad - m12 * ac) / det
    return ac * (1 - vc) + ad * (1 - vd)


NETWORKS = enumerate_networks(4)


# -- counts -----------------------------------------------------------------------------------

def test_the_issue_counts():
    assert len(NETWORKS) == 720
    assert sum(n.series_parallel for n in NETWORKS) == 697
    bridges = [n for n in NETWORKS if not n.series_parallel]
    assert len(bridges) == 23
    by_mix = {(l, c): sum((n.n_L, n.n_C) == (l, c) for n in bridges) for l, c in [(4, 0), (0, 4), (3, 1), (1, 3), (2, 2)]}
    assert by_mix == {(4, 0): 2, (0, 4): 2, (3, 1): 5, (1, 3): 5, (2, 2): 9}
    irreducible = [(n.n_L, n.n_C) for n in NETWORKS if n.series_parallel and n.irreducible]
    assert len(irreducible) == 201
    expected = {(0, 0): 1, (1, 1): 8, (2, 1): 18, (2, 2): 76, (3, 1): 32,
                (1, 0): 2, (2, 0): 2, (3, 0): 2, (4, 0): 2}
    expected |= {(c, l): v for (l, c), v in expected.items()}
    assert {mix: irreducible.count(mix) for mix in set(irreducible)} == expected


def test_enumeration_agrees_with_the_generating_functions():
    sp, irr = series_parallel_counts(5), irreducible_counts(5)
    for n_l, n_c in itertools.product(range(5), range(5)):
        if n_l + n_c > 4:
            continue
        group = [n for n in NETWORKS if (n.n_L, n.n_C) == (n_l, n_c)]
        assert sum(n.series_parallel for n in group) == sp[(1, n_l, n_c)]
        assert sum(n.series_parallel and n.irreducible for n in group) == irr[(1, n_l, n_c)]
        assert sum(not n.series_parallel for n in group) == bridge_counts((1, n_l, n_c))


def test_generating_functions_reproduce_known_counts():
    # series-parallel networks of n identical elements: 1, 2, 4, 10, 24 (OEIS A000084)
    sp = series_parallel_counts(5)
    assert [sp[(0, n, 0)] for n in range(1, 6)] == [1, 2, 4, 10, 24]
    assert sum(v for m, v in sp.items() if m[0] == 1) == 697


@pytest.mark.parametrize("k", range(5))
def test_max_reactive_prefixes(k):
    sp, nets = series_parallel_counts(5), enumerate_networks(k)
    expected = sum(v for (r, l, c), v in sp.items() if r == 1 and l + c <= k) + (23 if k == 4 else 0)
    assert len(nets) == expected
    assert nets == NETWORKS[:len(nets)]
    assert all(n.n_L + n.n_C <= k for n in nets)


@pytest.mark.parametrize("bad", [-1, 6, 2.0, True, "3", [3]])
def test_max_reactive_out_of_range(bad):
    with pytest.raises(InputError, match="max_reactive"):
        enumerate_networks(bad)


def test_order_and_uniqueness():
    keys = [(n.n_L + n.n_C, n.n_L, n.name) for n in NETWORKS]
    assert keys == sorted(keys)
    assert len({n.name for n in NETWORKS}) == len(NETWORKS)
    assert len({n.netlist for n in NETWORKS}) == len(NETWORKS)


def test_no_two_networks_are_electrically_the_same():
    """Exact admittances over every relabelling of same-kind values: 720 different networks."""
    invariants = {admittance_invariant(edges_of(n.netlist)) for n in NETWORKS}
    assert len(invariants) == 720


# -- the equivalence, by brute force over explicit graphs --------------------------------------

@pytest.fixture(scope="module")
def small_graphs():
    """Every explicit graph of one resistor and up to three reactive elements."""
    out = []
    for k in range(4):
        for n_l in range(k + 1):
            out.extend(explicit_graphs("R" + "L" * n_l + "C" * (k - n_l)))
    return out


def test_series_order_is_the_only_gap_between_graphs_and_trees(small_graphs):
    """One resistor and up to three reactive elements: terminal-keeping graph isomorphism alone
    gives 189 classes, the atlas 129 networks, because reordering the blocks of a series
    connection changes the graph (e.g. which element touches a terminal) but no current.

    Classes of equal admittance (exact, over relabellings) are exactly the atlas's networks,
    and canonical_name is one name per class and one class per name.
    """
    atlas = enumerate_networks(3)
    classes = {literal_class(g) for g in small_graphs}
    assert (len(atlas), len(classes)) == (129, 189)
    by_invariant: dict = {}
    for graph in classes:
        by_invariant.setdefault(admittance_invariant(named(graph)), set()).add(
            canonical_name(" ".join(f"{p}-{q}:{n}" for p, q, n in named(graph))))
    assert len(by_invariant) == len(atlas)
    assert all(len(names) == 1 for names in by_invariant.values())
    assert {next(iter(v)) for v in by_invariant.values()} == {n.name for n in atlas}


def test_series_orders_of_r_l_c_are_three_graphs_but_one_network():
    orders = ["a-n0:R n0-n1:L1 n1-b:C1", "a-n0:L1 n0-n1:R n1-b:C1", "a-n0:R n0-n1:C1 n1-b:L1"]
    graphs = [tuple(sorted((p, q, n[0]) for p, q, n in edges_of(t))) for t in orders]
    assert len({literal_class(g) for g in graphs}) == 3
    assert {canonical_name(t) for t in orders} == {"R + L1 + C1"}


# -- names and netlists -----------------------------------------------------------------------

def test_example_names():
    names = {n.name for n in NETWORKS}
    assert {"R", "R | (L1 + C1)", "R + L1 + C1", "L1 + (R | C1)"} <= names
    assert canonical_name("a-c:L1 c-b:C1 a-b:R") == "R | (L1 + C1)"


def test_names_number_elements_in_order_of_appearance():
    for n in NETWORKS:
        tokens = re.findall(r"[RLC]\d*", n.name.replace("bridge", ""))
        for kind in "LC":
            assert [t for t in tokens if t[0] == kind] == [f"{kind}{i}" for i in range(1, n.n_L + 1 if kind == "L" else n.n_C + 1)]
        assert tokens.count("R") == 1
        assert sorted(tokens) == sorted(Netlist.parse(n.netlist).names)


def test_netlist_admittance_equals_the_name_formula():
    rng = np.random.default_rng(7)
    s = np.array([0.3 + 1.1j, 2.0j, 1.7, -0.2 + 0.5j])
    for n in NETWORKS:
        net = Netlist.parse(n.netlist)
        values = {name: float(10 ** rng.uniform(-1, 1)) for name in net.names}
        np.testing.assert_allclose(net.admittance(values, s), name_admittance(n.name, values, s), rtol=1e-10)


def test_the_nine_2l2c_bridges_are_the_papers_z1_to_z9():
    bridges = [n for n in NETWORKS if not n.series_parallel and (n.n_L, n.n_C) == (2, 2)]
    assert sorted(n.paper_name for n in bridges) == [f"Z{i}" for i in range(1, 10)]
    assert all(n.paper_name is None for n in NETWORKS if n not in bridges)
    # one per placement class of the presets' bridge symmetry
    classes = [set(c) for c in symmetry_classes()]
    placement = [("".join(e.name[0] for e in Netlist.parse(n.netlist).elements)) for n in bridges]
    assert sorted(next(i for i, c in enumerate(classes) if p in c) for p in placement) == list(range(9))
    rng = np.random.default_rng(3)
    s = np.array([0.4 + 2j, 3j])
    for n in bridges:
        ours, theirs = Netlist.parse(n.netlist), Netlist.parse(PRESETS[n.paper_name])
        values = {name: float(10 ** rng.uniform(-1, 1)) for name in theirs.names}
        y = theirs.admittance(values, s)
        relabellings = [dict(zip(["L1", "L2", "C1", "C2"], [*ls, *cs]), R="R")
                        for ls in itertools.permutations(["L1", "L2"]) for cs in itertools.permutations(["C1", "C2"])]
        assert any(np.allclose(ours.admittance({k: values[v] for k, v in m.items()}, s), y, rtol=1e-12)
                   for m in relabellings)


def _scrambled(text, rng):
    """The same network with new node and element names, shuffled and flipped edges, and a and b
    swapped half of the time."""
    net = Netlist.parse(text)
    nodes = {n: f"x{rng.randrange(10**6)}_{i}" for i, n in enumerate(net.internal_nodes)}
    nodes |= {"a": "b", "b": "a"} if rng.random() < 0.5 else {"a": "a", "b": "b"}
    edges = []
    for i, e in enumerate(net.elements):
        p, q = nodes[e.node_p], nodes[e.node_n]
        if rng.random() < 0.5:
            p, q = q, p
        edges.append(f"{p}-{q}:{e.kind}{rng.randrange(100)}x{i}")
    rng.shuffle(edges)
    return " ".join(edges)


def test_canonical_name_is_invariant_under_relabelling():
    rng = random.Random(11)
    for n in NETWORKS:
        assert canonical_name(n.netlist) == n.name
        assert canonical_name(Netlist.parse(n.netlist)) == n.name
        for _ in range(3):
            assert canonical_name(_scrambled(n.netlist, rng)) == n.name


def test_canonical_name_is_invariant_under_series_order_and_bridge_orientation():
    rng = random.Random(13)
    for n in NETWORKS:
        tree = parse_name(n.name)
        for _ in range(3):
            text = random_netlist(tree, rng)
            assert canonical_name(text) == n.name, text


def test_canonical_name_of_reduced_and_nested_networks():
    assert canonical_name("a-b:L7") == "L1"
    assert canonical_name("a-c:Lx c-b:Cy") == "L1 + C1"
    assert canonical_name("a-b:Rp a-b:Rq") == "R1 | R2"
    assert canonical_name("a-b:C1 a-b:C2 a-c:R c-b:L") == "C1 | C2 | (R + L1)"
    # a bridge in series with an inductor and in parallel with a capacitor
    text = "a-c:C1 a-d:R c-e:L1 d-e:C2 c-d:L2 e-b:L3 a-b:C3"
    assert canonical_name(text) == "C1 | (L1 + bridge(ac=C2, ad=L2, cb=R, db=C3, cd=L3))"
    values = {"C1": 0.5, "R": 2.0, "L1": 0.7, "C2": 1.3, "L2": 0.4, "L3": 1.9, "C3": 0.8}
    s = np.array([0.5 + 1j, 2j])
    # C3 -> C1, L3 -> L1; the bridge is the image with a<->b and c<->d swapped: C1 -> C3, L1 -> L2, L2 -> L3
    name_values = {"C1": 0.8, "L1": 1.9, "C2": 1.3, "L2": 0.7, "R": 2.0, "C3": 0.5, "L3": 0.4}
    np.testing.assert_allclose(Netlist.parse(text).admittance(values, s),
                               name_admittance(canonical_name(text), name_values, s), rtol=1e-12)


@pytest.mark.parametrize("text, match", [
    ("a-c:R c-b:L1 c-d:C1", "no path"),
    ("a-c:R c-d:L1 d-b:C1 a-e:L2 e-b:C2 c-e:R2 d-e:C3", "neither series-parallel nor"),
])
def test_canonical_name_rejects(text, match):
    with pytest.raises(InputError, match=match):
        canonical_name(text)


def test_to_dict_keys():
    d = NETWORKS[0].to_dict()
    assert set(d) == {"name", "netlist", "n_L", "n_C", "series_parallel", "irreducible", "paper_name", "n_R"}
    assert isinstance(NETWORKS[0], AtlasNetwork)


# -- reductions -------------------------------------------------------------------------------

@pytest.mark.parametrize("text, replacements, expected", [
    ("a-c:L1 c-b:R", {"L1": "short"}, "R"),                       # shorted inductor in series vanishes
    ("a-b:R a-b:C1", {"C1": "open"}, "R"),                        # opened capacitor in parallel vanishes
    ("a-c:R c-b:L1 a-b:C1", {"R": "open"}, "C1"),                 # L1 left dangling is dropped
    ("a-b:R a-c:L1 c-b:C1", {"L1": "short"}, "R | C1"),
    ("a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2", {"L2": "short"}, "(R | C1) + (L1 | C2)"),
    ("a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2", {"L2": "open"}, "(R + C1) | (L1 + C2)"),
    ("a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2", {"C1": "short", "R": "open"}, "L1 | (L2 + C1)"),
    ("a-b:L1 a-b:R", {"L1": "short"}, "short"),                   # every path shorted
    ("a-c:L1 c-b:R", {"L1": "short", "R": "short"}, "short"),
    ("a-c:C1 c-b:R", {"C1": "open"}, "open"),                     # every path opened
    ("a-b:C1 a-b:R", {"C1": "open", "R": "open"}, "open"),
])
def test_replace_elements(text, replacements, expected):
    out = replace_elements(text, replacements)
    assert (out if isinstance(out, str) else canonical_name(out)) == expected
    if isinstance(out, Netlist):
        assert set(out.names) <= set(Netlist.parse(text).names) - set(replacements)


def test_replace_elements_keeps_names():
    out = replace_elements("a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2", {"L2": "short"})
    assert sorted(out.names) == ["C1", "C2", "L1", "R"]


@pytest.mark.parametrize("replacements, match", [({"L9": "short"}, "no element"), ({"R": "cut"}, "short' or 'open")])
def test_replace_elements_rejects(replacements, match):
    with pytest.raises(InputError, match=match):
        replace_elements("a-b:R a-b:L1", replacements)


def extreme(kind, how, eps):
    """A value that makes the element's impedance (short) or admittance (open) of order eps."""
    small = how == "short" if kind in "RL" else how == "open"
    return eps if small else 1 / eps


def test_reduced_admittance_is_the_limit():
    """Y of the reduced network is the limit of Y as the replaced elements go to 0 or infinity.

    Y is analytic in eps (the replaced elements' impedance or admittance), so the limit is
    extrapolated linearly from eps = 1e-6 and 1e-7 (smaller eps drown in nodal round-off).
    """
    rng = random.Random(5)
    nprng = np.random.default_rng(5)
    s = np.array([0.3 + 1.0j, 1.5, 2.5j])
    for n in NETWORKS:
        net = Netlist.parse(n.netlist)
        choices = [{name: how} for name in net.names for how in ("short", "open")]
        choices.append({name: rng.choice(["short", "open"]) for name in rng.sample(net.names, min(2, len(net.names)))})
        for replacements in choices:
            values = {name: float(10 ** nprng.uniform(-0.5, 0.5)) for name in net.names}
            y1, y2 = (net.admittance(values | {k: extreme(k[0], how, eps) for k, how in replacements.items()}, s)
                      for eps in (1e-6, 1e-7))
            out = replace_elements(net, replacements)
            if out == "short":
                assert np.all(np.abs(y2) > 1e5), (n.name, replacements)
            elif out == "open":
                assert np.all(np.abs(y2) < 1e-5), (n.name, replacements)
            else:
                reduced = out.admittance({k: values[k] for k in out.names}, s)
                np.testing.assert_allclose((10 * y2 - y1) / 9, reduced, rtol=1e-6, err_msg=f"{n.name} {replacements}")


def test_reduction_candidates():
    box = ElementBox.named("paper")   # L, C in [1e-9, 0.8]; R in [1e-9, 1e3]
    values = {"L1": 1e-9, "L2": 0.8, "C1": 1.001e-9, "C2": 0.5, "R": 1e3}
    assert reduction_candidates(values, box) == {"L1": "short", "C1": "open", "R": "open"}
    assert reduction_candidates({"R": 1e-9 * 10 ** 0.0009}, box) == {"R": "short"}
    assert reduction_candidates({"R": 1e-9 * 10 ** 0.0011}, box) == {}
    assert reduction_candidates({"R": 1e-9 * 10 ** 0.05}, box, decades=0.1) == {"R": "short"}
    with pytest.raises(InputError):
        reduction_candidates({"L1": -1.0}, box)
