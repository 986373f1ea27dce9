"""The study's budgets, checkpoints and reuse: each section says which budget produced it, a changed
budget is recomputed, and the motor study reads what the atlas and Table 2 sections solved."""
import json

import pytest

from formulations.operating_point import OperatingPoint
from formulations.problems.retuned import best_damper
from studies import study
from studies.atlas import engine, run_atlas
from studies.budget import Budget
from studies.cpu import cpu_seconds
from studies.motor import run as motor
from studies.motor.records import GridPoint
from studies.motor.reuse import study_reuse
from studies.report import render
from studies.report.common import budget_line, with_budget
from studies.store import RunStore, copy_records
from studies.records import RunRecord
from formulations.h2.lyapunov import RMS


def _sections(calls):
    def cheap(s):
        calls.append(dict(s.settings))
        return {"value": 2 * s.settings.get("n", 1)}

    return (("cheap", cheap), ("fixed", lambda s: {"value": 1}))


def test_every_checkpoint_keeps_its_budget_and_a_changed_budget_is_recomputed(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(study, "SECTIONS", _sections(calls))
    monkeypatch.setattr(study, "BUDGETS", {"cheap": Budget({"n": 1}, {"n": 5}, lambda b: f"n = {b['n']}", "hmdv cheap")})
    report = study.run_study(tmp_path, progress=False, scheduler="sync").read_text()
    saved = json.loads((tmp_path / "checkpoints" / "cheap.json").read_text())
    assert saved["value"] == 2 and saved["budget"]["name"] == "quick" and saved["budget"]["text"] == "n = 1"
    assert saved["budget"]["full_text"] == "n = 5" and saved["cpu_s"] >= 0
    fixed = json.loads((tmp_path / "checkpoints" / "fixed.json").read_text())
    assert fixed["budget"]["same_in_both"]          # a section with no budget of its own says so
    assert "| cheap | quick |" in report and "| fixed | quick |" in report
    study.run_study(tmp_path, progress=False, scheduler="sync")
    assert calls == [{"n": 1}]                      # resumed: same budget, same settings
    monkeypatch.setattr(study, "BUDGETS", {"cheap": Budget({"n": 3}, {"n": 5}, lambda b: f"n = {b['n']}")})
    study.run_study(tmp_path, progress=False, scheduler="sync")
    assert calls == [{"n": 1}, {"n": 3}]            # the quick settings changed: recomputed
    study.run_study(tmp_path, full=True, progress=False, scheduler="sync")
    assert calls[-1] == {"n": 5}
    assert json.loads((tmp_path / "checkpoints" / "cheap.json").read_text())["budget"]["name"] == "full"


def test_the_budget_line_sits_under_the_heading_and_names_the_full_command():
    rec = Budget({"starts": 2}, {"starts": 16}, lambda b: f"{b['starts']} starts", alone="hmdv atlas").record("quick")
    text = with_budget("# Atlas\n\nbody", {"budget": rec})
    head, blank, line, rest = text.split("\n", 3)
    assert head == "# Atlas" and blank == "" and rest == "\nbody"
    assert line == ("*Budget: quick (the default): 2 starts. Full budget (`hmdv study --full`; alone: `hmdv atlas`): "
                    "16 starts.*")
    full = budget_line({"budget": Budget({"a": 1}, {"a": 2}, lambda b: f"a = {b['a']}").record("full")})
    assert full == "*Budget: full (`hmdv study --full`): a = 2.*"
    assert with_budget("# X\nbody", {}) == "# X\nbody"          # an old checkpoint without a record
    assert "the same computation" in budget_line({"budget": Budget().record("quick")})


def test_every_section_of_the_report_gets_its_budget_line():
    atlas = {"budget": study.BUDGETS["atlas"].record("quick"), "paper": None}
    text = render({"atlas": atlas, "calibration": None}, full=False)
    heading = "# Topology atlas: every network of a few resistors and reactive elements"
    assert f"{heading}\n\n*Budget: quick (the default): every network of one resistor and at most 3" in text
    assert "| atlas | quick |" in text and "| calibration |" not in text
    names = {name for name, _ in study.SECTIONS}
    assert set(study.BUDGETS) <= names          # no budget for a section that does not exist


def test_cpu_seconds_count_a_finished_child_process():
    import subprocess
    import sys

    before = cpu_seconds()
    subprocess.run([sys.executable, "-c", "sum(i * i for i in range(3 * 10 ** 6))"], check=True)
    assert cpu_seconds() - before > 0.05


def test_copy_records_takes_only_what_keep_accepts_and_never_twice(tmp_path):
    point = OperatingPoint.at()
    recs = [RunRecord("Z7", None, "ipopt", seed, None, point, {"R": 1.0}, None, RMS(1.3, 0.015, 1140.0), None, None,
                      False, None, 3) for seed in range(3)]
    src = RunStore(tmp_path / "a.jsonl")
    for r in recs:
        src.add(r)
    target = RunStore(tmp_path / "b.jsonl")
    assert copy_records([tmp_path / "a.jsonl", tmp_path / "missing.jsonl"], target, lambda r: r.seed != 1) == 2
    assert copy_records([tmp_path / "a.jsonl"], target, lambda r: True) == 1
    assert sorted(r.seed for r in RunStore(tmp_path / "b.jsonl").all()) == [0, 1, 2]


def test_the_motor_study_reads_the_atlas_and_table2_sections_instead_of_solving(tmp_path, monkeypatch):
    point = OperatingPoint.at()
    # the study's atlas sections, here of the one network "R", in both boxes
    for box, d in (("paper", "atlas"), ("wide", "atlas_wide")):
        run_atlas(max_reactive=0, starts=0, point=point.replace(box=box), scheduler="sync", out_dir=tmp_path / d,
                  progress=False, write=False)
    z = best_damper(point)
    table2 = {"z0_star": z.to_dict(), "rows": [
        {"network": "Z7", "netlist": "a-b:R", "solver": "ipopt", "values": {"R": 1.0}, "J": 0.9, "feasible": True,
         "violation": 0.0}]}
    known, reuse = study_reuse({"table2": table2}, tmp_path, point)
    slug = GridPoint(point.motor_constant, *point.coil).slug
    assert set(known[slug]) == {"Z0*", "nine"} and set(reuse) == {"atlas-paper", "atlas-wide"}

    def no_solve(*args):
        raise AssertionError("solved a network the atlas section had solved")

    monkeypatch.setattr(motor, "MAX_REACTIVE", 0)
    monkeypatch.setattr(engine, "solve_network", no_solve)
    monkeypatch.setattr(motor, "grid", lambda name: (GridPoint(point.motor_constant),))
    res = motor.run_motor(starts=0, point=point, scheduler="sync", out_dir=tmp_path / "motor", progress=False,
                          with_bound=False, write=False, boxes=("paper",), known=known, reuse=reuse)
    (row,) = res["rows"]
    c = row["candidates"]
    assert c["nine"]["network"] == "Z7" and "Table 2 section" in c["nine"]["note"]
    assert c["Z0*"]["J"] == pytest.approx(z.J)
    # the wide box is outside this budget's boxes, but every network was in the atlas section: filled
    assert {"atlas-paper", "atlas-wide"} <= set(c) and "1 of 1 networks read" in c["atlas-wide"]["note"]
    # another motor is another operating point: nothing of the atlas section applies, so it is solved
    monkeypatch.setattr(motor, "grid", lambda name: (GridPoint(1000.0),))
    with pytest.raises(AssertionError, match="solved a network"):
        motor.run_motor(starts=0, point=point, scheduler="sync", out_dir=tmp_path / "motor", progress=False,
                        with_bound=False, write=False, boxes=("paper",), known=known, reuse=reuse)


def test_the_manual_page_lists_every_budget_as_the_code_has_it():
    from pathlib import Path

    page = (Path(__file__).parent.parent / "docs" / "study.rst").read_text()
    for name, budget in study.BUDGETS.items():
        assert f"   * - {name}\n     - {budget.text('quick')}\n     - {budget.text('full')}\n" in page, name
