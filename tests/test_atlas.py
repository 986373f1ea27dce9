"""The topology atlas engine: every network once, the JSON it prints, resume after an interruption,
reductions derived by hand, the physics of the verdicts, bad input. Small atlases only, in-process
(``--scheduler sync``); the Dask paths are in test_atlas_dask.py."""

import json
import math

import pytest

from formulations.atlas import enumerate_networks
from formulations.h2.lyapunov import evaluate
from formulations.model.netlist import Netlist
from formulations.model.quartercar import QuarterCar
from formulations.operating_point import OperatingPoint
from studies.atlas import run_atlas, solve_network
from studies.atlas.reduce import reduce_optimum
from studies.atlas.solve import at_bounds, kindwise_corners
from studies.cli import main
from studies.report.atlas import atlas_conclusion, atlas_section

#: K = 1 by hand: the resistor alone, and R with one inductor or capacitor in series or in parallel
K1_NAMES = {"R", "R + C1", "R | C1", "R + L1", "R | L1"}
NETWORK_KEYS = {"name", "netlist", "n_L", "n_C", "series_parallel", "irreducible", "feasible", "J", "values",
                "rms", "at_bounds", "reduces_to", "positive_real", "n_evals", "wall_s"}
POINT = OperatingPoint.at()


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("atlas1")
    return run_atlas(max_reactive=1, starts=3, scheduler="sync", out_dir=out, progress=False), out


def by_name(result):
    return {r.name: r for r in result.networks}


def test_every_network_is_present_once_with_its_point(small):
    result, out = small
    names = [r.name for r in result.networks]
    assert sorted(names) == sorted(K1_NAMES)
    lines = [json.loads(line) for line in (out / "atlas.jsonl").read_text().splitlines()]
    assert sorted(d["name"] for d in lines) == sorted(K1_NAMES)
    assert all(OperatingPoint.from_dict(d["operating_point"]) == POINT for d in lines)
    for f in ("atlas.md", "atlas.csv", "atlas.json", "atlas.png"):
        assert (out / f).stat().st_size > 0
    assert len((out / "atlas.csv").read_text().splitlines()) == 1 + len(K1_NAMES)


def test_the_physics_of_the_small_atlas(small):
    """R alone is Z0* (a damper k_t k_e / R); R in series with a capacitor has no damping path at body
    frequencies (the inerter is at most 0.8 kg) and is infeasible; R | C1 adds an inerter and beats Z0*."""
    result, _ = small
    r = by_name(result)
    z = result.z0_star
    assert r["R"].feasible and math.isclose(r["R"].J, z.J, rel_tol=1e-4)
    assert math.isclose(POINT.motor_constant / r["R"].values["R"], z.damping_Ns_per_m, rel_tol=1e-2)
    assert not r["R + C1"].feasible and r["R + C1"].reduction is None
    assert "passes a capacitor" in r["R + C1"].infeasible_reason and r["R + C1"].violation > 0
    assert r["R | C1"].J < z.J * (1 - 1e-3) and r["R | C1"].at_bounds == {"C1": "upper"}
    assert [b.name for b in result.beating_z0()][0] == "R | C1"
    # every passive network is positive real
    assert all(x.positive_real for x in result.networks), [x.passivity.reason for x in result.networks]
    # the reported RMS is the numpy path's, straight through formulations.h2
    for x in result.feasible:
        rms = evaluate(QuarterCar(Netlist.parse(x.netlist)), x.values, POINT.road, POINT.vehicle)
        assert math.isclose(rms.DTL, x.rms.DTL, rel_tol=1e-12)


def test_an_inductor_at_its_lower_bound_is_a_short(small):
    """R + L1 with L1 at 1e-9 H: a spring k_t k_e / L1 of about 1e9 N/m in series with the damper, i.e.
    rigid: it reduces to R and shares R's family."""
    result, _ = small
    r = by_name(result)["R + L1"]
    assert r.at_bounds == {"L1": "lower"}
    assert r.reduces_to == "R" and r.reduction.replaced == {"L1": "short"}
    family = next(f for f in result.families if "R" in f.members)
    assert set(family.members) == {"R", "R + L1"}
    assert len(result.families) == 3  # {R, R + L1}, {R | C1}, {R | L1}; R + C1 is infeasible


def test_reductions_by_hand():
    net = Netlist.parse("a-b:R a-b:C1")
    values = {"R": 8.57e-4, "C1": 1e-9}  # a capacitor at its lower bound: an inerter of 1e-9 kg, an open
    rms = evaluate(QuarterCar(net), values, POINT.road, POINT.vehicle)
    base = evaluate(QuarterCar(None), {"c": POINT.baseline_damping_Ns_per_m}, POINT.road, POINT.vehicle)
    red, _ = reduce_optimum(net, values, rms.DTL / base.DTL, POINT)
    assert red.name == "R" and red.replaced == {"C1": "open"} and red.netlist == "a-b:R"
    # a resistor at its lower bound is a short; what is left (L1 alone) has no damper: not kept
    net = Netlist.parse("a-c:R c-b:L1")
    values = {"R": 1e-9, "L1": 0.5}
    red, _ = reduce_optimum(net, values, 1.0, POINT)
    assert red.name == "R + L1" and red.replaced == {} and "not stable" in red.rejected["R"]
    # the resistor alone at its lower bound would join the terminals: never kept
    red, _ = reduce_optimum(Netlist.parse("a-b:R"), {"R": 1e-9}, 1.0, POINT)
    assert red.name == "R" and "short" in red.rejected["R"]


def test_corners_and_bounds():
    labels = [lab for lab, _ in kindwise_corners(("L1", "R", "C1", "L2"), [-9] * 4, [0, 3, 0, 0])]
    assert len(labels) == 8 and len(set(labels)) == 8
    x = dict(kindwise_corners(("L1", "R", "C1", "L2"), [-9] * 4, [0, 3, 0, 0]))["C+L-R+"]
    assert x.tolist() == [-9, 3, 0, -9]
    assert at_bounds({"L1": 1e-9, "C1": 0.8, "R": 1.0}, POINT) == {"L1": "lower", "C1": "upper"}


def test_resume_solves_only_what_is_missing(tmp_path):
    first = run_atlas(max_reactive=1, starts=2, scheduler="sync", out_dir=tmp_path, progress=False)
    store = tmp_path / "atlas.jsonl"
    lines = store.read_text().splitlines()
    kept = lines[:2] + [lines[2][: len(lines[2]) // 2]]  # an interruption cut the third line short
    store.write_text("\n".join(kept) + "\n")
    second = run_atlas(max_reactive=1, starts=2, scheduler="sync", out_dir=tmp_path, progress=False)
    assert (second.n_solved, second.n_resumed) == (3, 2)
    names = [json.loads(line)["name"] for line in store.read_text().splitlines()[:2] + store.read_text().splitlines()[3:]]
    assert sorted(names) == sorted(K1_NAMES)
    before = {r.name: r for r in first.networks}
    for r in second.networks:
        assert r.J == before[r.name].J
    # other starts are another run: all solved again, the old lines kept
    third = run_atlas(max_reactive=1, starts=3, seed=1, scheduler="sync", out_dir=tmp_path, progress=False,
                      write=False)
    assert third.n_solved == len(K1_NAMES)


def test_cli_json_and_list(tmp_path, capsys):
    assert main(["atlas", "--max-reactive", "1", "--starts", "2", "--scheduler", "sync", "--out", str(tmp_path),
                 "--no-progress", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"operating_point", "networks", "families", "wall_s"} <= set(out)
    assert len(out["networks"]) == len(K1_NAMES)
    for d in out["networks"]:
        assert NETWORK_KEYS <= set(d)
    assert OperatingPoint.from_dict(out["operating_point"]) == POINT
    assert sum(f["size"] for f in out["families"]) == sum(d["feasible"] for d in out["networks"])
    assert main(["atlas", "--list", "--max-reactive", "1", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["networks"]
    assert {d["name"] for d in listed} == K1_NAMES
    assert all({"name", "netlist", "n_L", "n_C", "series_parallel", "irreducible"} <= set(d) for d in listed)


def test_a_run_archived_and_resumed_elsewhere_solves_nothing_again(tmp_path, capsys):
    base = ["atlas", "--max-reactive", "1", "--starts", "1", "--scheduler", "sync", "--no-progress", "--json"]
    assert main([*base, "--out", str(tmp_path / "a"), "--archive", str(tmp_path / "ship")]) == 0
    first = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in (tmp_path / "ship").iterdir()) == ["atlas.jsonl.xz", "atlas_exact.jsonl.xz"]
    assert main([*base, "--out", str(tmp_path / "b"), "--resume-from", str(tmp_path / "ship")]) == 0
    again = json.loads(capsys.readouterr().out)
    assert (first["n_solved"], again["n_solved"], again["n_resumed"]) == (len(K1_NAMES), 0, len(K1_NAMES))
    assert [(d["name"], d["J"]) for d in again["networks"]] == [(d["name"], d["J"]) for d in first["networks"]]
    # a folder with no archive: one line naming it, exit 2, nothing solved
    assert main([*base, "--out", str(tmp_path / "c"), "--resume-from", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(tmp_path / "a") in err and "no atlas archive" in err
    assert not (tmp_path / "c" / "atlas.jsonl").exists()
    (tmp_path / "torn").mkdir()
    (tmp_path / "torn" / "atlas.jsonl.xz").write_bytes((tmp_path / "ship" / "atlas.jsonl.xz").read_bytes()[:40])
    assert main([*base, "--out", str(tmp_path / "d"), "--resume-from", str(tmp_path / "torn")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "atlas.jsonl.xz" in err and "xz" in err


def test_wide_box_is_recorded(tmp_path):
    wide = OperatingPoint.at(box="wide")
    net = next(n for n in enumerate_networks(1) if n.name == "R | C1")
    r = solve_network(net, wide, starts=2)
    assert r.point == wide and r.point.box.name == "wide"
    assert r.values["C1"] > 0.8  # the wide box lets the inerter grow past the paper's bound
    assert r.feasible and r.positive_real


@pytest.mark.parametrize("argv", [["--max-reactive", "6", "--list"], ["--max-resistors", "4", "--list"], ["--box", "huge"], ["--starts", "-1"],
                                  ["--speed", "0"]])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv):
    with pytest.raises(SystemExit) if argv[0] in ("--starts", "--speed", "--max-reactive", "--max-resistors") else _no_raise():
        code = main(["atlas", *argv, "--out", str(tmp_path), "--scheduler", "sync", "--no-progress"])
        assert code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "error" in err


class _no_raise:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def test_the_polished_optimum_is_where_every_start_on_the_accurate_route_ends():
    """The mixed explorer on the fast route plus one accurate IPOPT polish against IPOPT from every
    start on the accurate route: the optima do not move (the full atlas compares all 720 networks; see the README)."""
    net = next(n for n in enumerate_networks(2) if n.name == "R | C1 | C2")
    fast = solve_network(net, POINT, starts=3)
    accurate = solve_network(net, POINT, starts=3, explore_route="hybrid", explorer="ipopt")
    # the mixed explorer: SLSQP from every start, IPOPT again from those SLSQP did not finish, one polish
    assert fast.polished and fast.explore_route == "fast"
    assert accurate.n_solves + 1 <= fast.n_solves <= 2 * accurate.n_solves + 1
    assert fast.explorer == "mixed" and accurate.explorer == "ipopt"
    assert not accurate.polished
    assert fast.feasible and accurate.feasible
    assert fast.J == pytest.approx(accurate.J, rel=1e-6)


def test_the_report_section_states_what_the_atlas_found():
    def atlas(best_J):
        nets = [{"name": "R", "J": 0.9, "feasible": True, "reduces_to": "R", "paper_name": None},
                {"name": "R | C1", "J": best_J, "feasible": True, "reduces_to": "R | C1", "paper_name": None},
                {"name": "R + C1", "J": None, "feasible": False, "reduces_to": None, "paper_name": None}]
        return {"operating_point": {"box": {"name": "paper"}}, "settings": {"max_reactive": 1}, "networks": nets,
                "families": [{"size": 1}, {"size": 1}], "z0_star": {"J": 0.9}}

    text = atlas_section({"paper": atlas(0.81)})
    assert "2 of 3 networks have a feasible design" in text and "`R | C1` with J = 0.81000" in text
    assert "gains 10.00% of DTL" in text and "1 networks beat Z0*" in text
    assert "gains 1.00% over Z0*" in atlas_conclusion({"paper": atlas(0.891)})


# -- atlas II: several resistors, the smallest network of each bound degree -----------------------

def test_two_resistors_are_one_damper(tmp_path):
    """R1 + R2 and R1 | R2 realise exactly the dampers R does: the same J as Z0*, and flagged reducible."""
    res = run_atlas(max_reactive=0, max_resistors=2, starts=1, scheduler="sync", out_dir=tmp_path, progress=False,
                    write=False)
    r = by_name(res)
    assert set(r) == {"R", "R1 + R2", "R1 | R2"}
    for name in r:
        assert r[name].feasible and math.isclose(r[name].J, res.z0_star.J, rel_tol=1e-4), name
    assert r["R"].network.irreducible and not r["R1 + R2"].network.irreducible
    assert res.settings["max_resistors"] == 2 and res.counts()["by_resistors"] == {"1": 1, "2": 2}


def test_the_smallest_network_of_each_degree_by_hand():
    from studies.atlas.smallest import smallest_networks

    def net(name, J, n_R, n_L, n_C, feasible=True):
        return {"name": name, "netlist": name, "J": J, "feasible": feasible, "values": {"R": 1.0}, "n_R": n_R,
                "n_L": n_L, "n_C": n_C}

    nets = [net("big", 0.79990, 1, 2, 2), net("two-R", 0.80001, 2, 1, 1), net("three-R", 0.800079, 3, 0, 1),
            net("small", 0.8100, 1, 0, 1), net("infeasible", 0.5, 1, 0, 1, feasible=False)]
    out = {x.degree: x for x in smallest_networks(nets, {0: 0.9, 1: 0.81, 2: 0.80, 3: 0.79})}
    assert set(out) == {1, 2, 3}                                  # degree 0 is the damper itself
    assert out[1].name == "small" and out[1].attains and out[1].n_elements == 2
    # within 1e-4 of 0.80 with at most two reactive elements: two-R and three-R (4 elements each), the
    # fewest resistors wins; big passes below 0.80 with four reactive elements: it exceeds the bound of
    # degree 2, it does not attain it
    assert out[2].name == "two-R" and out[2].attains and out[2].gap == pytest.approx(0.00001 / 0.80, rel=1e-6)
    # nothing of at most three reactive elements within 1e-4 of 0.79: the closest such network and its gap
    assert not out[3].attains and out[3].name == "two-R" and out[3].gap == pytest.approx(0.01001 / 0.79, rel=1e-6)
    # the closest network when several tie within 1e-6 of the least J: the smallest of them, not the one
    # a rounding put lowest (a 4-element network with one resistor open); a difference of 2e-6 is no tie
    tie = [net("C1 + (R | L1)", 0.8042540, 1, 1, 1), net("R1 | (C1 + (R2 | L1))", 0.8042537, 2, 1, 1),
           net("closer", 0.8042520, 2, 1, 1)]
    assert smallest_networks(tie[:2], {2: 0.80})[0].name == "C1 + (R | L1)"
    assert smallest_networks(tie, {2: 0.80})[0].name == "closer"


def test_a_bound_of_another_operating_point_is_refused(tmp_path, capsys):
    other = OperatingPoint.at(speed_m_s=10.0)
    path = tmp_path / "bound.json"
    path.write_text(json.dumps({"operating_point": other.to_dict(), "degrees": [{"n": 1, "J": 0.8}]}))
    for bad in (str(path), str(tmp_path / "missing.json")):
        code = main(["atlas", "--max-reactive", "1", "--bound", bad, "--out", str(tmp_path), "--scheduler", "sync",
                     "--no-progress"])
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1 and "bound" in err
    assert not (tmp_path / "atlas.jsonl").exists()               # refused before any network was solved


def test_cli_lists_the_two_resistor_set(capsys):
    from formulations.atlas.count import network_counts

    assert main(["atlas", "--list", "--max-reactive", "2", "--max-resistors", "2", "--max-elements", "3",
                 "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    counts = network_counts(3)
    assert listed["count"] == sum(v for (r, l, c), v in counts.items() if 1 <= r <= 2 and l + c <= 2)
    assert {d["n_R"] for d in listed["networks"]} == {1, 2}


def test_the_smallest_section_states_each_degree():
    from studies.report.atlas import smallest_section

    rows = [{"degree": 1, "bound_J": 0.819438, "attains": True, "name": "R + C1", "n_elements": 2, "J": 0.8194386,
             "gap": 6e-7},
            {"degree": 2, "bound_J": 0.804057, "attains": False, "name": "C1 + (R | L1)", "n_elements": 3,
             "J": 0.804258, "gap": 0.00025}]
    text = smallest_section({"wide": {"settings": {"max_resistors": 2, "max_reactive": 4}, "smallest": rows,
                                      "files": {"png": "atlas_wide/atlas_smallest.png"}}})
    assert "| 1 | 0.819438 | yes | R + C1 | 2 | 0.819439 | +0.0001% | - |" in text
    # beside each degree the synthesis section's circuit of the bound optimum at the same speed only
    circuits = {"runs": [{"speed_m_s": 10.0, "rows": [{"n": 2, "reproduces": True,
                                                       "best": {"n_elements": 5, "n_resistors": 1, "method": "x"}}]},
                         {"speed_m_s": 20.0, "rows": [{"n": 2, "reproduces": True,
                                                       "best": {"n_elements": 9, "n_resistors": 3,
                                                                "method": "Bott-Duffin"}}]}]}
    beside = smallest_section({"wide": {"settings": {}, "smallest": rows, "speed_m_s": 20.0}}, circuits)
    assert "| +0.0250% | 9 (3 R), Bott-Duffin |" in beside and "| +0.0001% | - |" in beside
    assert "C1 + (R \\| L1)" in text and "stays above it by 0.025% (n = 2)" in text
    assert "Degrees attained: 1;" in text and "atlas_smallest.png" in text
    assert smallest_section(None) == ""


def test_the_study_section_finds_the_smallest_network_from_the_atlas_and_bound_sections(tmp_path):
    from studies import study
    from studies.report import render

    wide = POINT.replace(box="wide")
    nets = [{"name": "R", "netlist": "a-b:R", "n_R": 1, "n_L": 0, "n_C": 0, "feasible": True, "J": 0.896,
             "values": {"R": 1e-3}},
            {"name": "R + C1", "netlist": "a-c:R c-b:C1", "n_R": 1, "n_L": 0, "n_C": 1, "feasible": True,
             "J": 0.81944, "values": {"R": 6e-4, "C1": 419.0}}]
    atlas = {"operating_point": wide.to_dict(), "networks": nets, "z0_star": {"J": 0.896},
             "settings": {"max_reactive": 1, "max_resistors": 1}}
    bound = {"operating_point": POINT.to_dict(),
             "degrees": [{"n": 0, "J": 0.896, "active": False}, {"n": 1, "J": 0.819438, "active": False}]}
    s = study.Study(tmp_path, "quick", POINT, False, {"atlas": {"wide": atlas}, "bound": {"runs": [bound]}})
    section = study.section_smallest(s)
    (row,) = section["wide"]["smallest"]
    assert row["degree"] == 1 and row["attains"] and row["name"] == "R + C1"
    assert (tmp_path / section["wide"]["files"]["png"]).stat().st_size > 0
    assert "| 1 | 0.819438 | yes | R + C1 | 2 |" in render({"smallest": section}, full=False)


def test_the_elements_figure_magnifies_the_band_of_the_bounds(tmp_path):
    import struct

    from studies.atlas.output import plot_elements

    nets = [{"name": "R + C1", "feasible": True, "J": 0.8194, "n_R": 1, "n_L": 0, "n_C": 1},
            {"name": "C1 + (R | L1)", "feasible": True, "J": 0.8043, "n_R": 1, "n_L": 1, "n_C": 1}]
    atlas = {"networks": nets, "z0_star": {"J": 0.896}, "operating_point": {"box": {"name": "wide"}}}

    def height(path):      # the PNG's IHDR: width and height, big-endian, after the 16 bytes of header
        return struct.unpack(">II", path.read_bytes()[16:24])[1]
    one = height(plot_elements(atlas, tmp_path / "one.png", {1: 0.8194}))
    two = height(plot_elements(atlas, tmp_path / "two.png", {1: 0.8194, 2: 0.8041, 3: 0.8014}))
    assert one == round(4.8 * 130) and two == round(8.2 * 130)
    # no network in the band of the bounds: nothing to magnify
    far = {**atlas, "networks": [dict(n, J=0.87) for n in nets]}
    assert height(plot_elements(far, tmp_path / "far.png", {1: 0.8194, 2: 0.8041, 3: 0.8014})) == round(4.8 * 130)
