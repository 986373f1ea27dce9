"""The shipped Atlas II run (docs/data/atlas2): readable, resumable by this version, and consistent with the
passive bound computed apart from it (docs/data/atlas2/bound.json)."""
from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import pytest

from formulations.atlas import enumerate_networks
from formulations.operating_point import OperatingPoint
from studies.atlas import run_atlas
from studies.atlas.exact_check import ExactStore, apply
from studies.atlas.smallest import bound_by_degree
from studies.atlas.solve import DEFAULT_SEED, DEFAULT_STARTS, EXPLORER, EXPLORE_ROUTE, MAX_ITER
from studies.atlas.store import AtlasStore

SHIPPED = Path(__file__).resolve().parents[1] / "docs" / "data" / "atlas2"
BOXES = ("wide", "paper")
SET = {n.name: n for n in enumerate_networks(5, 3, 6)}


@pytest.fixture(scope="module", params=BOXES)
def shipped(request):
    box = request.param
    results = AtlasStore(SHIPPED / box / "atlas.jsonl.xz").all()
    exact = ExactStore(SHIPPED / box / "atlas_exact.jsonl.xz")
    return box, results, exact


def test_every_record_is_of_the_set_at_the_default_point_and_budget(shipped):
    box, results, _ = shipped
    point = OperatingPoint.at(box=box)
    assert len(results) == len({r.name for r in results})
    for r in results:
        assert r.name in SET and r.netlist == SET[r.name].netlist, r.name
        assert r.key() == (r.name, point.key(), DEFAULT_STARTS, DEFAULT_SEED, MAX_ITER, EXPLORE_ROUTE, EXPLORER)


def test_the_whole_set_is_solved_and_checked_exactly(shipped):
    box, results, exact = shipped
    have = {r.name for r in results}
    missing = [n for n in SET if n not in have]
    assert not missing, f"{len(missing)} networks missing in the {box} box, e.g. {missing[:3]}"
    unchecked = [r.name for r in results if r.key() not in exact]
    assert not unchecked, unchecked[:3]
    by_size = Counter(r.network.n_elements for r in results)
    assert by_size == {1: 1, 2: 6, 3: 36, 4: 222, 5: 1478, 6: 10576}


def test_no_network_beats_the_bound_of_its_degree(shipped):
    """The bound of degree n (a separate search over positive-real functions) bounds every passive network
    of n reactive elements: an atlas optimum below it would be a wrong number in one of the two."""
    box, results, exact = shipped
    point = OperatingPoint.at(box=box)
    bound = bound_by_degree(json.loads((SHIPPED / "bound.json").read_text()), point)
    checked = [apply(r, exact.get(r.key())) for r in results if r.key() in exact]
    below = [(r.name, r.J, bound[r.network.n_L + r.network.n_C]) for r in checked
             if r.feasible and r.J < bound[r.network.n_L + r.network.n_C] * (1 - 1e-6)]
    assert not below, below[:3]
    if box == "wide":     # R + C1 attains the degree-1 bound (a series inerter-damper)
        rc = next(r for r in checked if r.name == "R + C1")
        assert rc.J == pytest.approx(bound[1], rel=1e-6)


def test_a_run_resumes_from_the_archive_without_solving(shipped, tmp_path):
    box, _, _ = shipped
    res = run_atlas(max_reactive=2, max_resistors=2, point=OperatingPoint.at(box=box), scheduler="sync",
                    out_dir=tmp_path, progress=False, write=False, resume_from=SHIPPED / box)
    assert res.n_solved == 0 and res.n_resumed == len(enumerate_networks(2, 2))
