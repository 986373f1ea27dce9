"""The topology-atlas section of the report: which network is best in each box, how far the
paper's nine are from it, how many networks beat Z0* and whether structure matters."""
from __future__ import annotations

from ..atlas.output import describe_set
from .common import figures

#: boxes in the order the section shows them
BOXES = ("paper", "wide")


def _best(networks: list[dict]) -> dict | None:
    feasible = [n for n in networks if n["feasible"] and n["J"] is not None]
    return min(feasible, key=lambda n: n["J"]) if feasible else None


def _cell(text: str) -> str:
    return text.replace("|", "\\|")  # a parallel bar would end the table cell


def summary(atlas: dict) -> dict:
    """The numbers the section states, computed from one atlas result (``AtlasResult.to_dict()``)."""
    nets = atlas["networks"]
    z = atlas["z0_star"]["J"]
    best = _best(nets)
    paper = [n for n in nets if n.get("paper_name")]
    paper_best = _best(paper)
    beat = [n for n in nets if n["feasible"] and n["J"] is not None and n["J"] < z * (1 - 1e-4)]
    fams = atlas["families"]
    return {
        "box": atlas["operating_point"]["box"]["name"], "networks": len(nets),
        "feasible": sum(n["feasible"] for n in nets), "families": len(fams),
        "largest_family": max((f["size"] for f in fams), default=0),
        "z0_star_J": z, "best": best, "paper_best": paper_best,
        "paper_feasible": sum(n["feasible"] for n in paper), "paper_count": len(paper),
        "beat_z0_star": len(beat),
        "best_gain_over_z0_star": None if best is None else (z - best["J"]) / z,
        "paper_gap_to_best": None if best is None or paper_best is None else paper_best["J"] / best["J"] - 1,
        "beating_families": len({n.get("reduces_to") for n in beat}),
    }


def atlas_section(section: dict | None) -> str:
    """Markdown of the atlas section from ``{"paper": atlas dict, "wide": atlas dict}``."""
    if not section:
        return ""
    lines = ["# Topology atlas: every network of a few resistors and reactive elements", ""]
    for box in BOXES:
        atlas = section.get(box)
        if not atlas:
            continue
        s = summary(atlas)
        lines += [f"## {box.capitalize()} box ({describe_set(atlas['settings'])})", ""]
        if s["best"] is None:
            lines += [f"No network of the {s['networks']} has a feasible design.", ""]
            continue
        b = s["best"]
        lines.append(
            f"{s['feasible']} of {s['networks']} networks have a feasible design. The best is "
            f"`{b['name']}` with J = {b['J']:.5f}, which reduces to `{b.get('reduces_to') or b['name']}`; "
            f"Z0*, the retuned damper, reaches J = {s['z0_star_J']:.5f}, so the best network gains "
            f"{100 * s['best_gain_over_z0_star']:.2f}% of DTL over it. {s['beat_z0_star']} networks beat Z0* "
            f"(by more than 1e-4 relative), and they reduce to {s['beating_families']} distinct designs; all "
            f"feasible optima fall into {s['families']} families (the largest holds {s['largest_family']} "
            f"networks).")
        if s["paper_count"]:
            if s["paper_best"] is None:
                lines.append(f"None of the paper's {s['paper_count']} bridges has a feasible design here.")
            else:
                p = s["paper_best"]
                lines.append(
                    f"{s['paper_feasible']} of the paper's {s['paper_count']} bridges have a feasible design; "
                    f"the best of them, {p['paper_name']} (J = {p['J']:.5f}), is "
                    f"{100 * s['paper_gap_to_best']:.2f}% above the best network.")
        lines += ["", "| rank | network | J | reduces to |", "|---|---|---|---|"]
        ranked = sorted((n for n in atlas["networks"] if n["feasible"] and n["J"] is not None),
                        key=lambda n: n["J"])
        for i, n in enumerate(ranked[:10], 1):
            lines.append(f"| {i} | {_cell(n['name'])} | {n['J']:.5f} | {_cell(n.get('reduces_to') or '-')} |")
        lines += [""] + figures(atlas.get("files")) + [""]
    return "\n".join(lines)


def _circuits(synthesis: dict | None, speed_m_s) -> dict:
    """{degree: row} of the synthesis section's run at ``speed_m_s`` (:func:`studies.synthesis.bound_circuits`)."""
    run = next((r for r in (synthesis or {}).get("runs", []) if r.get("speed_m_s") == speed_m_s), None)
    return {r["n"]: r for r in (run or {}).get("rows", [])}


def _circuit_cell(row: dict | None) -> str:
    if row is None:
        return "-"
    b = row["best"]
    return f"{b['n_elements']} ({b['n_resistors']} R), {b['method']}" + ("" if row["reproduces"] else ", J differs")


def smallest_section(section: dict | None, synthesis: dict | None = None) -> str:
    """Markdown of the smallest network of each bound degree, per box (``{box: {"smallest": [..], ..}}``), beside
    the synthesis section's circuit of the same bound optimum where ``synthesis`` holds the run at its speed."""
    if not section:
        return ""
    lines = ["# The smallest network of each bound degree", "",
             "For each McMillan degree n, the atlas network of at most n reactive elements with the fewest "
             "elements (then the fewest resistors) whose optimum is within 1e-4 (relative) of the passive bound "
             "of degree n; where none is, the closest such network and its remaining gap. Beside it, the "
             "elements (resistors) of the circuit the synthesis section found for the bound's optimum itself.", ""]
    for box in BOXES:
        part = section.get(box)
        if not part:
            continue
        st = part.get("settings", {})
        lines += [f"## {box.capitalize()} box ({st.get('max_resistors', 1)} resistor(s) at most, up to "
                  f"{st.get('max_reactive')} reactive elements)", "",
                  "| n | bound J | attained | network | elements | J | gap | the bound optimum's circuit |",
                  "|---|---|---|---|---|---|---|---|"]
        circuits = _circuits(synthesis, part.get("speed_m_s"))
        for x in part["smallest"]:
            gap = "-" if x["gap"] is None else f"{100 * x['gap']:+.4f}%"
            lines.append(f"| {x['degree']} | {x['bound_J']:.6f} | {'yes' if x['attains'] else 'no'} | "
                         f"{_cell(x['name'] or '-')} | {x['n_elements'] or '-'} | "
                         f"{'-' if x['J'] is None else format(x['J'], '.6f')} | {gap} | "
                         f"{_circuit_cell(circuits.get(x['degree']))} |")
        attained = [str(x["degree"]) for x in part["smallest"] if x["attains"]]
        missed = [x for x in part["smallest"] if not x["attains"] and x["name"]]
        gaps = ", ".join(f"{100 * x['gap']:.3f}% (n = {x['degree']})" for x in missed)
        lines += ["", f"Degrees attained: {', '.join(attained) or 'none'}"
                  + (f"; the closest network to each other bound stays above it by {gaps}." if missed else "."),
                  ""] + figures(part.get("files")) + [""]
    return "\n".join(lines)


def atlas_conclusion(section: dict | None) -> str | None:
    """One sentence: does structure matter, in each box?"""
    if not section:
        return None
    parts = []
    for box in BOXES:
        if section.get(box):
            s = summary(section[box])
            if s["best"] is not None:
                parts.append(f"in the {box} box the best of {s['networks']} networks gains "
                             f"{100 * s['best_gain_over_z0_star']:.2f}% over Z0* and the {s['beat_z0_star']} "
                             f"networks that beat Z0* reduce to {s['beating_families']} designs")
    return ("* **Topology atlas:** " + "; ".join(parts) + ".") if parts else None
