"""``hmdv pareto``: Pareto fronts of comfort (RMS BA) against tyre load (RMS DTL) under SWS <= SWS_pas."""
from __future__ import annotations

import hashlib
import math

from solvers.result import jsonable
from studies.options import emit
from studies.options import add_road_args


def register(sub):
    p = sub.add_parser(
        "pareto", help="comfort vs tyre-load Pareto fronts (RMS BA against RMS DTL, SWS <= SWS_pas)",
        description="Pareto front of RMS body acceleration (m/s^2) against RMS dynamic tyre load (N), both "
                    "minimised subject to SWS <= SWS_pas and the element bounds: epsilon-constraint (min DTL s.t. "
                    "BA <= eps) solved by IPOPT with exact derivatives, warm-started along the front and protected "
                    "by multi-start solves on Dask; the conventional front (sweeping c) exactly in 1-D. Writes "
                    "CSV, JSON, a summary and a PNG plot to --out.")
    group = p.add_mutually_exclusive_group(required=True)
    group.add_argument("--network", metavar="NAME", help="preset bridge network Z1..Z9")
    group.add_argument("--netlist", metavar="TEXT", help='netlist, e.g. "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"')
    group.add_argument("--passive", action="store_true", help="the conventional suspension alone (sweeping c)")
    group.add_argument("--all", action="store_true", help="all nine presets and the conventional front in one figure")
    p.add_argument("--points", default="30", metavar="N", help="eps values per front (default 30)")
    add_road_args(p)
    p.add_argument("--starts", default="2", metavar="K", help="multi-start IPOPT solves per point (default 2)")
    p.add_argument("--seed", default="0", metavar="S", help="seed of the Sobol starts and of NSGA-II (default 0)")
    p.add_argument("--peer", action="store_true",
                   help="also run pymoo NSGA-II (population = --points) on the same problem and compare hypervolumes")
    p.add_argument("--peer-evals", default=None, metavar="N",
                   help="NSGA-II evaluations (default: 10 x the evaluations the IPOPT front used)")
    p.add_argument("--scheduler", default=None, metavar="ADDR",
                   help="Dask scheduler tcp://HOST:PORT, or 'sync' for no Dask (default: a local 2-worker cluster)")
    p.add_argument("--out", default="results/pareto", metavar="DIR", help="output directory (default results/pareto)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars on stderr")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _int(text, name, low):
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise ValueError(f"--{name} must be an integer, got {text!r}") from None
    if value < low:
        raise ValueError(f"--{name} must be >= {low}, got {value}")
    return value


def _stem(args) -> str:
    if args.passive:
        return "pareto_Z0"
    if args.network:
        return f"pareto_{args.network}"
    return "pareto_netlist_" + hashlib.sha1(args.netlist.encode()).hexdigest()[:8]


def run(args):
    from studies import pareto as P

    points = _int(args.points, "points", 2)
    starts = _int(args.starts, "starts", 0)
    seed = _int(args.seed, "seed", 0)
    peer_evals = _int(args.peer_evals, "peer-evals", 1) if args.peer_evals is not None else None
    if args.peer and (args.passive or args.all):
        raise ValueError("--peer needs --network or --netlist")
    if args.network and args.network not in P.PRESETS:
        raise ValueError(f"unknown preset {args.network!r}; known: {', '.join(P.PRESETS)} (or use --netlist)")
    progress = not args.no_progress
    common = dict(points=points, speed=args.speed, noise_intensity=args.noise_intensity,
                  baseline_damping=args.baseline_damping, n_starts=starts, seed=seed, progress=progress,
                  scheduler=args.scheduler)
    if args.all:
        run_ = P.run_fronts(P.NETWORKS, **common)
        summary = P.all_fronts(args.out, run=run_, speed=args.speed, points=points)
        payload = {"network": "all",
                   "points": [_public(p) for f in run_["fronts"].values() for p in f["points"]],
                   "hypervolume": summary["hypervolume"], "reference_point": list(P.REFERENCE_POINT),
                   "fronts": {k: _front_summary(f) for k, f in run_["fronts"].items()},
                   "files": summary["files"], "wall_s": run_["wall_s"]}
        emit(args, jsonable(payload), summary["markdown"] + f"\n\nwritten: {', '.join(summary['files'].values())}")
        return 0

    network = None if args.passive else (args.network or args.netlist)
    run_ = P.run_fronts([] if network is None else [network], **common)
    label = "Z0" if network is None else network
    front = run_["fronts"][label]
    peer = None
    if args.peer:
        from formulations.problems.pareto import pareto_problem

        n_evals = peer_evals or 10 * max(1, front["evaluations"]["total"])
        from tqdm import tqdm
        import sys

        with tqdm(total=n_evals, desc="nsga2", unit="eval", file=sys.stderr, disable=not progress,
                  leave=False) as bar:
            g = P.nsga2_front(pareto_problem(network, args.speed, args.noise_intensity, args.baseline_damping),
                              n_evals, pop_size=points, seed=seed, progress=bar)
        run_["fronts"][f"{label} NSGA-II"] = g
        peer = {"method": "nsga2", "hypervolume": g["hypervolume"], "evaluations": g["evaluations"],
                "points": len(g["points"]), "wall_s": g["wall_s"], "pop_size": points,
                "ipopt_hypervolume": front["hypervolume"], "ipopt_evaluations": front["evaluations"],
                "evaluation_ratio": front["evaluations"]["total"] / max(1, g["evaluations"]["total"])}
    files = P.write_outputs(args.out, run_, _stem(args))
    payload = {"network": label, "netlist": front.get("netlist"),
               "points": [_public(p) for p in front["points"]],
               "hypervolume": front["hypervolume"], "reference_point": list(P.REFERENCE_POINT),
               "paper_point": _public(front["paper_point"]) if front.get("paper_point") else None,
               "dominance": front.get("dominance"), "evaluations": front["evaluations"], "wall_s": front["wall_s"],
               "conventional": _front_summary(run_["fronts"]["Z0"]), "infeasible": front.get("infeasible"),
               "peer": peer, "files": files}
    text = P.markdown({**run_, "fronts": {k: v for k, v in run_["fronts"].items() if "NSGA" not in k}})
    if peer:
        text += (f"\n\nNSGA-II peer: hypervolume {peer['hypervolume']:.5f} with {peer['evaluations']['total']} "
                 f"evaluations ({peer['wall_s']:.1f} s) against IPOPT {peer['ipopt_hypervolume']:.5f} with "
                 f"{peer['ipopt_evaluations']['total']} (f, gradient and Hessian calls; ratio "
                 f"{peer['evaluation_ratio']:.3f})")
    emit(args, jsonable(payload), text + f"\n\nwritten: {', '.join(files.values())}")
    return 0


def _public(p: dict) -> dict:
    """A point for --json: values (SI), rms, feasible first, then everything else but x."""
    out = {"values": p["values"], "rms": p["rms"], "feasible": p["feasible"]}
    out.update({k: v for k, v in p.items() if k not in out and k != "x"})
    for k, v in list(out.items()):
        if isinstance(v, float) and not math.isfinite(v):
            out[k] = None
    return out


def _front_summary(f: dict) -> dict:
    return {"method": f["method"], "points": len(f["points"]), "hypervolume": f["hypervolume"],
            "evaluations": f["evaluations"], "wall_s": f["wall_s"], "dominance": f.get("dominance"),
            "infeasible": f.get("infeasible")}
