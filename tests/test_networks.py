"""Bridge presets Z1-Z9: derivation, identification against the print, paper claims, CLI."""
from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp

from formulations.paper import presets as networks
from formulations.paper import data as paper
from formulations.model.netlist import Netlist, NetlistError
from formulations.paper.presets import PRESETS, S, SYMBOLS, derived_coefficients, printed_disagreements

NAMES = list(PRESETS)


def _polys(coefficients):
    num = sum(coefficients[k] * S**paper.POWER[k] for k in "ABCDE")
    den = sum(coefficients[k] * S**paper.POWER[k] for k in "FGHIJ")
    return num, den


@pytest.fixture(scope="module")
def identified():
    return networks.identify()


# -- derivation --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_symbolic_admittance_equals_derived_coefficients(name):
    num, den, s, _ = Netlist.parse(PRESETS[name]).symbolic_admittance()
    n, d = (p.subs(S, s) for p in _polys(derived_coefficients(name)))
    assert sp.expand(num * d - den * n) == 0
    assert d != 0


@pytest.mark.parametrize("name", NAMES)
def test_numeric_admittance_matches_sympy(name):
    rng = np.random.default_rng(sum(map(ord, name)))
    net = Netlist.parse(PRESETS[name])
    num, den = _polys(derived_coefficients(name))
    y = sp.lambdify([S, *SYMBOLS.values()], num / den)
    for values in (paper.TABLE2_SI[name], dict(zip(SYMBOLS, 10 ** rng.uniform(-3, 3, 5)))):
        s = rng.normal(size=8) * 30 + 1j * rng.normal(size=8) * 30
        expected = np.array([complex(y(x, *(values[k] for k in SYMBOLS))) for x in s])
        np.testing.assert_allclose(net.admittance(values, s), expected, rtol=1e-9)


def test_printed_scaling_is_the_canonical_one():
    # lambda = 1 for every preset, so presets and free netlists are normalised alike
    for name in NAMES:
        assert derived_coefficients(name) == derived_coefficients(PRESETS[name])


def test_canonical_normalisation_of_free_netlists():
    r2, r3 = sp.symbols("R2 R3", positive=True)
    c = derived_coefficients("a-b:R2 a-b:R3")
    assert c == {**dict.fromkeys("ABCDEFGHIJ", 0), "E": r2 + r3, "J": r2 * r3}
    assert derived_coefficients(Netlist.parse("a-c:L1 c-b:R")) == {**dict.fromkeys("ABCDEFGHIJ", 0),
                                                                  "E": 1, "I": SYMBOLS["L1"], "J": SYMBOLS["R"]}
    with pytest.raises(NetlistError, match="degree above 4"):
        derived_coefficients("a-c:L1 c-b:C1 c-d:L2 d-b:C2 d-e:L3 e-b:C3")


# -- identification ----------------------------------------------------------------------------

def test_thirty_placements_fall_into_nine_classes():
    placements, classes = networks.placements(), networks.symmetry_classes()
    assert len(placements) == 30
    assert len(classes) == 9
    assert sorted(p for c in classes for p in c) == placements


def test_node_symmetries_preserve_the_admittance():
    rng = np.random.default_rng(7)
    values = dict(zip(SYMBOLS, 10 ** rng.uniform(-2, 2, 5)))
    s = np.array([0.3 + 2j, -1 + 0.5j])
    for names in networks.labellings("CRLCL"):
        ys = [Netlist.parse(networks.netlist_text(networks.permute(names, g))).admittance(values, s)
              for g in networks.NODE_SYMMETRIES]
        np.testing.assert_allclose(ys, [ys[0]] * 4, rtol=1e-12)


def test_the_nine_classes_realise_different_admittances():
    rng = np.random.default_rng(3)
    values = dict(zip(SYMBOLS, 10 ** rng.uniform(-2, 2, 5)))
    s = np.array([0.7 + 1.3j])
    seen = {}
    for orbit, text in networks.candidates():
        key = np.round(Netlist.parse(text).admittance(values, s)[0], 10)
        assert seen.setdefault(complex(key), orbit) == orbit


def test_identification_reproduces_presets(identified):
    assert {name: m.netlist for name, m in identified.items()} == PRESETS
    assert len({m.placement_class for m in identified.values()}) == 9


def test_every_print_is_matched_in_at_least_nine_coefficients(identified):
    agreeing = {name: m.agreeing for name, m in identified.items()}
    assert agreeing == {**dict.fromkeys(NAMES, 10), "Z4": 9, "Z9": 9}
    for name, m in identified.items():
        assert all(n < m.agreeing or d > m.distance for _, n, d in m.runners_up)


@pytest.mark.parametrize("name", ["Z4", "Z9"])
def test_ties_are_broken_by_the_table2_values(identified, name):
    # a relabelled network of the same class matches the print equally well (one
    # other coefficient off); at the Table 2 values it is >20x farther from the print
    m = identified[name]
    text, agreeing, distance = m.runners_up[0]
    assert agreeing == m.agreeing
    assert distance > 20 * m.distance


# -- the paper's claims and typos --------------------------------------------------------------

def test_printed_disagreements_are_exactly_the_known_typos():
    found = {name: printed_disagreements(name) for name in NAMES}
    assert found == {
        **{name: [] for name in NAMES},
        # (A4) copies H of Z7; the bridge inductor is L1, so L1 C1 should read L2 C1
        "Z4": [{"coefficient": "H", "printed": "R*L1*(C1+C2)+R*L2*C2", "derived": "R*(C1*L2 + C2*L1 + C2*L2)"}],
        # (A12) prints R L2 C1 where the derivation gives R L2 C2
        "Z9": [{"coefficient": "H", "printed": "R*L1*(C1+C2)+R*L2*C1", "derived": "R*(C1*L1 + C2*L1 + C2*L2)"}],
    }


def test_numerator_degree_three_for_z1_z9_and_denominator_three_for_z3_z8():
    for name, zeros in paper.CLAIMED_ZERO.items():
        for k in zeros:
            assert derived_coefficients(name)[k] == 0, (name, k)
    assert {n: networks.degrees(derived_coefficients(n)) for n in ("Z1", "Z9", "Z3", "Z8")} == {
        "Z1": (3, 4), "Z9": (3, 4), "Z3": (4, 3), "Z8": (4, 3)}


def test_strictly_biquartic_claim():
    strict = [n for n in NAMES if networks.degrees(derived_coefficients(n)) == (4, 4)]
    assert strict == list(paper.CLAIMED_STRICTLY_BIQUARTIC)


def test_zero_constant_terms_agree_with_the_print():
    # not discussed in the text: Z1 and Z4 have a zero at s = 0, Z3 and Z5 a pole there
    zero = {n: [k for k in "EJ" if derived_coefficients(n)[k] == 0] for n in NAMES}
    assert {n: v for n, v in zero.items() if v} == {"Z1": ["E"], "Z4": ["E"], "Z3": ["J"], "Z5": ["J"]}
    for n, keys in zero.items():
        assert all(paper.PRINTED_COEFFICIENTS[n][k] == "0" for k in keys)


def _dimension_ok(expr, power: int, numerator: bool) -> bool:
    """Every term of a coefficient of s^power has the dimension Y = 1/Z requires.

    L = ohm s, C = s/ohm, R = ohm: numerator terms must be s^power, denominator
    terms ohm s^power.
    """
    ohm, sec = sp.symbols("ohm sec", positive=True)
    units = {SYMBOLS["L1"]: ohm * sec, SYMBOLS["L2"]: ohm * sec, SYMBOLS["C1"]: sec / ohm,
             SYMBOLS["C2"]: sec / ohm, SYMBOLS["R"]: ohm}
    want = sec**power * (1 if numerator else ohm)
    return all(sp.simplify(term.xreplace(units) / want).free_symbols.isdisjoint({ohm, sec})
               for term in sp.Add.make_args(sp.expand(expr)) if term != 0)


@pytest.mark.parametrize("name", NAMES)
def test_printed_and_derived_coefficients_are_dimensionally_consistent(name):
    for source in (networks.printed(name), derived_coefficients(name)):
        for k, expr in source.items():
            assert _dimension_ok(expr, paper.POWER[k], k in "ABCDE"), (name, k, expr)


def test_paper_tables_in_si():
    assert paper.TABLE2_SI["Z7"] == {"C1": 0.1931, "C2": 0.6447, "R": 615.0, "L1": 0.001, "L2": 0.001}
    for k, (lo, hi) in paper.TABLE6_mF_mH.items():
        assert (lo, hi) == pytest.approx((0.5 * paper.TABLE2_mF_mH["Z7"][k], 1.5 * paper.TABLE2_mF_mH["Z7"][k]))
        assert paper.TABLE6_SI[k] == pytest.approx((lo * 1e-3, hi * 1e-3) if k != "R" else (lo, hi))


# -- resolve and CLI ---------------------------------------------------------------------------

def test_resolve_names_and_netlists():
    assert networks.resolve("Z7").text() == PRESETS["Z7"]
    assert networks.resolve("a-b:R").names == ("R",)


@pytest.mark.parametrize("bad", ["Z10", "Z0", "z7", ""])
def test_unknown_name_is_one_line_error(bad):
    with pytest.raises(NetlistError) as err:
        networks.resolve(bad)
    message = str(err.value)
    assert "\n" not in message and all(n in message for n in NAMES)


def test_cli_json_shape(capsys):
    from studies.cli import main

    assert main(["networks", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [item["name"] for item in data] == NAMES
    for item in data:
        assert set(item) == {"name", "netlist", "coefficients", "printed_disagreements"}
        assert item["netlist"] == PRESETS[item["name"]]
        assert list(item["coefficients"]) == list("ABCDEFGHIJ")
        derived = derived_coefficients(item["name"])
        for k, text in item["coefficients"].items():
            assert sp.expand(sp.sympify(text, locals=SYMBOLS) - derived[k]) == 0
        for d in item["printed_disagreements"]:
            assert set(d) == {"coefficient", "printed", "derived"}
        assert item["printed_disagreements"] == printed_disagreements(item["name"])


def test_cli_table(capsys):
    from studies.cli import main

    assert main(["networks"]) == 0
    out = capsys.readouterr().out
    assert all(PRESETS[n] in out for n in NAMES)
    assert "H: printed R*L1*(C1+C2)+R*L2*C2" in out


def test_printed_disagreements_of_unknown_name():
    with pytest.raises(NetlistError, match="valid names are Z1"):
        printed_disagreements("Z0")
