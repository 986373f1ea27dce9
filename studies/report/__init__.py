"""Markdown of the study report from the sections' JSON results.

Every sentence that states a number or a verdict is computed from the results of the run
being reported; fixed text only describes methods or quotes the paper. :mod:`.sections`
renders the paper-facing sections, :mod:`.analyses` the Section-4 analyses, and
:mod:`.conclusions` the "what reproduces" summary.
"""
from __future__ import annotations

from .analyses import analyses_section
from .atlas import atlas_section, smallest_section
from .bound import bound_section
from .conclusions import conclusions
from .motor import motor_section
from .sections import bench_section, calibration, generic, misprints, passivity, table2_section


INTRO = """# hmdv-bridge study report

This report re-implements "Optimal design and dynamic performance analysis of HMDV suspension
based on bridge network" (Yang et al., Acta Mech. Sin. 41, 524208, 2025) in SI units and
shows every number of the paper beside what the model gives. RMS values are H2 norms from
Lyapunov equations; optima come from {solvers}. The paper's own element values are
also evaluated in the model.

Budget: {budget}. Regenerate with `make study` (or `hmdv study --out results{flag}`).
"""


def render(results: dict, full: bool) -> str:
    """The whole report: every section present in ``results``, then the conclusions and timings."""
    parts = [_intro(results, full), calibration(results.get("calibration")),
             misprints(results.get("networks")), table2_section(results.get("table2")), bench_section(results.get("bench")),
             passivity(results.get("passivity_paper")),
             generic("Pareto fronts of comfort against tyre load", results.get("pareto")),
             analyses_section(results.get("analyses")), atlas_section(results.get("atlas")),
             bound_section(results.get("bound")), smallest_section(results.get("smallest")),
             motor_section(results.get("motor")), conclusions(results),
             _timings(results)]
    return "\n\n".join(p for p in parts if p) + "\n"


def _intro(results, full: bool) -> str:
    b = results.get("bench")
    solvers = ", ".join(b["summary"]["solvers"]) if b else "the solvers of the benchmark section"
    return INTRO.format(budget="full" if full else "quick (default)", flag=" --full" if full else "",
                        solvers=solvers)


def _timings(results) -> str:
    rows = [f"| {k} | {v.get('wall_s', 0):.1f} |" for k, v in results.items() if isinstance(v, dict)]
    return "## Section timings of this run (s)\n\n| section | wall s |\n|---|---|\n" + "\n".join(rows)


__all__ = ["render"]
