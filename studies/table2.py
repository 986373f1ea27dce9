"""Tables 2 and 3 of the paper beside ours: the best optimum per network over all solvers."""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from formulations.paper import data as paper
from formulations.paper.presets import PRESETS
from formulations.model.quartercar import OUTPUTS
from formulations.problems.table2 import LOWER_SI, UPPER_SI

from .problems import table2_problem
from .runs import record
from .store import RunStore

DEFAULT_SOLVERS = ("ipopt", "multistart", "pattern")
#: paper units for display: C in mF, L in mH, R in ohm
DISPLAY = {"C": (1e3, "mF"), "L": (1e3, "mH"), "R": (1.0, "ohm")}
#: an element within this many decades of a bound is flagged as sitting on it
BOUND_DECADES = 1e-3


def best_per_network(records, networks=tuple(PRESETS)) -> dict:
    """Best feasible run per network; where none is feasible, the least-violating one."""
    best = {}
    for n in networks:
        runs = [r for r in records if r["network"] == n]
        feasible = [r for r in runs if r["feasible"] and r["J"] is not None]
        if feasible:
            best[n] = min(feasible, key=lambda r: r["J"])
        elif runs:
            best[n] = min(runs, key=lambda r: math.inf if r["violation"] is None else r["violation"])
            if best[n]["violation"] is None:
                best[n] = {**best[n], "values": None, "rms": None}
    return best


def bound_flags(values: dict) -> dict:
    """{name: "lower" | "upper"} for the elements that sit on a bound of the box."""
    flags = {}
    for k, v in values.items():
        if abs(math.log10(v) - math.log10(LOWER_SI)) < BOUND_DECADES:
            flags[k] = "lower"
        elif abs(math.log10(v) - math.log10(UPPER_SI[k[0]])) < BOUND_DECADES:
            flags[k] = "upper"
    return flags


def paper_values_in_model(network: str, speed_m_s=20.0, noise_intensity=None, baseline_damping=None) -> dict:
    """The paper's own Table 2 element values evaluated in our SI model."""
    problem = table2_problem(network, speed_m_s, noise_intensity, baseline_damping)
    values = paper.TABLE2_SI[network]
    x = [math.log10(values[k]) for k in problem.table2.names]
    ev = problem.evaluate(x)
    rms = problem.table2.rms(x)
    return {"network": network, "values": values, "stable": rms is not None, "rms": rms,
            "J": ev.f if ev.ok else None, "feasible": ev.feasible}


def table2(out_dir, solvers=DEFAULT_SOLVERS, networks=tuple(PRESETS), seed=0, records=None, progress=True,
           passivity=None, noise_intensity=None, baseline_damping=None) -> list[dict]:
    """Solve each network with each solver (reusing ``out_dir/runs.jsonl``) and write the tables."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    setting = {"noise_intensity": noise_intensity, "baseline_damping": baseline_damping}
    if records is None:
        records = _solve_missing(out, solvers, networks, seed, progress, setting)
    best = best_per_network(records, networks)
    rows = [_row(n, best.get(n), passivity, setting) for n in networks]
    star = retuned_row(setting)
    (out / "table2.json").write_text(json.dumps(
        [{k: r[k] for k in ("network", "values", "rms", "J", "solver", "feasible", "violation")}
         for r in [star, *rows]], indent=2))
    _write_csv(out / "table2.csv", rows)
    (out / "table2.md").write_text(markdown(rows, star))
    return [star, *rows]


def retuned_row(setting=None) -> dict:
    """Z0*: the conventional damper with c chosen by the same problem."""
    from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
    from formulations.problems.retuned import best_damper
    from formulations.defaults import DEFAULT_NOISE_INTENSITY
from formulations.model.road import Road

    setting = setting or {}
    road = Road(noise_intensity=setting.get("noise_intensity") or DEFAULT_NOISE_INTENSITY)
    z = best_damper(road, baseline_damping=setting.get("baseline_damping") or DEFAULT_BASELINE_DAMPING_NS_PER_M)
    return {"network": "Z0*", "values": {"c": z["damping_Ns_per_m"]}, "rms": z["rms"], "J": z["J"],
            "solver": "log grid + bounded Brent (1-D)", "feasible": z["feasible"], "violation": 0.0,
            "baseline_rms": z["baseline_rms"]}


def _solve_missing(out, solvers, networks, seed, progress, setting) -> list[dict]:
    from tqdm import tqdm

    from solvers import get_solver

    store = RunStore(out / "runs.jsonl")
    wanted = []
    for n, s in tqdm([(n, s) for n in networks for s in solvers], desc="table2", unit="run",
                     disable=not progress, leave=False):
        problem = table2_problem(n, **setting)
        t = problem.table2
        key = (n, s, seed, None, t.road.speed_m_s, t.road.noise_intensity, t.baseline_damping_Ns_per_m)
        wanted.append(key)
        if key in store:
            continue
        options = {"n_starts": 8} if s == "multistart" else {}
        rec = record(problem, get_solver(s)(problem, seed=seed, **options))
        rec["budget"] = None
        store.add(rec)
    return [store.get(k) for k in wanted]


def _row(network, rec, passivity, setting=None) -> dict:
    paper_eval = paper_values_in_model(network, **(setting or {}))
    row = {"network": network, "netlist": PRESETS[network], "paper_values": paper.TABLE2_SI[network],
           "paper_rms": paper.TABLE3[network], "paper_values_in_model": paper_eval,
           "baseline_rms": None, "values": None, "rms": None, "J": None, "solver": None,
           "feasible": False, "violation": None, "bounds": {}, "passivity": None}
    if rec is None:
        return row
    row.update(values=rec["values"], rms=rec["rms"], J=rec["J"], solver=rec["solver"], feasible=rec["feasible"],
               violation=rec["violation"], baseline_rms=rec["baseline_rms"],
               bounds=bound_flags(rec["values"]) if rec["values"] else {})
    if passivity is not None and rec["values"]:
        row["passivity"] = passivity(PRESETS[network], rec["values"])
    return row


def _display(name, value_si) -> str:
    factor, _ = DISPLAY[name[0]]
    return f"{value_si * factor:.4g}"


def _pct(x, base) -> str:
    return f"{100 * (x / base - 1):+.2f}%"


def markdown(rows, star=None) -> str:
    base = next((r["baseline_rms"] for r in rows if r["baseline_rms"]), None)
    elems = paper.ELEMENTS
    unit = lambda k: DISPLAY[k[0]][1]
    lines = ["## Table 2: optimal element values (paper units; ↓/↑ = on the lower/upper bound of the box)", "",
             "| network | solver | " + " | ".join(f"{k} ({unit(k)})" for k in elems) + " | J | feasible | "
             "paper " + " / ".join(elems) + " |", "|" + "---|" * (len(elems) + 5)]
    for r in rows:
        if r["values"] is None:
            lines.append(f"| {r['network']} | - |" + " - |" * len(elems) + " - | **infeasible** (no stable point found) | |")
            continue
        cells = []
        for k in elems:
            flag = {"lower": " ↓", "upper": " ↑"}.get(r["bounds"].get(k), "")
            cells.append(_display(k, r["values"][k]) + flag)
        if r["feasible"]:
            status = "yes"
        elif r["violation"] is None:
            status = "**infeasible** (no stable point found)"
        else:
            status = f"**infeasible** (least violation {r['violation']:.3g})"
        J = f"{r['J']:.5f}" if r["feasible"] else "-"
        pv = " / ".join(_display(k, r["paper_values"][k]) for k in elems)
        lines.append(f"| {r['network']} | {r['solver']} | " + " | ".join(cells) + f" | {J} | {status} | {pv} |")
    lines += ["", "## Table 3: RMS responses, ours beside the paper's (change against Z0; last column "
              "against Z0*, the retuned damper)", ""]
    if base:
        p0 = paper.TABLE3["Z0"]
        lines += ["| network | BA ours (m/s²) | BA paper | SWS ours (m) | SWS paper | DTL ours (N) | DTL paper "
                  "| DTL vs Z0* |", "|---|---|---|---|---|---|---|---|",
                  f"| Z0 | {base['BA']:.4f} | {p0['BA']:.4f} | {base['SWS']:.5f} | {p0['SWS']:.4f} | "
                  f"{base['DTL']:.2f} | {p0['DTL']:.2f} | |"]
        if star:
            sr = star["rms"]
            lines.append(f"| Z0* (c = {star['values']['c']:.1f} N s/m) | {sr['BA']:.4f} ({_pct(sr['BA'], base['BA'])}) | "
                         f"- | {sr['SWS']:.5f} ({_pct(sr['SWS'], base['SWS'])}) | - | "
                         f"{sr['DTL']:.2f} ({_pct(sr['DTL'], base['DTL'])}) | - | |")
        for r in rows:
            pr = r["paper_rms"]
            cells = []
            for k, f in (("BA", ".4f"), ("SWS", ".5f"), ("DTL", ".2f")):
                ours = "-" if not r["feasible"] else f"{r['rms'][k]:{f}} ({_pct(r['rms'][k], base[k])})"
                cells += [ours, f"{pr[k]:{f}} ({_pct(pr[k], p0[k])})"]
            vs_star = "-" if not (r["feasible"] and star) else _pct(r["rms"]["DTL"], star["rms"]["DTL"])
            lines.append(f"| {r['network']} | " + " | ".join(cells) + f" | {vs_star} |")
        if star:
            lines += ["", "Z0* is the plain spring-damper with its damper retuned by the same problem (min DTL "
                      "with BA and SWS no worse than Z0). A network's change against Z0* is what the network "
                      "adds beyond retuning the damper."]
    lines += ["", "## The paper's Table 2 values evaluated in our SI model", "",
              "| network | stable | BA (m/s²) | SWS (m) | DTL (N) | J | feasible |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        pe = r["paper_values_in_model"]
        if pe["rms"] is None:
            lines.append(f"| {r['network']} | no | - | - | - | - | no |")
        else:
            lines.append(f"| {r['network']} | yes | {pe['rms']['BA']:.4g} | {pe['rms']['SWS']:.4g} | "
                         f"{pe['rms']['DTL']:.4g} | {pe['J']:.4g} | {'yes' if pe['feasible'] else 'no'} |")
    if any(r["passivity"] for r in rows):
        lines += ["", "## Positive-real verdict of each optimised network (infeasible rows: least-violating design)", "",
                  "| network | positive real | strictly | min Re Y(jw) (S) | at w (rad/s) | KYP status | KYP margin | "
                  "methods agree |", "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            p = r["passivity"]
            if p:
                alg, kyp = p["methods"]["algebraic"], p["methods"]["kyp"]
                lines.append(f"| {r['network']} | {'yes' if p['positive_real'] else 'NO'} | "
                             f"{'yes' if p.get('strictly') else 'no'} | {alg.get('min_even_poly', float('nan')):.4g} | "
                             f"{alg.get('at_omega', float('nan')):.4g} | {kyp.get('status')} | "
                             f"{kyp.get('margin', float('nan')):.2g} | {'yes' if p.get('agree') else 'NO: ' + p['reason']} |")
        lines += ["", "min Re Y is exact (Sturm sequences on the even polynomial); the KYP margin is min Re Y over the "
                  "peak |Y| of the part left after splitting off poles on the axis, so networks that touch Re Y = 0 "
                  "show a margin of about 0."]
    return "\n".join(lines) + "\n"


def _write_csv(path, rows):
    fields = ["network", "solver", "feasible", "J", "violation"] + [f"{k}_SI" for k in paper.ELEMENTS] + \
             [f"on_bound_{k}" for k in paper.ELEMENTS] + [f"{k}_rms" for k in OUTPUTS] + \
             [f"paper_{k}_rms" for k in OUTPUTS] + [f"paper_values_model_{k}_rms" for k in OUTPUTS] + \
             ["paper_values_model_J", "paper_values_model_feasible", "positive_real"]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        for r in rows:
            pe = r["paper_values_in_model"]
            w.writerow({
                "network": r["network"], "solver": r["solver"], "feasible": r["feasible"], "J": r["J"],
                "violation": r["violation"],
                **{f"{k}_SI": (r["values"] or {}).get(k) for k in paper.ELEMENTS},
                **{f"on_bound_{k}": r["bounds"].get(k, "") for k in paper.ELEMENTS},
                **{f"{k}_rms": (r["rms"] or {}).get(k) for k in OUTPUTS},
                **{f"paper_{k}_rms": r["paper_rms"][k] for k in OUTPUTS},
                **{f"paper_values_model_{k}_rms": (pe["rms"] or {}).get(k) for k in OUTPUTS},
                "paper_values_model_J": pe["J"], "paper_values_model_feasible": pe["feasible"],
                "positive_real": None if not r["passivity"] else r["passivity"]["positive_real"],
            })
