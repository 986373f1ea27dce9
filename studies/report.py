"""Markdown of the study report from the sections' JSON results.

Every sentence that states a number or a verdict is computed here from the results of the
run being reported; fixed text only describes methods or quotes the paper.
"""
from __future__ import annotations

import math

from formulations.defaults import (DEFAULT_BASELINE_DAMPING_NS_PER_M, DEFAULT_NOISE_INTENSITY,
                                   ISO8608_NOISE_INTENSITY)
from formulations.paper import data as paper

from .bench import markdown as bench_markdown
from .options import dumps

#: a model value within this relative distance of the paper's "reproduces" it
REPRODUCES_RTOL = 0.05
OUTPUTS = ("BA", "SWS", "DTL")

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
    parts = [_intro(results, full), _calibration(results.get("calibration")),
             _misprints(results.get("networks")), _table2(results.get("table2")), _bench(results.get("bench")),
             _passivity(results.get("passivity_paper")),
             _generic("Pareto fronts of comfort against tyre load", results.get("pareto")),
             _analyses(results.get("analyses")), _conclusions(results), _timings(results)]
    return "\n\n".join(p for p in parts if p) + "\n"


def _intro(results, full: bool) -> str:
    b = results.get("bench")
    solvers = ", ".join(b["summary"]["solvers"]) if b else "the solvers of the benchmark section"
    return INTRO.format(budget="full" if full else "quick (default)", flag=" --full" if full else "",
                        solvers=solvers)


def _pct(model, printed) -> float:
    return 100 * (model / printed - 1)


def _calibration(cal) -> str:
    if not cal:
        return ""
    c, q = cal["damping_Ns_per_m"], cal["noise_intensity"]
    same = math.isclose(c, DEFAULT_BASELINE_DAMPING_NS_PER_M, abs_tol=0.05) and math.isclose(
        q, DEFAULT_NOISE_INTENSITY, abs_tol=5e-5)
    defaults = ("They are the defaults everywhere." if same else
                f"The defaults (c_pas = {DEFAULT_BASELINE_DAMPING_NS_PER_M:g} N s/m, q = {DEFAULT_NOISE_INTENSITY:g}) "
                "differ from this fit: update formulations/defaults.py.")
    n = len(cal["rows"]) * len(OUTPUTS)
    lines = ["## Calibration of the unstated baseline",
             "",
             "The paper states neither the damper c_pas of its conventional suspension Z0 nor the "
             f"white-noise convention. Both are fitted (log least squares) to the {n} Z0 numbers of "
             f"Tables 3-5: **c_pas = {c:.1f} N s/m**, **q = {q:.4f}** "
             f"(the ISO 8608 spectrum corresponds to q = {ISO8608_NOISE_INTENSITY:g}). {defaults}",
             "", "| speed (m/s) | output | paper | model | residual |", "|---|---|---|---|---|"]
    for row in cal["rows"]:
        for k in OUTPUTS:
            p, m = row["paper"][k], row["model"][k]
            lines.append(f"| {row['speed_m_s']:g} | {k} | {p:.5g} | {m:.5g} | {_pct(m, p):+.2f}% |")
    return "\n".join(lines)


def _misprints(net) -> str:
    if not net:
        return ""
    road, pv = net["road"], net["paper_values"]
    lo_c, hi_c = pv["R_as_damper_Ns_per_m"]
    lines = ["## Misprints and inconsistencies found in the paper", "",
             "* **Road model, Eq. (14).** Printed as `z_r' = -0.111 [u z_r + 40 sqrt(G_q u) w]`: the factor "
             f"-0.111 multiplies the noise term too, 0.111 is not 2 pi n00 = {road['two_pi_n00']:.4f}, the constant "
             "40 has no unit and `w` is called \"integral white noise\". We use the standard SI filter "
             "`z_r' = -2 pi n00 u z_r + 2 pi n0 sqrt(G_q u) w` with "
             f"n00 = {road['lower_wavenumber_per_m']:g} 1/m, n0 = {road['reference_wavenumber_per_m']:g} 1/m.",
             f"* **Units of the element values.** Table 2 gives R = {pv['R_ohm'][0]:g}-{pv['R_ohm'][1]:g} ohm with "
             f"k_t k_e = {pv['motor_constant']:g}: through the motor that is a damper of "
             f"{lo_c:.2g}-{hi_c:.2g} N s/m. {_paper_values_sentence(pv)}",
             "* **Equivalent damping ratio, Eq. (19)-(20).** `k_t k_t` is printed where `k_t k_e` belongs, and "
             "`Z_e` where its reciprocal (the admittance) belongs."]
    disagreements = [(row, d) for row in net["networks"] for d in row["printed_disagreements"]]
    if disagreements:
        lines.append(f"* **{len(disagreements)} printed admittance coefficients disagree with their own network** "
                     "(derived by nodal analysis; the derived formula is used):")
        for row, d in disagreements:
            lines.append(f"  * {row['name']} ({row['netlist']}), coefficient {d['coefficient']}: printed "
                         f"`{d['printed']}`, derived `{d['derived']}`")
    return "\n".join(lines)


def _paper_ba_ratios(pv) -> dict:
    """Model BA at the paper's Table 2 values over the paper's Table 3 BA, per network (stable ones)."""
    return {n: r["BA"] / pv["table3"][n]["BA"] for n, r in pv["rms"].items() if r is not None}


def _paper_values_sentence(pv) -> str:
    ratios = _paper_ba_ratios(pv)
    unstable = sorted(n for n, r in pv["rms"].items() if r is None)
    off = sorted(n for n, v in ratios.items() if abs(v - 1) > REPRODUCES_RTOL)
    parts = []
    if ratios:
        parts.append(f"At the paper's Table 2 values the model's RMS BA is {min(ratios.values()):.3g} to "
                     f"{max(ratios.values()):.3g} times its Table 3 values")
    if unstable:
        parts.append(f"the loop is not stable for {', '.join(unstable)}")
    verdict = (f"so the paper's Table 3 does not follow from its Table 2 in the stated units ({len(off)} of "
               f"{len(ratios)} networks off by more than {REPRODUCES_RTOL:.0%})" if off or unstable else
               f"so its Table 3 follows from its Table 2 within {REPRODUCES_RTOL:.0%}")
    return "; ".join(parts) + (", " if parts else "") + verdict + "."


def _table2(t2) -> str:
    if not t2:
        return ""
    out = ["# Tables 2 and 3", "", t2["markdown"]]
    z = t2.get("z0_star")
    if z:
        out.append(f"**Z0\\*, the best retuned damper:** c = {z['damping_Ns_per_m']:.1f} N s/m, "
                   f"J = {z['J']:.5f}. The change of a network against Z0\\* is what the network adds "
                   "beyond simply retuning the damper.")
    return "\n".join(out)


def _bench(b) -> str:
    if not b:
        return ""
    body = bench_markdown(b["summary"]).split("\n", 1)[1]  # its own title repeats this section's heading
    lines = ["# Solver benchmark on the Table 2 problem", body, ""]
    for name, path in b.get("figures", {}).items():
        lines.append(f"![{name}]({path})")
    return "\n".join(lines)


def _passivity(section) -> str:
    if not section:
        return ""
    lines = ["# Positive-real verification"]
    if section and "markdown" in section:
        lines += ["", section["markdown"]]
    else:
        lines += ["", "```json", dumps({k: v for k, v in section.items() if k not in ("wall_s", "study")}), "```"]
    return "\n".join(lines)


def _generic(title, section) -> str:
    if not section:
        return ""
    lines = [f"# {title}", ""]
    if "markdown" in section:
        lines.append(section["markdown"])
    for name, path in section.get("figures", {}).items():
        lines.append(f"![{name}]({path})")
    return "\n".join(lines)


def _figures(files) -> list[str]:
    png = (files or {}).get("png")
    paths = png if isinstance(png, list) else [png] if png else []
    return [f"![{p.rsplit('/', 1)[-1]}]({p})" for p in paths]


def _ratio(r, k):
    return "-" if not r or r.get(k) is None else f"{r[k]:.4f}"


def _fmt_speed_sweep(a) -> list[str]:
    lines = ["Ratios to Z0 at each speed (\"fixed\" = the 20 m/s design evaluated at that speed, as the paper does; "
             "\"re-optimised\" = solved again at that speed).", "",
             "| speed (m/s) | suspension | mode | BA | SWS | DTL | feasible | paper BA | paper SWS | paper DTL |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in a.get("rows", []):
        pr = r.get("paper_ratios")
        lines.append(f"| {r['speed_m_s']:g} | {r['suspension']} | {r['mode']} | {_ratio(r.get('ratios'), 'BA')} | "
                     f"{_ratio(r.get('ratios'), 'SWS')} | {_ratio(r.get('ratios'), 'DTL')} | "
                     f"{'yes' if r.get('feasible') else 'no'} | {_ratio(pr, 'BA')} | {_ratio(pr, 'SWS')} | "
                     f"{_ratio(pr, 'DTL')} |")
    return lines


def _fmt_frequency_responses(a) -> list[str]:
    lines = [f"Gain per {a.get('per', 'unit input')} relative to Z0 at selected frequencies.", "",
             "| suspension | output | " + " | ".join(f"{f} Hz" for f in next(iter(a["summary"].values()))["BA"]["relative_to_Z0"])
             + " | peak (Hz) |", "|---|---|" + "---|" * (len(next(iter(a["summary"].values()))["BA"]["relative_to_Z0"]) + 1)]
    for label, outs in a.get("summary", {}).items():
        for k in ("BA", "SWS", "DTL"):
            o = outs[k]
            lines.append(f"| {label} | {k} | " + " | ".join(f"{v:.3f}" for v in o["relative_to_Z0"].values())
                         + f" | {o['peak_hz']:.2f} |")
    return lines


def _fmt_sensitivity_maps(a) -> list[str]:
    t = a.get("throughput", {})
    lines = [f"Batched evaluation: {t.get('batched_evals_per_s', 0):.0f} evaluations/s against "
             f"{t.get('serial_numpy_evals_per_s', 0):.0f}/s one by one ({t.get('speedup', 0):.1f}x).", "",
             "| pair | paper figure | BA range | SWS range | DTL range | trends | unstable points |", "|---|---|---|---|---|---|---|"]
    for pair, m in a.get("maps", {}).items():
        rr = m["relative_range"]
        trends = "; ".join(f"{axis.removeprefix('trend_along_')}: " + ", ".join(f"{k} {v}" for k, v in m[axis].items())
                           for axis in m if axis.startswith("trend_along_"))
        lines.append(f"| {pair} | {m.get('figure', '')} | {rr['BA']:.2%} | {rr['SWS']:.2%} | {rr['DTL']:.2%} | "
                     f"{trends} | {m.get('unstable_points', 0)} |")
    r = a.get("R_sweep", {})
    if r.get("trend"):
        lines += ["", "One-dimensional sweep of R (Fig. 12): " + ", ".join(f"{k} {v}" for k, v in r["trend"].items()) + "."]
    return lines


def _fmt_time_domain(a) -> list[str]:
    lines = ["| speed (m/s) | suspension | output | simulated RMS | H2 RMS | standard error | agrees |",
             "|---|---|---|---|---|---|---|"]
    for speed, d in a.get("speeds", {}).items():
        for label, r in d["models"].items():
            for k in ("BA", "SWS", "DTL"):
                lines.append(f"| {speed} | {label} | {k} | {r['simulated_rms'][k]:.5g} | {r['h2_rms'][k]:.5g} | "
                             f"{r['standard_error'][k]:.2g} | {'yes' if r['agrees'] else 'NO'} |")
    return lines


def _fmt_motor_constant_study(a) -> list[str]:
    z = a.get("z0_star", {})
    lines = [f"Z0* (independent of k_t k_e): J = {z.get('J', float('nan')):.4f}.", "",
             "| network | best J over the sweep | beats Z0* by 5% at k_t k_e | by 10% at |", "|---|---|---|---|"]
    for n, v in a.get("networks", {}).items():
        cells = []
        for m in ("5%", "10%"):
            c = v.get("beats_z0_star_by", {}).get(m)
            if isinstance(c, dict):
                br = c.get("bracket")
                cells.append(f"{c['motor_constant']:.3g}" + (f" (in {br[0]:.3g}-{br[1]:.3g})" if br and not c.get("interpolated") else ""))
            else:
                cells.append(str(c))
        best = v.get("best_J")
        lines.append(f"| {n} | {'-' if best is None else format(best, '.4f')} | {cells[0]} | {cells[1]} |")
    return lines


#: (result key, title, table formatter) of each analysis, in the report's order
ANALYSES = (
    ("speed_sweep", "Speed sweep (Tables 4 and 5)", _fmt_speed_sweep),
    ("frequency_responses", "Frequency responses (Fig. 7)", _fmt_frequency_responses),
    ("equivalent_damping_ratio", "Equivalent damping ratio (Fig. 8, Eq. 18-23)", None),
    ("sensitivity_maps", "Sensitivity maps around our Z7 optimum (Figs. 9-12)", _fmt_sensitivity_maps),
    ("sensitivity_maps_paper_box", "Sensitivity maps over the paper's Table 6 box", _fmt_sensitivity_maps),
    ("time_domain", "Time-domain responses (Figs. 5 and 6)", _fmt_time_domain),
    ("motor_constant_study", "Motor-constant study", _fmt_motor_constant_study),
)


def _analyses(section) -> str:
    if not section:
        return ""
    lines = ["# The paper's remaining analyses"]
    for key, title, formatter in ANALYSES:
        a = section.get(key)
        if not a:
            continue
        lines += ["", f"## {title}", ""]
        if formatter is not None:
            lines += formatter(a)
        for f in a.get("findings", []) if isinstance(a.get("findings"), list) else []:
            lines.append(f"* {f}")
        lines += [""] + _figures(a.get("files"))
    return "\n".join(lines)


# -- conclusions: one function per claim, each computed from its section --------------------------
def _conclude_baseline(cal) -> str:
    res = {(r["speed_m_s"], k): _pct(r["model"][k], r["paper"][k]) for r in cal["rows"] for k in OUTPUTS}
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
        ratios = _paper_ba_ratios(pv)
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
        paper_z7 = _pct(paper.TABLE3["Z7"]["DTL"], base)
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


def _conclusions(results) -> str:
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
    ) if s]
    return "\n".join(lines)


def _timings(results) -> str:
    rows = [f"| {k} | {v.get('wall_s', 0):.1f} |" for k, v in results.items() if isinstance(v, dict)]
    return "## Section timings of this run (s)\n\n| section | wall s |\n|---|---|\n" + "\n".join(rows)
