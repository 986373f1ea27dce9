"""The search beyond Atlas II: its pruning rules against exact functions, its families of networks, its fit."""
from __future__ import annotations

import itertools
import random

import numpy as np
import pytest
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from formulations.model.netlist import Netlist

S = sp.Symbol("s")


def exact_y(netlist: str, values: dict) -> tuple[sp.Poly, sp.Poly]:
    """Y(s) = num/den of a netlist at rational values, by nodal analysis in Q(s), cancelled (den monic)."""
    net = Netlist.parse(netlist)
    nodes = ["a", *net.internal_nodes]
    field = sp.QQ.frac_field(S)
    s = field.from_sympy(S)
    law = {"R": lambda v: 1 / v, "L": lambda v: 1 / (s * v), "C": lambda v: s * v}
    m = np.full((len(nodes), len(nodes)), field.zero, dtype=object)
    net.stamp(m, lambda e: law[e.kind](field.from_sympy(sp.Rational(values[e.name]))))
    m = m.tolist()
    rhs = DomainMatrix([[field.one]] + [[field.zero]] * (len(nodes) - 1), (len(nodes), 1), field)
    z = DomainMatrix(m, (len(nodes), len(nodes)), field).lu_solve(rhs).to_list()[0][0]
    num, den = sp.fraction(sp.cancel(field.to_sympy(1 / z)))
    num, den = sp.Poly(num, S, domain="QQ"), sp.Poly(den, S, domain="QQ")
    lc = den.LC()
    return num.quo_ground(lc), den.quo_ground(lc)


class _F:
    """A target as :func:`studies.smallest_prune.target_structure` reads it."""

    def __init__(self, num: sp.Poly, den: sp.Poly):
        self.num, self.den = tuple(num.all_coeffs()), tuple(den.all_coeffs())


def _values(netlist: str, rng: random.Random) -> dict:
    return {e.name: sp.Rational(rng.randint(2, 40), rng.randint(2, 40)) for e in Netlist.parse(netlist).elements}


def _target(num, den) -> dict:
    from studies.smallest_prune import target_structure

    return target_structure(_F(sp.Poly(num, S, domain="QQ"), sp.Poly(den, S, domain="QQ")))


def _powers(p: sp.Poly) -> set:
    return {m[0] for m in p.monoms()}


def _sample() -> list[str]:
    """Networks of every family: trees, W4, W4 with one more element, K3,3, the prism, K5 minus an edge."""
    from formulations.atlas.enumerate import _all
    from formulations.atlas.names import netlist_text
    from studies.smallest_graphs import beyond_trees

    rng = random.Random(3)
    trees = [netlist_text(t) for c in ((4, 1, 2), (3, 2, 1), (2, 0, 3)) for t in _all(c)]
    beyond = [t for c in ((5, 1, 1), (4, 2, 2), (3, 3, 0)) for _, t in beyond_trees(c)]
    return rng.sample(trees, 10) + rng.sample(beyond, 8)


def test_the_graph_powers_are_those_of_the_exact_function():
    from studies.smallest_prune import supports

    rng = random.Random(5)
    for text in _sample():
        num, den = exact_y(text, _values(text, rng))
        p_num, p_den = supports(text)
        span = max(max(p_num), max(p_den)) - min(min(p_num), min(p_den))
        exact = (_powers(num), _powers(den))
        # the orders at 0 and infinity are the graph's at any values
        assert min(p_num) - min(p_den) == min(exact[0]) - min(exact[1]), text
        assert max(p_num) - max(p_den) == max(exact[0]) - max(exact[1]), text
        degree = max(num.degree(), den.degree()) - min(min(exact[0]), min(exact[1]))
        assert degree <= span, text
        if degree == span:          # nothing cancelled: the powers present are the graph's
            low = min(min(p_num), min(p_den)) - min(min(exact[0]), min(exact[1]))
            assert ({k - low for k in p_num}, {k - low for k in p_den}) == exact, text


def test_no_rule_prunes_a_network_against_its_own_function():
    from studies.smallest_prune import verdict

    rng = random.Random(7)
    for text in _sample():
        num, den = exact_y(text, _values(text, rng))
        assert verdict(text, _target(num.as_expr(), den.as_expr())) is None, text


def test_each_rule_on_a_case_known_by_hand():
    from studies.smallest_prune import verdict

    full = _target(S**2 + S + 1, S**2 + 2 * S + 3)               # complex poles, every coefficient nonzero
    assert verdict("a-b:R1 a-c:L1 c-b:R2", full) == "one kind"   # an RL function has real poles
    # capacitors on a-c, a-d, c-d: a loop, so four reactive elements give a function of degree 3 at most
    loop = "a-c:C1 a-d:C2 c-d:C3 c-b:R1 d-b:L1"
    num, den = exact_y(loop, {"C1": 1, "C2": 2, "C3": 3, "R1": 5, "L1": 7})
    assert max(num.degree(), den.degree()) == 3
    assert verdict(loop, _target(S**4 + S**3 + S**2 + S + 1, S**4 + 2 * S**3 + 3 * S**2 + 2 * S + 1)) == "degree"
    assert verdict("a-c:R1 c-d:L1 d-b:C1", full) == "ends"       # series R, L, C: Y(0) = 0, Y(inf) = 0
    # R + (L | C): Y = (1 + s^2 LC) / (R + sL + s^2 RLC), no s in the numerator
    assert verdict("a-c:R1 c-b:L1 c-b:C1", full) == "inner"
    assert verdict("a-c:R1 c-b:L1 c-b:C1", _target(S**2 + 1, S**2 + S + 1)) is None


def _fitter(num, den):
    import mpmath

    from formulations.synthesis.check import target
    from studies.smallest_search import Fitter

    t = target([float(c) for c in sp.Poly(num, S).all_coeffs()], [float(c) for c in sp.Poly(den, S).all_coeffs()])
    with mpmath.workdps(60):
        f = t.scaled()
    return t, Fitter(f)


def test_the_fit_finds_the_values_of_a_known_network():
    # R + (L | C) with R = L = C = 1 is (s^2 + 1) / (s^2 + s + 1)
    t, fit = _fitter(S**2 + 1, S**2 + S + 1)
    values, err = fit("a-c:R1 c-b:L1 c-b:C1")
    assert err < 1e-10
    assert {k: float(t.to_si(k[0], v)) for k, v in values.items()} == pytest.approx({"R1": 1, "L1": 1, "C1": 1})


def test_the_fit_finds_a_seven_element_wheel_network_from_its_function():
    from studies.smallest_graphs import wheel_networks

    _, text = wheel_networks("RRRRLLC")[5]
    vals = {e.name: sp.Rational(k, 7) for e, k in zip(Netlist.parse(text).elements, (2, 3, 5, 11, 13, 4, 9))}
    num, den = exact_y(text, vals)
    t, fit = _fitter(num.as_expr(), den.as_expr())
    found = fit(text)
    assert found is not None and found[1] < 1e-10
    got = {k: float(t.to_si(k[0], v)) for k, v in found[0].items()}    # the values need not be the ones put in
    for w in (0.1, 1.0, 10.0):
        want = complex((num.as_expr() / den.as_expr()).subs(S, sp.I * w))
        assert complex(Netlist.parse(text).admittance(got, 1j * w)[0]) == pytest.approx(want, rel=1e-8)


def _brute_key(text: str) -> tuple:
    """Canonical form of a netlist under every renaming of its inner nodes and of the two terminals."""
    net = Netlist.parse(text)
    inner = list(net.internal_nodes)
    keys = []
    for a, b in (("a", "b"), ("b", "a")):
        for perm in itertools.permutations(range(len(inner))):
            ren = {a: "a", b: "b", **{n: f"n{p}" for n, p in zip(inner, perm)}}
            keys.append(tuple(sorted((*sorted((ren[e.node_p], ren[e.node_n])), e.kind) for e in net.elements)))
    return min(keys)


def test_the_three_connected_families_hold_each_network_once():
    from studies.smallest_graphs import BASES, _netlist, beyond_trees

    listed = [t for nm, t in beyond_trees((6, 1, 1)) if not nm.startswith(("W4", "R ", "L ", "C "))]
    keys = [_brute_key(t) for t in listed]
    assert len(keys) == len(set(keys))
    every = set()
    for _, edges, port in BASES[2:]:            # every colouring of K3,3, the prism and K5 minus an edge
        for colour in set(itertools.permutations("RRRRRRLC")):
            every.add(_brute_key(_netlist(edges, port, colour)))
    assert set(keys) == every


def test_the_networks_beyond_the_trees_are_no_trees():
    from formulations.atlas.graph import network_tree
    from formulations.errors import InputError
    from studies.smallest_graphs import beyond_trees

    nets = beyond_trees((5, 2, 1))
    assert len({nm for nm, _ in nets}) == len(nets)
    for _, text in random.Random(2).sample(nets, 40):
        assert len(Netlist.parse(text).elements) == 8
        with pytest.raises(InputError):
            network_tree(text)


def test_the_degree_2_seven_element_set_is_the_earlier_searchs():
    from studies.smallest_search import search_set

    assert len(search_set(2, (7,))) == 284          # 242 trees and 42 wheel networks, as searched before


def test_the_cli_refuses_bad_input_in_one_line(capsys):
    from studies.smallest_search import main

    assert main(["docs/data/atlas2/bound.json", "--degree", "9", "--count"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "no optimum of that degree" in err
    with pytest.raises(SystemExit) as exc:
        main(["docs/data/atlas2/bound.json", "--sizes", "9"])
    assert exc.value.code == 2


def test_the_enumeration_and_the_counting_module_agree_at_seven_elements():
    from formulations.atlas.count import irreducible_network_counts
    from formulations.atlas.enumerate import _all
    from formulations.atlas.tree import irreducible

    # 242: the irreducible seven-element trees with one L and one C of the first degree-2 search
    assert irreducible_network_counts(7)[(5, 1, 1)] == sum(map(irreducible, _all((5, 1, 1)))) == 242


def test_count_prints_every_network_accounted_for(capsys):
    import json

    from studies.smallest_search import main

    assert main(["docs/data/atlas2/bound.json", "--degree", "2", "--sizes", "7", "--count", "--json"]) == 0
    row = json.loads(capsys.readouterr().out)["by_size"]["7"]
    # the irreducible ones with an L and a C are the 284 of the first degree-2 search; none fitted with --count
    assert row["networks"] - row["reducible"] - row["one kind"] == 284 and row["fitted"] == 0
    assert row["networks"] == row["reducible"] + row["one kind"] + row["degree"] + row["ends"] + row["inner"] + row["to fit"]


#: seven elements, three reactive: (R1 + C1) | (R2 + ((R3 + L1) | (R4 + L2))); with R3 / L1 = R4 / L2 the two RL
#: branches share their pole, which cancels, and Y has degree 2 (zeros off the real axis)
CANCELLING = "a-c:R1 c-b:C1 a-d:R2 d-e:R3 e-b:L1 d-f:R4 f-b:L2"


def test_the_search_of_three_reactive_elements_finds_a_cancelling_network_of_degree_2():
    from formulations.atlas import canonical_name
    from formulations.atlas.enumerate import _all
    from formulations.atlas.names import name, netlist_text
    from formulations.atlas.tree import irreducible
    from studies.smallest_prune import verdict
    from studies.smallest_search import _splits

    vals = {"R1": sp.Rational(1, 2), "C1": sp.Rational(1, 3), "R2": sp.Rational(1, 2), "R3": 1, "L1": 2, "R4": 3, "L2": 6}
    num, den = exact_y(CANCELLING, vals)
    assert max(num.degree(), den.degree()) == 2 and den.eval(0) != 0          # three reactive elements, degree 2
    generic = exact_y(CANCELLING, {**vals, "L2": 5})
    assert max(generic[0].degree(), generic[1].degree()) == 3                  # the cancellation is the values'
    target = _target(num.as_expr(), den.as_expr())
    assert target["complex"]
    assert (4, 2, 1) in _splits(3, 7)               # the trees of search_set(3, (7,)) with four R, two L and a C
    listed = {name(t): netlist_text(t) for t in _all((4, 2, 1)) if irreducible(t)}
    text = listed[canonical_name(CANCELLING)]                                   # the K = 3 set holds it
    assert verdict(text, target) is None                                        # no rule prunes it
    t, fit = _fitter(num.as_expr(), den.as_expr())
    found = fit(text)
    assert found is not None and found[1] < 1e-10
    got = {k: float(t.to_si(k[0], v)) for k, v in found[0].items()}
    # the values need not cancel the pole: the fit may reach the function in the limit where one RL branch opens (a
    # smaller network's), with the pole and zero left far outside the band; either way the function is the target's
    for w in (1e-3, 0.3, 3.0, 1e2):
        want = complex((num.as_expr() / den.as_expr()).subs(S, sp.I * w))
        assert complex(Netlist.parse(text).admittance(got, 1j * w)[0]) == pytest.approx(want, rel=1e-8)


def test_plan_takes_the_reactive_count_apart_from_the_degree():
    from studies.smallest_search import enumerated, log_name, plan

    target = _target(S**2 + S + 1, S**2 + 2 * S + 3)
    counts, todo = plan(target, 2, (5,), reactive=3)
    assert counts["5"]["networks"] == enumerated(3, 5)["networks"] != enumerated(2, 5)["networks"]
    assert todo and all(sum(e.kind != "R" for e in Netlist.parse(t).elements) == 3 for _, t in todo)
    assert log_name(2, 2, 7) == "search_n2_7.jsonl" and log_name(2, 3, 7) == "search_n2_k3_7.jsonl"
    assert log_name(2, 3, 7, seeds=5) == "search_n2_k3_7_s5.jsonl"


def test_the_cli_refuses_fewer_reactive_elements_than_the_degree(capsys):
    from studies.smallest_search import main

    assert main(["docs/data/atlas2/bound.json", "--degree", "3", "--reactive", "2", "--count"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--reactive 2" in err
    assert main(["docs/data/atlas2/bound.json", "--degree", "2", "--seeds", "0", "--count"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--seeds 0" in err
