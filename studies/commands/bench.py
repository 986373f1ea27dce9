"""``hmdv bench``: every solver on every network, checkpointed, with profiles."""
from __future__ import annotations

import json
import time
from pathlib import Path

from studies.options import UsageError, emit
from studies.options import add_road_args


def register(sub):
    from studies.bench import DEFAULT_SOLVERS

    p = sub.add_parser("bench", help="benchmark the solvers on the Table 2 problem",
                       description="Run every (network, solver, seed), checkpointing each finished run to "
                                   "OUT/runs.jsonl so an interrupted bench resumes; write a Markdown summary "
                                   "and data/performance profiles.")
    p.add_argument("--networks", default="Z1,Z2,Z3,Z4,Z5,Z6,Z7,Z8,Z9", help="comma-separated (default all nine)")
    p.add_argument("--solvers", default=",".join(DEFAULT_SOLVERS), help="comma-separated")
    p.add_argument("--seeds", type=int, default=2, metavar="N", help="seeds per (network, solver), default 2")
    p.add_argument("--out", default="results/bench", metavar="DIR")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="Dask scheduler for multistart")
    add_road_args(p)
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--json", action="store_true", help="print the summary object")
    p.set_defaults(func=run)


def _names(text, known, what):
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise UsageError(f"no {what} given")
    bad = [n for n in names if n not in known]
    if bad:
        raise UsageError(f"unknown {what} {', '.join(bad)}; known: {', '.join(known)}")
    return names


def run(args):
    from formulations.paper.presets import PRESETS
    from solvers import SOLVERS
    from studies import bench

    networks = _names(args.networks, list(PRESETS), "network(s)")
    solvers = _names(args.solvers, list(SOLVERS), "solver(s)")
    if args.seeds < 1:
        raise UsageError("--seeds must be at least 1")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    records = bench.run_all(networks, solvers, args.seeds, out, args.scheduler, speed_m_s=args.speed,
                            progress=not args.no_progress, noise_intensity=args.noise_intensity,
                            baseline_damping=args.baseline_damping)
    summ = bench.summary(records)
    figs = bench.profiles(records, out)
    (out / "summary.json").write_text(json.dumps({**summ, "figures": figs}, indent=2))
    (out / "summary.md").write_text(bench.markdown(summ, time.perf_counter() - t0))
    emit(args, summ, bench.markdown(summ, time.perf_counter() - t0) + f"\nwritten to {out}/")
    return 0
