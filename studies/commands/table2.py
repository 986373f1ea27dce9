"""``hmdv table2``: the paper's Tables 2 and 3 beside ours."""
from __future__ import annotations

from studies.options import UsageError, emit
from studies.options import add_road_args


def register(sub):
    from studies.table2 import DEFAULT_SOLVERS

    p = sub.add_parser("table2", help="best optimum per network over all solvers, beside the paper's Tables 2-3",
                       description="Solve the Table 2 problem for Z1..Z9 with each solver (finished runs are reused "
                                   "from OUT/runs.jsonl) and write table2.md, table2.csv and table2.json.")
    p.add_argument("--out", default="results/table2", metavar="DIR")
    p.add_argument("--solvers", default=",".join(DEFAULT_SOLVERS), help="comma-separated")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-passivity", action="store_true", help="skip the positive-real verdict column")
    add_road_args(p, speed=False)
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--json", action="store_true", help="print the JSON list")
    p.set_defaults(func=run)


def run(args):
    from solvers import SOLVERS
    from studies.table2 import table2

    solvers = [s.strip() for s in args.solvers.split(",") if s.strip()]
    bad = [s for s in solvers if s not in SOLVERS]
    if bad or not solvers:
        raise UsageError(f"unknown solver(s) {', '.join(bad) or '(none given)'}; known: {', '.join(SOLVERS)}")
    passivity = None if args.no_passivity else _passivity()
    rows = table2(args.out, solvers, seed=args.seed, progress=not args.no_progress, passivity=passivity,
                  noise_intensity=args.noise_intensity, baseline_damping=args.baseline_damping)
    payload = [{k: r[k] for k in ("network", "values", "rms", "J", "solver")} for r in rows]
    from pathlib import Path

    emit(args, payload, (Path(args.out) / "table2.md").read_text() + f"\nwritten to {args.out}/")
    return 0


def _passivity():
    try:
        from formulations.passivity import verdict_for_values
    except ImportError:
        return None
    return verdict_for_values
