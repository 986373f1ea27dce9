"""``hmdv study``: the main job, writing ``results/report.md``."""
from __future__ import annotations

from studies.options import emit


def register(sub):
    p = sub.add_parser("study", help="run every analysis and write the report (the main job)",
                       description="Calibration, networks, solver bench, Tables 2-3, positive-real checks, "
                                   "Pareto fronts and the paper's remaining analyses, written to OUT/report.md. "
                                   "Finished sections are checkpointed in OUT/checkpoints and reused.")
    p.add_argument("--out", default="results", metavar="DIR")
    budget = p.add_mutually_exclusive_group()
    budget.add_argument("--quick", dest="quick", action="store_true", default=True,
                        help="default budget: under 15 minutes on 2 cores")
    budget.add_argument("--full", dest="quick", action="store_false", help="full budget (more seeds, finer grids)")
    p.add_argument("--fresh", action="store_true", help="ignore checkpoints and recompute everything")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--json", action="store_true", help="print {report, sections}")
    p.set_defaults(func=run)


def run(args):
    from studies.study import SECTIONS, run_study

    report = run_study(args.out, args.quick, not args.no_progress, args.fresh)
    emit(args, {"report": str(report), "sections": list(SECTIONS)}, f"report written to {report}")
    return 0
