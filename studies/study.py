"""The main job: every analysis of the paper, composed into ``results/report.md``.

Each section writes its numbers to ``OUT/checkpoints/<section>.json``; a rerun reads
them back instead of recomputing, so an interrupted study resumes where it stopped.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

from .report import render

#: (name, function name in this module); the report follows this order
SECTIONS = ("calibration", "networks", "bench", "table2", "passivity_paper", "pareto", "analyses")


def run_study(out_dir="results", quick=True, progress=True, fresh=False) -> Path:
    """Run (or resume) every section and write the report; returns the report path."""
    from tqdm import tqdm

    out = Path(out_dir)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    results, timings = {}, {}
    bar = tqdm(SECTIONS, desc="study", unit="section", disable=not progress)
    for name in bar:
        bar.set_postfix_str(name)
        path = out / "checkpoints" / f"{name}.json"
        if path.exists() and not fresh:
            results[name] = json.loads(path.read_text())
            continue
        t0 = time.perf_counter()
        results[name] = globals()[f"section_{name}"](out, quick, progress, results)
        results[name]["wall_s"] = time.perf_counter() - t0
        path.write_text(json.dumps(results[name], indent=2, default=str))
    report = out / "report.md"
    report.write_text(render(results, quick))
    return report


def section_calibration(out, quick, progress, results) -> dict:
    from formulations.paper.calibration import calibrate

    cal = calibrate()
    return {**cal.as_dict(), "cost": cal.cost}


def section_networks(out, quick, progress, results) -> dict:
    from formulations.paper.presets import PRESETS, degrees, derived_coefficients, expression_text, printed_disagreements

    rows = []
    for name, text in PRESETS.items():
        coeffs = derived_coefficients(name)
        rows.append({"name": name, "netlist": text, "degrees": degrees(coeffs),
                     "coefficients": {k: expression_text(v) for k, v in coeffs.items()},
                     "printed_disagreements": printed_disagreements(name)})
    return {"networks": rows}


def section_bench(out, quick, progress, results) -> dict:
    from formulations.paper.presets import PRESETS

    from . import bench

    d = out / "bench"
    d.mkdir(parents=True, exist_ok=True)
    seeds = 1 if quick else 3
    records = bench.run_all(list(PRESETS), bench.DEFAULT_SOLVERS, seeds, d, progress=progress)
    summ = bench.summary(records)
    figs = bench.profiles(records, d)
    (d / "summary.md").write_text(bench.markdown(summ))
    return {"summary": summ, "figures": {k: str(Path(v).relative_to(out)) for k, v in figs.items()},
            "seeds": seeds, "runs": len(records)}


def section_table2(out, quick, progress, results) -> dict:
    from . import table2 as t2

    records = _bench_records(out)
    try:
        from formulations.passivity import verdict_for_values
    except ImportError:
        verdict_for_values = None
    rows = t2.table2(out / "table2", records=records, passivity=verdict_for_values, progress=progress)
    extra = {}
    try:
        from formulations.problems.retuned import best_damper

        extra["z0_star"] = best_damper()
    except ImportError:
        pass
    return {"rows": rows, "markdown": (out / "table2" / "table2.md").read_text(), **extra}


def _bench_records(out) -> list:
    from .store import RunStore

    return RunStore(out / "bench" / "runs.jsonl").all()


def section_passivity_paper(out, quick, progress, results) -> dict:
    try:
        from formulations.passivity import paper_report
    except ImportError:
        return {"skipped": "formulations.passivity.paper_report not available"}
    return paper_report()


def section_pareto(out, quick, progress, results) -> dict:
    try:
        from .pareto import all_fronts
    except ImportError:
        return {"skipped": "studies.pareto not available"}
    return all_fronts(out / "pareto", points=12 if quick else 30, progress=progress)


def section_analyses(out, quick, progress, results) -> dict:
    from formulations.paper import data as paper

    from . import analyses as an

    budget = an.BUDGETS["quick" if quick else "full"]
    rows = results["table2"]["rows"]
    # infeasible networks keep their least-violating design so that Figs. 7-8 can still show them
    designs = {r["network"]: r["values"] for r in rows if r.get("values") and r["network"].startswith("Z")
               and r["network"] != "Z0*"}
    feasible = {r["network"]: r["values"] for r in rows if r.get("feasible") and r["network"] != "Z0*"}
    d = out / "analyses"
    parts = {
        "speed_sweep": lambda: an.speed_sweep(feasible, networks=tuple(feasible), out_dir=d / "speed_sweep",
                                             progress=progress, **budget["speed_sweep"]),
        "frequency_responses": lambda: an.frequency_responses(
            optimised=designs, out_dir=d / "frequency", labels=tuple(k for k in ("Z0", "Z0*", "Z1", "Z3", "Z7")
                                                                    if k in designs or k.startswith("Z0")),
            **budget["frequency_responses"]),
        "equivalent_damping_ratio": lambda: an.equivalent_damping_ratio(
            designs, networks=tuple(k for k in ("Z1", "Z3", "Z7") if k in designs), out_dir=d / "damping_ratio",
            **budget["equivalent_damping_ratio"]),
        "sensitivity_maps": lambda: an.sensitivity_maps(designs["Z7"], out_dir=d / "sensitivity", progress=progress,
                                                       **budget["sensitivity_maps"]),
        "sensitivity_maps_paper_box": lambda: an.sensitivity_maps(
            paper.TABLE2_SI["Z7"], out_dir=d / "sensitivity_paper",
            progress=progress, **budget["sensitivity_maps"]),
        "time_domain": lambda: an.time_domain(optimised=designs, out_dir=d / "time_domain", progress=progress,
                                             **budget["time_domain"]),
        "motor_constant_study": lambda: an.motor_constant_study(out_dir=d / "motor_constant", progress=progress,
                                                               **budget["motor_constant_study"]),
    }
    results_ = {name: _relative(fn(), out) for name, fn in parts.items()}
    shown_infeasible = sorted(set(designs) - set(feasible))
    if shown_infeasible:
        note = (f"{', '.join(shown_infeasible)} have no feasible design (see Table 2); they are shown at their "
                "least-violating designs, which are all but undamped.")
        for key in ("frequency_responses", "equivalent_damping_ratio"):
            results_[key].setdefault("findings", []).insert(0, note)
    return results_


def _relative(obj, root: Path):
    """Paths inside ``root`` written relative to it, so the report's links work from any clone."""
    if isinstance(obj, dict):
        return {k: _relative(v, root) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_relative(v, root) for v in obj]
    if isinstance(obj, str) and obj.startswith(str(root)):
        return str(Path(obj).relative_to(root))
    return obj
