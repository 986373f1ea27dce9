"""The atlas II set: 1..3 resistors, at most five reactive elements, at most six elements, every graph.

Expected values: the issue's figures (3,160 series-parallel networks of one resistor and five
reactive elements), generating functions (:mod:`formulations.atlas.count`, which builds no
structure) for every (R, L, C) mix, and, for the networks that are not series-parallel, a brute
force written here that shares no code with the enumerator: every multigraph of five or six edges,
its series-parallel reduction, and its class up to the network equivalence, which is Whitney's
2-isomorphism of the graph with the terminal pair joined by a port edge (the order of series
blocks and the orientation of a two-terminal block change the graph but not its cycle matroid).
The Ladenheim catalogue: 108 networks (Morelli and Smith 2019, Ch. 5), 25 of at most three
elements, 34 of four, 49 of five, after 4 + 28 removals beyond the series-parallel merges.
"""
import collections
import itertools

import networkx as nx
import pytest

from formulations.atlas import canonical_name, enumerate_networks
from formulations.atlas.count import (irreducible_counts, irreducible_network_counts, network_counts,
                                      series_parallel_counts)
from formulations.atlas.ladenheim import REDUCIBLE, family_dimension, ladenheim
from formulations.errors import InputError


@pytest.fixture(scope="module")
def atlas2():
    return enumerate_networks(5, 3, 6)


# -- counts -------------------------------------------------------------------------------------

def test_the_issue_counts(atlas2):
    sp = [n for n in atlas2 if n.series_parallel]
    assert sum(n.n_R == 1 and n.n_reactive == 5 for n in sp) == 3160
    assert len(sp) == 10875 and len(atlas2) == 12319
    assert all(1 <= n.n_R <= 3 and n.n_reactive <= 5 and n.n_elements <= 6 for n in atlas2)


@pytest.mark.slow
def test_every_mix_agrees_with_the_generating_functions(atlas2):
    total, irr = network_counts(6), irreducible_network_counts(6)
    sp, sp_irr = series_parallel_counts(6), irreducible_counts(6)
    mixes = {(r, l, k - l) for r in range(1, 4) for k in range(6) for l in range(k + 1) if r + k <= 6}
    groups = collections.defaultdict(list)
    for n in atlas2:
        groups[(n.n_R, n.n_L, n.n_C)].append(n)
    assert set(groups) == mixes
    for mix, nets in groups.items():
        assert len(nets) == total[mix], mix
        assert sum(n.series_parallel for n in nets) == sp[mix], mix
        assert sum(n.irreducible for n in nets) == irr.get(mix, 0), mix
        assert sum(n.irreducible and n.series_parallel for n in nets) == sp_irr.get(mix, 0), mix


def test_todays_atlas_is_a_prefix_with_its_names(atlas2):
    today = enumerate_networks(4)
    assert len(today) == 720 and enumerate_networks(4, 1, 5) == today
    assert all(n.n_R == 1 for n in today)
    two = enumerate_networks(4, 2)
    assert two[:720] == today and all(n.n_R == 2 for n in two[720:])
    keys = [(n.n_R, n.n_reactive, n.n_L, n.name) for n in atlas2]
    assert keys == sorted(keys) and len(set(keys)) == len(keys)


@pytest.mark.parametrize("kwargs, match", [
    ({"max_reactive": 6}, "max_reactive"), ({"max_resistors": 0}, "max_resistors"),
    ({"max_resistors": 4}, "max_resistors"), ({"max_elements": 7}, "max_elements"),
    ({"max_elements": 0}, "max_elements"), ({"max_resistors": 2, "min_resistors": 3}, "min_resistors"),
])
def test_out_of_range(kwargs, match):
    with pytest.raises(InputError, match=match):
        enumerate_networks(**kwargs)


# -- the graphs that are not series-parallel, by brute force ------------------------------------

PORT = ("a", "b")


def every_edge_on_an_a_b_path(edges):
    """The graph with the port edge added is two-connected (networkx, on the simple graph)."""
    g = nx.Graph()
    g.add_edges_from(edges + [PORT])
    return len(g) == 2 or nx.is_biconnected(g)


def series_parallel(edges):
    """Reduce the graph plus its port edge by series and parallel steps: series-parallel iff two
    edges (the port and one more) remain."""
    multi = collections.Counter(frozenset(e) for e in edges + [PORT])
    while True:
        if len(multi) == 1:
            return True
        for pair, m in list(multi.items()):
            if m > 1:
                multi[pair] = 1
        degree = collections.Counter(n for pair in multi for n in pair)
        node = next((n for n, d in degree.items() if d == 2 and n not in PORT), None)
        if node is None:
            return False
        (u,), (v,) = (tuple(p - {node}) for p in multi if node in p)
        for p in [p for p in multi if node in p]:
            del multi[p]
        multi[frozenset((u, v))] += 1


def circuits(edges):
    """The circuits of the cycle matroid of the graph plus the port edge (index len(edges))."""
    allx = edges + [PORT]
    out = []
    for size in range(2, len(allx) + 1):
        for subset in itertools.combinations(range(len(allx)), size):
            degree = collections.Counter(n for i in subset for n in allx[i])
            if any(d != 2 for d in degree.values()):
                continue
            g = nx.MultiGraph([allx[i] for i in subset])
            if nx.is_connected(g):
                out.append(frozenset(subset))
    return frozenset(out)


def matroid_form(circ, n):
    """Canonical form of a matroid on real edges 0..n-1 (the port n fixed) and its automorphisms."""
    forms = {}
    for perm in itertools.permutations(range(n)):
        m = perm + (n,)
        forms[perm] = tuple(sorted(tuple(sorted(m[i] for i in c)) for c in circ))
    best = min(forms.values())
    return best, [p for p, f in forms.items() if f == forms[tuple(range(n))]]


def non_series_parallel_shapes(n_edges):
    """Matroid classes of the two-terminal multigraphs with ``n_edges`` edges that are not
    series-parallel. A K4 subdivision needs four nodes of degree >= 3 in the graph plus the port,
    so 2 (n_edges + 1) >= 12 + 2 (nodes - 4): at most n_edges - 1 nodes."""
    shapes = {}
    for n_nodes in range(4, n_edges):
        nodes = ["a", "b"] + [f"n{i}" for i in range(n_nodes - 2)]
        for edges in itertools.combinations_with_replacement(itertools.combinations(nodes, 2), n_edges):
            edges = list(edges)
            if {x for e in edges for x in e} != set(nodes) or series_parallel(edges):
                continue
            if not every_edge_on_an_a_b_path(edges):
                continue
            circ = circuits(edges)
            form, automorphisms = matroid_form(circ, n_edges)
            shapes.setdefault(form, automorphisms)
    return shapes


def colourings(automorphisms, kinds):
    """Classes of kind assignments to the edges under the matroid automorphisms."""
    return {min(tuple(word[p.index(i)] for i in range(len(word))) for p in automorphisms)
            for word in set(itertools.permutations(kinds))}


@pytest.mark.slow
def test_networks_that_are_not_series_parallel_by_brute_force(atlas2):
    expected = collections.Counter()
    for n_edges in (5, 6):
        for automorphisms in non_series_parallel_shapes(n_edges).values():
            for r in range(1, 4):
                for l in range(n_edges - r + 1):
                    c = n_edges - r - l
                    expected[(r, l, c)] += len(colourings(automorphisms, "R" * r + "L" * l + "C" * c))
    found = collections.Counter((n.n_R, n.n_L, n.n_C) for n in atlas2 if not n.series_parallel)
    assert sum(found.values()) == 1444
    assert found == +expected


def test_six_element_bridges_get_one_name_each():
    # K4 with the terminals on two of its nodes (a bridge with an element across a, b), a bridge with an
    # element in series with one arm, and a bridge in series with an element; scrambled netlists
    cases = {
        "a-c:R1 a-d:L1 c-b:C1 d-b:R2 c-d:L2 a-b:C2": "y-a:L x-a:R1 b-x:C1 y-b:R2 x-y:L2 b-a:C2",
        "a-c:R a-d:L1 c-e:C1 e-b:L2 d-b:C2 c-d:L3": "a-d:L1 c-a:R e-c:C1 b-e:L2 d-b:C2 c-d:L3",
        "a-e:L1 e-c:R e-d:C1 c-b:L2 d-b:C2 c-d:R2": "b-z:L1 z-q:R z-w:C1 q-a:L2 w-a:C2 q-w:R2",
    }
    names = {canonical_name(text) for text in cases}
    assert len(names) == 3 and all("bridge(" in name for name in names)
    assert all(canonical_name(other) == canonical_name(text) for text, other in cases.items())
    listed = {n.name for n in enumerate_networks(5, 3, 6)}
    assert names <= listed


# -- the Ladenheim catalogue --------------------------------------------------------------------

def test_family_dimension_by_hand():
    assert family_dimension("a-b:R") == 1
    assert family_dimension("a-c:R1 c-b:R2") == 1                       # one resistance
    assert family_dimension("a-b:R1 a-c:R2 c-b:L1") == 3                # (R2 + s L) | R1
    # R1 + (R2 | (R3 + s L)) is bilinear: three coefficients up to scale
    assert family_dimension("a-c:R1 c-b:R2 c-d:R3 d-b:L1") == 3
    # R0 + (R1 + s L1) | (R2 + s L2): D = 0 forced, four dimensions for five elements
    assert family_dimension("a-c:R0 c-d:R1 d-b:L1 c-e:R2 e-b:L2") == 4


@pytest.mark.slow
def test_ladenheim_catalogue():
    cat = ladenheim()
    assert len(cat.kept) == 108
    assert cat.by_elements() == {1: 3, 2: 6, 3: 16, 4: 34, 5: 49}
    redundant = cat.redundant()
    # Morelli and Smith: 4 four-element (three resistors, one reactive) Zobel networks; 20 Zobel and 4
    # forced-coefficient five-element series-parallel networks; 4 bridges Y-Delta-equivalent to the latter
    groups = collections.Counter((n.n_elements, n.n_reactive, n.series_parallel) for n in redundant)
    assert groups == {(4, 1, True): 4, (5, 2, True): 24, (5, 2, False): 4}
    assert len(cat.kept) + len(redundant) == 148 - 8      # their 148 hold eight of four resistors
    assert all(why == REDUCIBLE for n, why in cat.removed if n not in redundant)
    assert all(not n.irreducible for n, why in cat.removed if why == REDUCIBLE)
    assert {"R", "L1", "C1", "L1 + C1", "L1 | C1"} <= {n.name for n in cat.kept}
