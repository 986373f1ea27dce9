"""The main job: every analysis of the paper, composed into ``results/report.md``.

Each section writes its numbers to ``OUT/checkpoints/<section>.json``; a rerun reads
them back instead of recomputing (when they were computed at the same operating point and
budget), so an interrupted study resumes where it stopped. A section's result is always the
JSON its checkpoint holds, so a fresh run and a resumed one render the same report.
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from formulations.operating_point import OperatingPoint
from formulations.paper import data as paper
from formulations.paper.calibration import calibrate
from formulations.paper.presets import PRESETS, degrees, derived_coefficients, expression_text, printed_disagreements
from formulations.passivity import paper_report
from formulations.problems.retuned import best_damper
from formulations.problems.table2 import table2_problem

from . import analyses as an
from . import bench
from . import table2 as t2
from .atlas import run_atlas
from .atlas.output import plot_elements
from .atlas.smallest import bound_by_degree, smallest_networks
from .bound import run_bound
from .motor import run_motor
from .options import dumps, jsonable
from .pareto import all_fronts
from .report import render
from .store import RunStore

#: the two budgets: bench seeds, front points and the atlas (largest number of reactive elements, starts)
BENCH_SEEDS = {"quick": 1, "full": 3}
PARETO_POINTS = {"quick": 12, "full": 30}
ATLAS = {"quick": {"max_reactive": 3, "starts": 16}, "full": {"max_reactive": 4, "max_resistors": 2, "starts": 16}}
#: the bound: largest degree, random starts per degree and branch, speeds (None: the study's own)
BOUND = {"quick": {"max_degree": 3, "starts": 8, "speeds": None},
         "full": {"max_degree": 6, "starts": 16, "speeds": (10.0, 20.0, 30.0)}}
#: the element boxes the atlas is run in: the paper's, and a wide one to tell its artefacts apart
ATLAS_BOXES = ("paper", "wide")


@dataclass(frozen=True)
class Study:
    """What every section sees: the output folder, the budget, the operating point and earlier results."""

    out: Path
    budget: str                 # "quick" or "full"
    point: OperatingPoint
    progress: bool
    results: dict


def section_calibration(s: Study) -> dict:
    cal = calibrate()
    return {**cal.as_dict(), "cost": cal.cost}


def section_networks(s: Study) -> dict:
    rows = []
    for name, text in PRESETS.items():
        coeffs = derived_coefficients(name)
        rows.append({"name": name, "netlist": text, "degrees": degrees(coeffs),
                     "coefficients": {k: expression_text(v) for k, v in coeffs.items()},
                     "printed_disagreements": printed_disagreements(name)})
    return {"networks": rows, "paper_values": _paper_values(s.point), "road": _road_constants(s.point)}


def _paper_values(point: OperatingPoint) -> dict:
    """The paper's Table 2 values in our SI model: their resistors as dampers, their RMS against Table 3."""
    k = point.motor_constant
    resistors = [v["R"] for v in paper.TABLE2_SI.values()]
    rms = {}
    for name, values in paper.TABLE2_SI.items():
        problem = table2_problem(name, point)
        r = problem.rms([math.log10(values[n]) for n in problem.names])
        rms[name] = None if r is None else {key: float(r[key]) for key in ("BA", "SWS", "DTL")}
    return {"motor_constant": k, "R_ohm": [min(resistors), max(resistors)],
            "R_as_damper_Ns_per_m": [k / max(resistors), k / min(resistors)], "rms": rms,
            "table3": {n: paper.TABLE3[n] for n in paper.TABLE2_SI}, "table3_Z0": paper.TABLE3["Z0"]}


def _road_constants(point: OperatingPoint) -> dict:
    road = point.road
    return {"lower_wavenumber_per_m": road.lower_wavenumber_per_m,
            "reference_wavenumber_per_m": road.reference_wavenumber_per_m,
            "two_pi_n00": 2 * math.pi * road.lower_wavenumber_per_m}


def section_bench(s: Study) -> dict:
    d = s.out / "bench"
    d.mkdir(parents=True, exist_ok=True)
    seeds = BENCH_SEEDS[s.budget]
    records = bench.run_all(list(PRESETS), bench.DEFAULT_SOLVERS, seeds, d, progress=s.progress, point=s.point)
    summ = bench.summary(records)
    figs = bench.profiles(records, d)
    (d / "summary.md").write_text(bench.markdown(summ))
    return {"summary": summ, "figures": {k: str(Path(v).relative_to(s.out)) for k, v in figs.items()},
            "seeds": seeds, "runs": len(records)}


def section_table2(s: Study) -> dict:
    records = RunStore(s.out / "bench" / "runs.jsonl").all()
    rows = t2.table2(s.out / "table2", records=records, progress=s.progress, point=s.point)
    return {"rows": rows, "markdown": (s.out / "table2" / "table2.md").read_text(), "z0_star": best_damper(s.point)}


def section_passivity_paper(s: Study) -> dict:
    return paper_report()


def section_pareto(s: Study) -> dict:
    return all_fronts(s.out / "pareto", points=PARETO_POINTS[s.budget], point=s.point, progress=s.progress)


def section_analyses(s: Study) -> dict:
    budget = an.BUDGETS[s.budget]
    point, progress = s.point, s.progress
    rows = s.results["table2"]["rows"]
    # infeasible networks keep their least-violating design so that Figs. 7-8 can still show them
    designs = {r["network"]: r["values"] for r in rows if r.get("values") and r["network"].startswith("Z")
               and r["network"] != "Z0*"}
    feasible = {r["network"]: r["values"] for r in rows if r.get("feasible") and r["network"] != "Z0*"}
    d = s.out / "analyses"
    parts = (
        ("speed_sweep", lambda: an.speed_sweep(
            feasible, networks=tuple(feasible), out_dir=d / "speed_sweep", reference_speed=point.speed_m_s,
            point=point, progress=progress, **budget["speed_sweep"])),
        ("frequency_responses", lambda: an.frequency_responses(
            optimised=designs, out_dir=d / "frequency", point=point,
            labels=tuple(k for k in ("Z0", "Z0*", "Z1", "Z3", "Z7") if k in designs or k.startswith("Z0")),
            **budget["frequency_responses"])),
        ("equivalent_damping_ratio", lambda: an.equivalent_damping_ratio(
            designs, networks=tuple(k for k in ("Z1", "Z3", "Z7") if k in designs), out_dir=d / "damping_ratio",
            point=point, **budget["equivalent_damping_ratio"])),
        ("sensitivity_maps", lambda: an.sensitivity_maps(
            designs["Z7"], out_dir=d / "sensitivity", point=point, progress=progress, **budget["sensitivity_maps"])),
        ("sensitivity_maps_paper_box", lambda: an.sensitivity_maps(
            paper.TABLE2_SI["Z7"], out_dir=d / "sensitivity_paper", point=point, progress=progress,
            **budget["sensitivity_maps"])),
        ("time_domain", lambda: an.time_domain(
            optimised=designs, out_dir=d / "time_domain", point=point, progress=progress, **budget["time_domain"])),
        ("motor_constant_study", lambda: an.motor_constant_study(
            out_dir=d / "motor_constant", point=point, progress=progress, **budget["motor_constant_study"])),
    )
    out = {name: _relative(json.loads(dumps(fn())), s.out) for name, fn in parts}
    shown_infeasible = sorted(set(designs) - set(feasible))
    if shown_infeasible:
        note = (f"{', '.join(shown_infeasible)} have no feasible design (see Table 2); they are shown at their "
                "least-violating designs.")
        for key in ("frequency_responses", "equivalent_damping_ratio"):
            out[key].setdefault("findings", []).insert(0, note)
    return out


def section_atlas(s: Study) -> dict:
    out = {}
    for box in ATLAS_BOXES:
        d = s.out / ("atlas" if box == "paper" else f"atlas_{box}")
        result = run_atlas(point=s.point.replace(box=box), out_dir=d, progress=s.progress, **ATLAS[s.budget])
        out[box] = {**jsonable(result), "files": {"png": str(d / "atlas.png"), "md": str(d / "atlas.md")}}
    return _relative(out, s.out)


def section_bound(s: Study) -> dict:
    cfg = BOUND[s.budget]
    atlas = [a for a in (s.results.get("atlas") or {}).values() if isinstance(a, dict) and "networks" in a]
    runs = []
    for v in cfg["speeds"] or (s.point.speed_m_s,):
        d = s.out / "bound" / f"{v:g}ms"
        r = run_bound(max_degree=cfg["max_degree"], starts=cfg["starts"], point=s.point.replace(speed_m_s=v),
                      out_dir=d, progress=s.progress, atlas=atlas)
        runs.append({**jsonable(r), "files": {"png": [str(d / "bound.png"), str(d / "bound_response.png")],
                                              "md": str(d / "bound.md")}})
    return _relative({"runs": runs}, s.out)


def section_smallest(s: Study) -> dict:
    """The smallest atlas network of each bound degree, per box, from the atlas and bound sections."""
    runs = (s.results.get("bound") or {}).get("runs") or []
    bound = next((r for r in runs if r["operating_point"]["speed_m_s"] == s.point.speed_m_s), None)
    out = {}
    for box, atlas in (s.results.get("atlas") or {}).items():
        if bound is None or not isinstance(atlas, dict) or "networks" not in atlas:
            continue
        J = bound_by_degree(bound, OperatingPoint.from_dict(atlas["operating_point"]))
        png = plot_elements(atlas, s.out / ("atlas" if box == "paper" else f"atlas_{box}") / "atlas_smallest.png", J)
        out[box] = {"bound_by_degree": J, "settings": atlas["settings"], "files": {"png": str(png)},
                    "smallest": [x.to_dict() for x in smallest_networks(atlas["networks"], J)]}
    return _relative(out, s.out)


def section_motor(s: Study) -> dict:
    """The motor study (:mod:`studies.motor`): the quick budget runs its small grid with few starts."""
    d = s.out / "motor"
    return _relative(run_motor(quick=s.budget == "quick", point=s.point, out_dir=d, progress=s.progress), s.out)


#: the sections in the order they run and the report follows
SECTIONS = (
    ("calibration", section_calibration),
    ("networks", section_networks),
    ("bench", section_bench),
    ("table2", section_table2),
    ("passivity_paper", section_passivity_paper),
    ("pareto", section_pareto),
    ("analyses", section_analyses),
    ("atlas", section_atlas),
    ("bound", section_bound),
    ("smallest", section_smallest),
    ("motor", section_motor),
)
SECTION_NAMES = tuple(name for name, _ in SECTIONS)


def run_study(out_dir="results", full: bool = False, point: OperatingPoint | None = None, progress: bool = True,
              fresh: bool = False) -> Path:
    """Run (or resume) every section and write the report; returns the report path.

    ``full`` selects the full budget (more bench seeds, finer fronts and grids); ``point`` is the
    operating point of every section (default :meth:`OperatingPoint.at`).
    """
    point = OperatingPoint.at() if point is None else point
    budget = "full" if full else "quick"
    out = Path(out_dir)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    results: dict = {}
    stamp = {"budget": budget, "operating_point": point.to_dict()}
    bar = tqdm(SECTIONS, desc="study", unit="section", disable=not progress)
    for name, section in bar:
        bar.set_postfix_str(name)
        path = out / "checkpoints" / f"{name}.json"
        if path.exists() and not fresh:
            saved = json.loads(path.read_text())
            if saved.get("study") == stamp:
                results[name] = saved
                continue
        t0 = time.perf_counter()
        payload = section(Study(out, budget, point, progress, results))
        # the checkpoint's JSON is the result: the report never sees objects a resumed run would not
        results[name] = json.loads(dumps({**jsonable(payload), "wall_s": time.perf_counter() - t0, "study": stamp}))
        path.write_text(json.dumps(results[name], indent=2))
    report = out / "report.md"
    report.write_text(render(results, full))
    return report


def _relative(obj, root: Path):
    """Paths inside ``root`` written relative to it, so the report's links work from any clone."""
    if isinstance(obj, dict):
        return {k: _relative(v, root) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_relative(v, root) for v in obj]
    if isinstance(obj, str) and obj.startswith(str(root)):
        return str(Path(obj).relative_to(root))
    return obj
