"""The immittance-bound section of the report: the bound per degree, the active curve, and how close
the atlas comes, per speed. Every number is read from the run's :meth:`BoundResult.to_dict`."""
from __future__ import annotations

from ..markdown import cell
from .common import figures


def summary(bound: dict) -> dict:
    """The numbers the section states for one run (one speed)."""
    z = bound["z0_star"]["J"]
    act = {d["n"]: d for d in bound["active"]}
    rows = []
    for d in bound["degrees"]:
        a = act.get(d["n"])
        comps = {c["box"]: c for c in bound["comparisons"] if c["n"] == d["n"]}
        rows.append({"n": d["n"], "J": d["J"], "gain_over_z0_star": None if d["J"] is None else 1 - d["J"] / z,
                     "positive_real": d["positive_real"], "active_J": None if a is None else a["J"],
                     "price_of_passivity": None if a is None or a["J"] is None or d["J"] is None else d["J"] / a["J"] - 1,
                     "atlas": {box: {"name": c["name"], "J": c["J"], "gap": c["gap"], "attains": c["attains"],
                                     "differences": c["differences"]} for box, c in comps.items()}})
    done = [r for r in rows if r["J"] is not None]
    return {"speed_m_s": bound["operating_point"]["speed_m_s"], "z0_star_J": z, "rows": rows,
            "best": done[-1] if done else None, "wall_s": bound["wall_s"],
            "iterations_per_solve": bound["totals"]["iterations_per_solve"], "solves": bound["totals"]["solves"]}


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:+.2f}%"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def bound_section(section: dict | None) -> str:
    """Markdown of the bound section from ``{"runs": [BoundResult dict, ...]}``."""
    if not section or not section.get("runs"):
        return ""
    lines = ["# Immittance bound: the best positive-real admittance of each degree", "",
             "Every passive network of n reactive elements (any number of resistors, transformers included) has a "
             "positive-real admittance of McMillan degree at most n, so the best such admittance bounds the atlas "
             "from below; the active curve drops positive realness (any stable admittance of degree n).", ""]
    for run in section["runs"]:
        s = summary(run)
        boxes = sorted({b for r in s["rows"] for b in r["atlas"]})
        lines += [f"## {s['speed_m_s']:g} m/s", ""]
        if s["best"] is not None:
            b = s["best"]
            lines.append(f"Z0* reaches J = {s['z0_star_J']:.5f}; the bound of degree {b['n']} reaches J = {b['J']:.5f}, "
                         f"{100 * b['gain_over_z0_star']:.2f}% below Z0*"
                         + ("" if b["active_J"] is None else
                            f", and the active suspension of that order J = {b['active_J']:.5f} (price of passivity "
                            f"{_pct(b['price_of_passivity'])})") + ". "
                         f"{s['solves']} IPOPT solves, {cell(s['iterations_per_solve'], '.1f')} iterations per solve, "
                         f"{s['wall_s']:.1f} s.")
        head = ["n", "J bound", "vs Z0*", "positive real", "J active", "price of passivity"]
        head += [f"best atlas ({b} box), gap" for b in boxes]
        lines += ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in s["rows"]:
            cells = [str(r["n"]), cell(r["J"], ".5f"), _pct(None if r["gain_over_z0_star"] is None else -r["gain_over_z0_star"]),
                     {True: "yes", False: "no", None: "-"}[r["positive_real"]], cell(r["active_J"], ".5f"),
                     _pct(r["price_of_passivity"])]
            for box in boxes:
                c = r["atlas"].get(box)
                cells.append("-" if c is None or c["name"] is None else
                             f"`{_cell(c['name'])}` {_pct(c['gap'])}" + (" (attains)" if c["attains"] else ""))
            lines.append("| " + " | ".join(cells) + " |")
        missing = [(r["n"], box, c) for r in s["rows"] for box, c in r["atlas"].items()
                   if c["name"] is not None and not c["attains"]]
        if missing:
            lines += ["", "Where no atlas network attains the bound (within 0.1%), the bound's admittance has:", ""]
            lines += [f"* n = {n}, {box} box (gap {_pct(c['gap'])}): " + "; ".join(c["differences"])
                      for n, box, c in missing]
        for note in run.get("atlas_notes", []):
            lines += ["", f"_{note}._"]
        lines += [""] + figures(run.get("files")) + [""]
    return "\n".join(lines)


__all__ = ["bound_section", "summary"]
