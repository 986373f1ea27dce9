"""The bound engine (issue 11): J never rises with the degree, active <= passive, n = 0 is Z0*, every
passive optimum positive real, resume recomputes nothing, the atlas comparison and the admittances'
structure against hand-derived values, the report's numbers are the result's. Small runs, in-process
(``scheduler="sync"``); the Dask path is in test_bound_cli.py."""


import pytest

from formulations.errors import InputError
from formulations.operating_point import OperatingPoint
from formulations.problems.retuned import best_damper
from studies.bound import engine, run_bound
from studies.bound.compare import compare, load_atlas, of_network, structure
from studies.options import jsonable
from studies.report.bound import bound_section, summary

POINT = OperatingPoint.at()
SMALL = dict(max_degree=2, starts=1, active=True, scheduler="sync", progress=False)
#: equal admittances re-evaluated by the numpy path (a padded state, another realisation) agree to this
RTOL = 1e-9


def fake_atlas(point=POINT):
    """Two networks by hand: the resistor at Z0*'s damping (J = Z0*'s), and R parallel to C1 at a J we
    choose (only the comparison reads it)."""
    z = best_damper(point)
    r_ohm = point.motor_constant / z.damping_Ns_per_m  # the motor turns a resistor R into k_t k_e / R N s/m
    nets = [{"name": "R", "netlist": "a-b:R", "n_L": 0, "n_C": 0, "feasible": True, "J": z.J,
             "values": {"R": r_ohm}, "paper_name": None},
            {"name": "R | C1", "netlist": "a-b:R a-b:C1", "n_L": 0, "n_C": 1, "feasible": True, "J": 0.9,
             "values": {"R": r_ohm, "C1": 1e-3}, "paper_name": "Zx"}]
    return {"operating_point": point.replace(box="wide").to_dict(), "networks": nets}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("bound")
    return run_bound(**SMALL, out_dir=out, atlas=[fake_atlas()]), out


def test_the_bound_never_rises_with_the_degree(small):
    r, _ = small
    for chain in (r.degrees, r.active):
        js = [d.J for d in chain]
        assert all(j is not None for j in js)
        for lo, hi in zip(js[1:], js[:-1]):
            assert lo <= hi * (1 + RTOL)


def test_the_active_curve_is_never_above_the_bound(small):
    r, _ = small
    for p, a in zip(r.degrees, r.active):
        assert (p.n, p.active, a.active) == (a.n, False, True)
        assert a.J <= p.J * (1 + RTOL)


def test_degree_zero_is_the_retuned_damper(small):
    r, _ = small
    z = best_damper(POINT)  # an independent 1-D solve (grid, bisection of the BA boundary)
    assert r.degrees[0].J == pytest.approx(z.J, rel=1e-6)
    # Y is the constant k/c... of that damper: the admittance seen through the motor constant
    y = r.degrees[0].admittance
    assert len(y.den) == 1 and y.num[-1] * POINT.motor_constant == pytest.approx(z.damping_Ns_per_m, rel=1e-4)
    assert r.degrees[0].resistors == 1  # a damper is one resistor


def test_every_passive_optimum_is_positive_real_and_feasible(small):
    r, _ = small
    for d in r.degrees:
        assert d.positive_real is True
        assert d.rms is not None and d.n_feasible >= 1 and 1 <= d.reached <= d.n_starts
        assert d.J == pytest.approx(d.rms["DTL"] / r.degrees[0].rms["DTL"] * r.degrees[0].J, rel=1e-9)


def test_a_rerun_recomputes_nothing(small, monkeypatch):
    r, out = small
    calls = []
    real = engine.solve_start
    monkeypatch.setattr(engine, "solve_start", lambda *a: calls.append(a) or real(*a))
    again = run_bound(**SMALL, out_dir=out, atlas=[fake_atlas()], write=False)
    assert calls == [] and again.n_solved == 0 and again.n_resumed == r.n_solved + r.n_resumed
    assert [d.J for d in again.degrees + again.active] == [d.J for d in r.degrees + r.active]


def test_the_files_are_written(small):
    _, out = small
    for name in ("bound.md", "bound.json", "bound.png", "bound_response.png", "bound.jsonl"):
        assert (out / name).stat().st_size > 0


def test_the_resistor_attains_degree_zero_and_the_gap_is_the_ratio(small):
    r, _ = small
    c0, c1 = r.comparison(0, "wide"), r.comparison(1, "wide")
    assert c0.name == "R" and c0.attains and abs(c0.gap) < 1e-6 and c0.values["R"] > 0
    assert c1.name == "R" or c1.name == "R | C1"
    # R | C1 at J = 0.9 is worse than R (Z0*, J ~ 0.896): the best with <= 1 reactive element is R
    assert c1.name == "R" and c1.gap == pytest.approx(best_damper(POINT).J / r.degrees[1].J - 1, rel=1e-9)
    assert r.paper_nine[0]["name"] == "Zx" and r.paper_nine[0]["J"] == 0.9


def test_an_atlas_at_another_speed_is_noted_not_compared():
    r = run_bound(max_degree=0, starts=0, active=False, scheduler="sync", out_dir=None,
                  atlas=[fake_atlas(POINT.replace(speed_m_s=10.0))])
    assert r.comparisons == () and "10 m/s" in r.atlas_notes[0]


def test_structure_by_hand():
    # (s - 1)(s + 2) / ((s + 1 - 2j)(s + 1 + 2j)): one complex pole pair, one zero in Re s > 0
    s = structure([-1 + 2j, -1 - 2j], [1.0, -2.0], 0.0)
    assert (s.degree, s.finite_poles, s.complex_pole_pairs, s.rhp_zeros, s.poles_at_zero) == (2, 2, 1, 1, 0)
    # R | C: Y = 1/R + C s, the improper part b = C and no finite pole
    n = of_network("a-b:R a-b:C1", {"R": 2.0, "C1": 0.25})
    assert (n.degree, n.finite_poles, n.improper_F) == (1, 0, 0.25)
    # R | L: Y = 1/R + 1/(L s), one pole at s = 0
    n = of_network("a-b:R a-b:L1", {"R": 2.0, "L1": 0.5})
    assert (n.degree, n.finite_poles, n.poles_at_zero, n.improper_F) == (1, 1, 1, 0.0)


def test_a_gap_names_what_the_bound_has(small):
    r, _ = small
    d2 = r.degrees[2]
    c = compare(2, d2.J, d2.admittance, fake_atlas())
    assert not c.attains and c.gap > 1e-3
    assert c.differences and all(isinstance(t, str) and t for t in c.differences)
    # the bound's degree exceeds the resistor's (degree 0) unless the optimum is a constant
    assert c.bound_structure.degree >= 1 and c.network_structure.degree == 0
    assert any("degree" in t for t in c.differences)


def test_the_report_states_the_results_numbers(small):
    r, _ = small
    d = jsonable(r)
    text = bound_section({"runs": [d]})
    s = summary(d)
    for row, deg, act in zip(s["rows"], r.degrees, r.active):
        assert row["J"] == deg.J and row["active_J"] == act.J
        assert f"| {deg.n} | {deg.J:.5f} |" in text and f"{act.J:.5f}" in text
        assert row["price_of_passivity"] == pytest.approx(deg.J / act.J - 1)
        assert row["atlas"]["wide"]["gap"] == r.comparison(deg.n, "wide").gap
    assert f"J = {r.z0_star.J:.5f}" in text


def test_bad_input_is_an_input_error(tmp_path):
    with pytest.raises(InputError):
        run_bound(max_degree=-1, scheduler="sync", out_dir=None)
    with pytest.raises(InputError):
        run_bound(starts=1.5, scheduler="sync", out_dir=None)
    with pytest.raises(InputError):
        load_atlas(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(InputError):
        load_atlas(tmp_path / "bad.json")
    (tmp_path / "other.json").write_text('{"rows": []}')
    with pytest.raises(InputError):
        load_atlas(tmp_path / "other.json")


def test_the_study_section_runs_the_bound_against_the_atlas_section(tmp_path, monkeypatch):
    from studies import study
    from studies.report import render

    settings = {"max_degree": 1, "starts": 1, "speeds": None}
    s = study.Study(tmp_path, "quick", POINT, False, {"atlas": {"wide": fake_atlas()}}, settings)  # no Dask: "sync"
    section = study.section_bound(s)
    (run,) = section["runs"]
    assert run["files"]["md"] == "bound/20ms/bound.md" and (tmp_path / run["files"]["md"]).exists()
    assert {c["box"] for c in run["comparisons"]} == {"wide"}
    report = render({"bound": jsonable(section)}, full=False)
    assert "# Immittance bound" in report and f"{run['degrees'][1]['J']:.5f}" in report
