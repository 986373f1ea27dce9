"""The limit-front section of the report: the front of the best positive-real admittance of each degree,
how much of it the best networks reach and where the structure matters most. Every number is read
from the run's :meth:`studies.limit.LimitResult.to_dict`."""
from __future__ import annotations

import numpy as np

from ..markdown import cell, table
from .common import figures

ENDS = ("comfort", "middle", "tyre load")
#: where on the front each third is, in words
WHERE = {"comfort": "at the comfort end (low BA)", "middle": "in the middle of the front",
         "tyre load": "at the tyre-load end (low DTL)"}


def _pct(x, spec=".2f") -> str:
    return "-" if x is None else f"{100 * x:{spec}}%"


def best_per_degree(section: dict) -> dict:
    """{(degree, box): the fronted network of least mean gap}."""
    out = {}
    for g in section.get("networks", []):
        if g["mean_gap"] is None:
            continue
        key = (g["degree"], g["box"])
        if key not in out or g["mean_gap"] < out[key]["mean_gap"]:
            out[key] = g
    return dict(sorted(out.items()))


def end_reading(section: dict) -> tuple[dict, str | None]:
    """The mean gap in each third of the front over the best networks, and the end where it is largest."""
    acc: dict = {}
    for g in best_per_degree(section).values():
        for end, v in (g.get("end_gaps") or {}).items():
            acc.setdefault(end, []).append(v)
    means = {e: float(np.mean(acc[e])) for e in ENDS if e in acc}
    return means, (max(means, key=means.get) if means else None)


def limit_section(section: dict | None) -> str:
    """Markdown of the limit-front section from the study's ``limit`` checkpoint."""
    if not section or not section.get("limit"):
        return ""
    lim = {f["degree"]: f for f in section["limit"]}
    act = {f["degree"]: f for f in section.get("active", [])}
    checks = section["checks"]
    bound = checks.get("bound")
    best = best_per_degree(section)
    boxes = sorted({b for _, b in best})
    speed = section["operating_point"]["speed_m_s"]
    lines = ["# Limit fronts: comfort against tyre load for the best positive-real admittance of each degree", "",
             f"At {speed:g} m/s, for each McMillan degree n the front of RMS body acceleration against RMS dynamic "
             "tyre load (SWS <= SWS_pas) over every positive-real admittance of degree n: no passive network of n "
             "reactive elements (any number of resistors, transformers included) lies below it. The best atlas "
             "networks of each number of reactive elements K are fronted on the same BA grid and held against the "
             "limit of degree K; the gap is their BA above the limit at equal DTL.", ""]
    head = ["n", "points", "hypervolume", "J at BA_pas"] + (["bound J"] if bound else []) + \
        (["active hypervolume"] if act else []) + [f"best network ({b} box): HV, mean / max gap, reach" for b in boxes]
    rows = []
    for n, f in sorted(lim.items()):
        row = [n, len(f["points"]), f"{f['hypervolume']:.5f}",
               cell(None if f["table2"] is None else f["table2"]["DTL_ratio"], ".6f")]
        if bound:
            row.append(cell(bound["bound_J"].get(n, bound["bound_J"].get(str(n))), ".6f"))
        if act:
            row.append(cell(act[n]["hypervolume"] if n in act else None, ".5f"))
        for b in boxes:
            g = best.get((n, b))
            row.append("-" if g is None else f"`{g['name']}` {g['hypervolume']:.5f}, {_pct(g['mean_gap'])} / "
                                             f"{_pct(g['max_gap'])}, {_pct(g['reach'], '.0f')}")
        rows.append(row)
    lines += table(rows, head) + [""]
    top = max(lim)
    lines += [f"The limit front of degree {top} has hypervolume {lim[top]['hypervolume']:.5f} against "
                 f"{lim[0]['hypervolume']:.5f} for degree 0 (the damper's front)"
                 + (f" and {act[top]['hypervolume']:.5f} for the best stable (active) admittance of degree {top}"
                    if top in act else "") + ".", ""]
    for (n, b), g in best.items():
        rng = g.get("reach_BA_range")
        reach = (f"reaches the limit (within 0.1%) at {_pct(g['reach'], '.0f')} of its points"
                 + (f", BA {rng[0]:.3f} to {rng[1]:.3f} m/s^2" if rng else ""))
        lines.append(f"* K = {n}, {b} box: `{g['name']}` {reach}; its largest gap, {_pct(g['max_gap'])} in BA at "
                     f"equal DTL, is {WHERE[g['end']]} (largest DTL excess at equal BA "
                     f"{_pct(g.get('max_dtl_gap'))}).")
    means, end = end_reading(section)
    if end is not None:
        lines += ["", "Over these networks the mean gap is "
                  + ", ".join(f"{_pct(means[e])} {WHERE[e]}" for e in ENDS if e in means)
                  + f": the structure of the network matters most {WHERE[end]}."]
    ok = lambda k: "holds" if checks.get(k, {}).get("ok") else "FAILS"  # noqa: E731
    d = checks.get("damper", {})
    lines += ["", f"Checks (tolerance {checks['rtol']:g}): no network point lies below the limit of its degree "
                  f"({ok('networks_below')}); the fronts are nested degree by degree ({ok('nested')}); the degree-0 "
                  f"front equals the damper's exact one-dimensional front ({ok('damper')}, largest difference "
                  f"{cell(d.get('max_rel_diff'), '.1e')} relative over {d.get('points', 0)} points); every point's "
                  f"admittance is positive real by the project's verdict ({ok('positive_real')})"
              + ("" if not bound else f"; at BA_pas the fronts reproduce the bound's J ({ok('bound')}, largest "
                                      f"difference {cell(max((abs(v) for v in bound['rel_diff'].values() if v is not None), default=None), '.1e')} relative)")
              + "."]
    lines += [f"{section['n_solved']} solves ({section['n_resumed']} resumed), {section['wall_s']:.1f} s.", ""]
    lines += figures(section.get("files")) + [""]
    return "\n".join(lines)


__all__ = ["best_per_degree", "end_reading", "limit_section"]
