"""The "what reproduces" conclusions: every sentence computed from the run's results."""
from __future__ import annotations

import math

from formulations.paper import data as paper

from .atlas import atlas_conclusion
from .common import OUTPUTS, REPRODUCES_RTOL, paper_ba_ratios, pct


def _conclude_baseline(cal) -> str:
    res = {(r["speed_m_s"], k): pct(r["model"][k], r["paper"][k]) for r in cal["rows"] for k in OUTPUTS}
    worst = max(abs(v) for v in res.values())
    dtl = [v for (_, k), v in res.items() if k == "DTL"]
    side = "below" if all(v < 0 for v in dtl) else "above" if all(v > 0 for v in dtl) else "on both sides of"
    return (f"* **Baseline Z0: reproduces to {worst:.1f}%.** Two unstated quantities (c_pas, q) fitted to "
            f"{len(res)} numbers; the model's DTL is {side} the paper's at every speed "
            f"({min(dtl):+.1f}% to {max(dtl):+.1f}%).")


def _conclude_table2(t2, net) -> list[str]:
    lines = []
    if net:
        pv = net["paper_values"]
        lo_c, hi_c = pv["R_as_damper_Ns_per_m"]
        ratios = paper_ba_ratios(pv)
        reproduces = ratios and all(abs(v - 1) <= REPRODUCES_RTOL for v in ratios.values()) and len(ratios) == len(
            pv["rms"])
        head = "reproduce" if reproduces else "do not reproduce"
        span = (f"the model's RMS BA at the paper's values is {min(ratios.values()):.3g} to "
                f"{max(ratios.values()):.3g} times Table 3's" if ratios else "no network is stable at them")
        lines.append(f"* **The paper's Table 2 values {head} Table 3.** In SI with k_t k_e = {pv['motor_constant']:g} "
                     f"its resistors ({pv['R_ohm'][0]:g}-{pv['R_ohm'][1]:g} ohm) are dampers of {lo_c:.2g}-{hi_c:.2g} "
                     f"N s/m; {span}.")
    if not t2:
        return lines
    rows = {r["network"]: r for r in t2["rows"]}
    feas = [n for n, r in rows.items() if n != "Z0*" and r.get("feasible")]
    infeas = [n for n, r in rows.items() if n != "Z0*" and not r.get("feasible")]
    base = paper.TABLE3["Z0"]["DTL"]
    improved = [n for n in paper.NETWORKS if paper.TABLE3[n]["DTL"] < base]
    if infeas:
        lines.append(f"* **Feasibility:** {', '.join(infeas)} have no design that is as good as Z0 on BA and SWS "
                     f"inside the paper's box; the paper reports a lower DTL than Z0 for {len(improved)} of "
                     f"{len(paper.NETWORKS)}. Feasible: {', '.join(feas) or 'none'}.")
    z = t2.get("z0_star")
    if z and feas:
        best = min(feas, key=lambda n: rows[n]["J"])
        j_net, j_star = rows[best]["J"], z["J"]
        share = (1 - j_star) / (1 - j_net) if j_net < 1 else math.inf
        verdict = ("Most of the gain is the damper, not the network" if share >= 0.5 else
                   "Most of the gain is the network, not the damper")
        paper_z7 = pct(paper.TABLE3["Z7"]["DTL"], base)
        lines.append(f"* **{verdict}.** The best network ({best}) reaches J = {j_net:.4f} "
                     f"(DTL {100 * (j_net - 1):+.2f}% against Z0); Z0*, the plain damper retuned to "
                     f"c = {z['damping_Ns_per_m']:.0f} N s/m by the same problem, reaches J = {j_star:.4f} "
                     f"({100 * (j_star - 1):+.2f}%), {min(share, 1e9):.0%} of the network's gain. The paper's Z7 "
                     f"claim ({paper_z7:+.2f}%) is {abs(paper_z7 - 100 * (j_star - 1)):.2f} points from what "
                     "retuning the damper alone gives.")
    return lines


def _conclude_bench(b) -> str:
    sv = b["summary"]["solvers"]
    return "* **Solvers:** " + "; ".join(f"{k} succeeds on {v['success_rate']:.0%} of solvable runs"
                                         for k, v in sv.items()) + "."


def _conclude_misprints(net) -> str:
    n = sum(len(row["printed_disagreements"]) for row in net["networks"])
    return (f"* **Misprints:** {n} printed admittance coefficients disagree with their own networks (listed "
            "above); the derived coefficients are used throughout.")


def _conclude_speed_sweep(a, network="Z7") -> str | None:
    rows = [r for r in a.get("rows", []) if r["suspension"] == network and r["mode"] == "fixed"
            and r.get("ratios") and r["speed_m_s"] != r.get("tuned_at_m_s")]
    if not rows:
        return None
    ref = rows[0]["tuned_at_m_s"]
    keeps = {k: [r["speed_m_s"] for r in rows if r["ratios"][k] < 1] for k in OUTPUTS}
    speeds = [r["speed_m_s"] for r in rows]
    kept = [k for k in OUTPUTS if len(keeps[k]) == len(rows)]
    lost = {k: [s for s in speeds if s not in keeps[k]] for k in OUTPUTS if k not in kept}
    text = (f"* **Tables 4 and 5:** the {ref:g} m/s {network} design evaluated at "
            f"{', '.join(f'{s:g}' for s in speeds)} m/s keeps its gains over Z0 in "
            f"{', '.join(kept) or 'no output'}")
    if lost:
        text += "; it is worse than Z0 in " + "; ".join(f"{k} at {', '.join(f'{s:g}' for s in v)} m/s"
                                                          for k, v in lost.items())
    diffs = [(100 * abs(r["ratios"][k] - r["paper_ratios"][k]), k, r["speed_m_s"]) for r in rows
             if r.get("paper_ratios") for k in OUTPUTS]
    if diffs:
        d, k, s = max(diffs)
        text += f". Against the paper's ratios the largest difference is {d:.1f} points ({k} at {s:g} m/s)"
    return text + "."


def _conclude_frequency(a) -> str | None:
    summary = a.get("summary", {})
    parts = []
    for label in ("Z7", "Z0*"):
        rel = (summary.get(label) or {}).get("DTL", {}).get("relative_to_Z0")
        if not rel:
            continue
        below = [hz for hz, v in rel.items() if v < 1]
        above = [hz for hz, v in rel.items() if v > 1]
        parts.append(f"{label}'s DTL gain is below Z0's at {', '.join(below) or 'none'} Hz and above it at "
                     f"{', '.join(above) or 'none'} Hz")
    if not parts:
        return None
    return ("* **Fig. 7** (the paper: DTL gain below Z0 at low and high frequency, above it at 2-5 Hz): "
            + "; ".join(parts) + ".")


def _conclude_damping(a, network="Z7", from_hz=2.0) -> str | None:
    ours = (a.get("ours_at_hz") or {}).get(network)
    theirs = (a.get("paper_values_at_hz") or {}).get(network)
    if not ours:
        return None
    z = [v for hz, v in ours.items() if float(hz) >= from_hz]
    text = (f"* **Fig. 8:** our {network} optimum has an equivalent damping ratio of {min(z):.2f}-{max(z):.2f} "
            f"from {from_hz:g} Hz up (the paper: \"{(a.get('fig8_claims') or {}).get(network, '-')}\")")
    if theirs:
        t = [v for hz, v in theirs.items() if float(hz) >= from_hz]
        text += f"; at the paper's Table 2 values (SI) it is {min(t):.2g}-{max(t):.2g}"
    return text + "."


def _conclude_sensitivity(ours, theirs) -> str | None:
    if not ours or not ours.get("maps"):
        return None
    widest = {pair: max(v for v in m["relative_range"].values() if v is not None) for pair, m in ours["maps"].items()}
    top = max(widest, key=widest.get)
    low = min(widest, key=widest.get)
    text = (f"* **Figs. 9-12:** around our optimum the widest map is {top} (largest relative range "
            f"{widest[top]:.2%}), the narrowest {low} ({widest[low]:.2%}); along R: "
            + ", ".join(f"{k} {v}" for k, v in ours.get("R_sweep", {}).get("trend", {}).items()))
    if theirs and theirs.get("centre_rms") and theirs.get("baseline_rms"):
        r = theirs["centre_rms"]["BA"] / theirs["baseline_rms"]["BA"]
        text += f". At the centre of the paper's Table 6 box the model's BA is {r:.3g} times Z0's"
    return text + "."


def _conclude_time_domain(a) -> str:
    verdict = "agrees" if a.get("all_agree") else "does not agree"
    rule = (a.get("provenance") or {}).get("agreement_rule", "")
    return (f"* **Figs. 5 and 6:** the simulated RMS {verdict} with the H2 value at every speed and suspension "
            f"(largest |z| = {a['max_abs_z']:.2f}; rule: {rule}).")


def conclusions(results) -> str:
    lines = ["# What reproduces and what does not", ""]
    if results.get("calibration"):
        lines.append(_conclude_baseline(results["calibration"]))
    lines += _conclude_table2(results.get("table2"), results.get("networks"))
    if results.get("bench"):
        lines.append(_conclude_bench(results["bench"]))
    if results.get("networks"):
        lines.append(_conclude_misprints(results["networks"]))
    an = results.get("analyses") or {}
    lines += [s for s in (
        an.get("speed_sweep") and _conclude_speed_sweep(an["speed_sweep"]),
        an.get("frequency_responses") and _conclude_frequency(an["frequency_responses"]),
        an.get("equivalent_damping_ratio") and _conclude_damping(an["equivalent_damping_ratio"]),
        _conclude_sensitivity(an.get("sensitivity_maps"), an.get("sensitivity_maps_paper_box")),
        an.get("time_domain") and _conclude_time_domain(an["time_domain"]),
        atlas_conclusion(results.get("atlas")),
    ) if s]
    return "\n".join(lines)
