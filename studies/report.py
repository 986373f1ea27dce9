"""Markdown of the study report from the sections' JSON results."""
from __future__ import annotations

import json

INTRO = """# hmdv-bridge study report

This report re-implements "Optimal design and dynamic performance analysis of HMDV suspension
based on bridge network" (Yang et al., Acta Mech. Sin. 41, 524208, 2025) in SI units and
shows every number of the paper beside what the model gives. RMS values are H2 norms from
Lyapunov equations (checked against exact rational arithmetic); optima come from IPOPT with
exact CasADi derivatives, multi-start IPOPT, the paper's Hooke-Jeeves pattern search and three
peers. The paper's own element values are also evaluated in the model.

Budget: {budget}. Regenerate with `make study` (or `hmdv study --out results{flag}`).
"""

MISPRINTS = """## Misprints and inconsistencies found in the paper

* **Road model, Eq. (14).** Printed as `z_r' = -0.111 [u z_r + 40 sqrt(G_q u) w]`: the factor
  -0.111 multiplies the noise term too, 0.111 is not 2 pi n00 = 0.0691, the constant 40 has no
  unit and `w` is called "integral white noise". We use the standard SI filter
  `z_r' = -2 pi n00 u z_r + 2 pi n0 sqrt(G_q u) w` with n00 = 0.011 1/m, n0 = 0.1 1/m.
* **Units of the element values.** Table 2 gives R = 600-950 ohm with k_t k_e = 0.98: through
  the motor that is a damper of about 0.0016 N s/m, so the paper's networks barely damp the
  car in SI and their RMS values are orders of magnitude above Table 3 (see the table of the
  paper's values evaluated in our model). The paper's Table 3 cannot follow from its Table 2 in
  the stated units.
* **Equivalent damping ratio, Eq. (19)-(20).** `k_t k_t` is printed where `k_t k_e` belongs, and
  `Z_e` where its reciprocal (the admittance) belongs.
* **Table 3 percentages.** The SWS percentages differ by up to 0.5 points from the ones the
  printed four-decimal values give (the authors rounded after computing).
"""


def render(results: dict, quick: bool) -> str:
    parts = [INTRO.format(budget="quick (default)" if quick else "full", flag="" if quick else " --full")]
    parts.append(_calibration(results.get("calibration")))
    parts.append(MISPRINTS + _printed(results.get("networks")))
    parts.append(_table2(results.get("table2")))
    parts.append(_bench(results.get("bench")))
    parts.append(_passivity(results.get("table2"), results.get("passivity_paper")))
    parts.append(_generic("Pareto fronts of comfort against tyre load", results.get("pareto")))
    parts.append(_generic("The paper's remaining analyses", results.get("analyses")))
    parts.append(_conclusions(results))
    parts.append(_timings(results))
    return "\n\n".join(p for p in parts if p) + "\n"


def _calibration(cal) -> str:
    if not cal:
        return ""
    lines = ["## Calibration of the unstated baseline",
             "",
             "The paper states neither the damper c_pas of its conventional suspension Z0 nor the "
             "white-noise convention. Both are fitted (log least squares) to the nine Z0 numbers of "
             f"Tables 3-5: **c_pas = {cal['damping_Ns_per_m']:.1f} N s/m**, **q = {cal['noise_intensity']:.4f}** "
             "(the ISO 8608 spectrum corresponds to q = 0.5). They are the defaults everywhere.",
             "", "| speed (m/s) | output | paper | model | residual |", "|---|---|---|---|---|"]
    for row in cal["rows"]:
        for k in ("BA", "SWS", "DTL"):
            p, m = row["paper"][k], row["model"][k]
            lines.append(f"| {row['speed_m_s']:g} | {k} | {p:.5g} | {m:.5g} | {100 * (m / p - 1):+.2f}% |")
    return "\n".join(lines)


def _printed(net) -> str:
    if not net:
        return ""
    lines = ["* **Printed admittance coefficients that disagree with their own network** "
             "(derived by nodal analysis; the derived formula is used):"]
    for row in net["networks"]:
        for d in row["printed_disagreements"]:
            lines.append(f"  * {row['name']} ({row['netlist']}), coefficient {d['coefficient']}: printed "
                         f"`{d['printed']}`, derived `{d['derived']}`")
    return "\n".join(lines)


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
    from .bench import markdown

    lines = ["# Solver benchmark", "", markdown(b["summary"]), ""]
    for name, path in b.get("figures", {}).items():
        lines.append(f"![{name}]({path})")
    return "\n".join(lines)


def _passivity(t2, paper) -> str:
    lines = ["# Positive-real verification"]
    if paper and "markdown" in paper:
        lines += ["", paper["markdown"]]
    elif paper and "skipped" not in paper:
        lines += ["", "```json", json.dumps(paper, indent=1, default=str)[:4000], "```"]
    return "\n".join(lines)


def _generic(title, section) -> str:
    if not section:
        return ""
    if "skipped" in section:
        return f"# {title}\n\nNot run: {section['skipped']}."
    lines = [f"# {title}", ""]
    if "markdown" in section:
        lines.append(section["markdown"])
    for name, path in section.get("figures", {}).items():
        lines.append(f"![{name}]({path})")
    return "\n".join(lines)


def _conclusions(results) -> str:
    lines = ["# What reproduces and what does not", ""]
    lines += results.get("conclusions", {}).get("lines", [])
    return "\n".join(lines)


def _timings(results) -> str:
    rows = [f"| {k} | {v.get('wall_s', 0):.1f} |" for k, v in results.items() if isinstance(v, dict)]
    return "## Section timings (s)\n\n| section | wall s |\n|---|---|\n" + "\n".join(rows)
