"""``hmdv optimize``: one solver on the Table 2 problem of one network."""
from __future__ import annotations

import json

from studies.options import UsageError, emit
from studies.options import add_road_args

OPTIMIZE_KEYS = ("network", "solver", "seed", "values", "rms", "baseline_rms", "J", "feasible",
                 "n_evals", "wall_s", "status")


def register(sub):
    from solvers import SOLVERS

    p = sub.add_parser("optimize", help="minimise DTL/DTL_pas for one network (the paper's Eq. 15-17)",
                       description="Solve min DTL/DTL_pas s.t. BA, SWS, DTL no worse than Z0, over the element "
                                   "box [1e-9, 0.8] H, [1e-9, 0.8] F, [1e-9, 1000] ohm (log10 space).")
    p.add_argument("--network", required=True, metavar="NAME", help="preset Z1..Z9 or a netlist text")
    p.add_argument("--solver", default="ipopt", choices=list(SOLVERS), help="default ipopt")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--budget", type=int, default=None, metavar="N",
                   help="evaluation budget (ipopt/multistart: iteration limit per solve)")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="Dask scheduler for multistart (default: a LocalCluster)")
    p.add_argument("--out", metavar="FILE", help="also write the full record (with provenance) as JSON")
    add_road_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    from studies.runs import run as run_once

    if args.budget is not None and args.budget <= 0:
        raise UsageError("--budget must be a positive integer")
    options = {"scheduler": args.scheduler} if args.scheduler else {}
    if args.scheduler and args.solver != "multistart":
        raise UsageError("--scheduler applies to --solver multistart only")
    rec = run_once(args.network, args.solver, args.seed, args.budget, args.speed, args.noise_intensity,
                   args.baseline_damping, **options)
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(rec, fh, indent=2)
    emit(args, {k: rec[k] for k in OPTIMIZE_KEYS}, text(rec))
    return 0


def text(rec) -> str:
    vals = ", ".join(f"{k}={v:.4g}" for k, v in (rec["values"] or {}).items())
    lines = [f"{rec['network']} by {rec['solver']} (seed {rec['seed']}): {rec['status']}, "
             f"{rec['n_evals']} evaluations, {rec['wall_s']:.2f} s",
             f"  values (SI): {vals}"]
    if rec["rms"] is None:
        lines.append("  not stable at the returned point")
    else:
        base = rec["baseline_rms"]
        for k, unit in (("BA", "m/s^2"), ("SWS", "m"), ("DTL", "N")):
            lines.append(f"  {k:3s} {rec['rms'][k]:.5g} {unit}  ({100 * (rec['rms'][k] / base[k] - 1):+.2f}% vs Z0)")
        lines.append(f"  J = {rec['J']:.6f}  {'feasible' if rec['feasible'] else 'INFEASIBLE'}")
    return "\n".join(lines)
