"""Outputs of a limit-front run: the markdown summary, CSV, JSON and the two figures.

``limit_fronts.png``: the limit fronts of each degree as lines (passive solid, active dashed), the
network fronts as markers in the colour of their degree, Z0 and Z0* marked, BA_pas dotted.
``limit_gaps.png``: each network's relative BA gap at equal DTL along its front, against DTL.
"""
from __future__ import annotations

import csv
from pathlib import Path

from ..markdown import cell, table
from ..options import write_json
from .result import LimitResult


def rows(r: LimitResult) -> list[dict]:
    """One row per front (limit and network): degree, hypervolume, ranges, Table 2 point (and, for a
    passive limit front, the bound's J and the relative difference to it, where a bound was given), gaps."""
    out = []
    bound = r.checks.get("bound") or {}
    for f in r.fronts + r.active:
        pts = f.points
        J = None if f.active else bound.get("bound_J", {}).get(f.degree)
        out.append({"front": f"limit n={f.degree}" + (" active" if f.active else ""), "degree": f.degree,
                    "points": len(pts), "hypervolume": f.hypervolume,
                    "BA_min": min((p.ba for p in pts), default=None), "DTL_min": min((p.dtl for p in pts), default=None),
                    "table2_J": None if f.table2 is None else f.table2.ratios["DTL"], "bound_J": J,
                    "bound_rel": None if J is None else bound["rel_diff"].get(f.degree), "max_gap": None,
                    "mean_gap": None, "reach": None, "end": None})
    for g in r.networks:
        pts = g.front.points
        out.append({"front": g.network.label, "degree": g.network.reactive, "points": len(pts),
                    "hypervolume": g.front.hypervolume, "BA_min": min((p.ba for p in pts), default=None),
                    "DTL_min": min((p.dtl for p in pts), default=None),
                    "table2_J": None if g.front.paper_point is None else g.front.paper_point.ratios["DTL"],
                    "bound_J": None, "bound_rel": None, "max_gap": g.max_gap, "mean_gap": g.mean_gap, "reach": g.reach, "end": g.end})
    return out


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.3f}%"


def markdown(r: LimitResult) -> str:
    """The run's table and checks, every number from ``r``."""
    ref = r.reference_point
    lines = [f"Limit fronts at {r.point.speed_m_s:g} m/s: for each McMillan degree n the front of RMS BA against "
             f"RMS DTL (SWS <= SWS_pas) of the best positive-real admittance of degree n"
             + (" (and, 'active', of the best stable one)" if r.active else "")
             + f"; hypervolume in (BA/BA_pas, DTL/DTL_pas) against ({ref[0]:g}, {ref[1]:g}). Network fronts on the "
               "same BA grid; gap = relative BA excess over the limit of the network's degree at equal DTL; "
               f"'reach' = share of the network's points within {_pct(1e-3)} of it.", "",
             ]
    c = r.checks
    bound = "bound" in c
    head = ["front", "degree", "points", "hypervolume", "BA min (m/s^2)", "DTL min (N)", "J at BA_pas"] + \
        (["bound J", "vs bound"] if bound else []) + ["max gap", "mean gap", "reach", "largest gap at"]
    lines += table([[w["front"], w["degree"], w["points"], f"{w['hypervolume']:.5f}", cell(w["BA_min"], ".4f"),
                     cell(w["DTL_min"], ".1f"), cell(w["table2_J"], ".6f")]
                    + ([cell(w["bound_J"], ".6f"), cell(w["bound_rel"], "+.1e")] if bound else [])
                    + [_pct(w["max_gap"]), _pct(w["mean_gap"]),
                       "-" if w["reach"] is None else f"{100 * w['reach']:.0f}%", w["end"] or "-"] for w in rows(r)],
                   head)
    lines += ["", "Checks (tolerance " + f"{c['rtol']:g}" + "): "
              + "; ".join(f"{k.replace('_', ' ')} {'ok' if v['ok'] else 'FAILED'}" for k, v in c.items()
                          if isinstance(v, dict) and "ok" in v) + "."]
    failed = {k: {n: len(v) for n, v in c[k]["undominated"].items() if v}
              for k in ("nested", "networks_below", "active_below_passive") if k in c and not c[k]["ok"]}
    for k, v in failed.items():
        lines.append(f"{k.replace('_', ' ')}: points not dominated: " + ", ".join(f"{n}: {m}" for n, m in v.items()))
    if bound:
        lines.append(f"Table 2 points against the bound: largest relative difference "
                     f"{cell(max((abs(v) for v in c['bound']['rel_diff'].values() if v is not None), default=None), '.1e')}"
                     f" (tolerance {c['bound']['rtol']:g}); the bound's optimum seeded degrees "
                     f"{', '.join(str(n) for n in r.settings.get('bound_seeds', {})) or 'none'}.")
    lines.append(settings_text(r.settings))
    lines.append(f"{r.n_solved} solves ({r.n_resumed} resumed), {r.wall_s:.1f} s on {r.scheduler}"
                 + (f" (start-up {r.cluster_startup_s:.1f} s)" if r.cluster_startup_s else "")
                 + (": " + ", ".join(f"{k.replace('_', ' ')} {v:.0f} s" for k, v in r.stage_s.items())
                    if r.stage_s else "")
                 + ("" if r.load_avg is None else
                    f"; load average (1, 5, 15 min) at the start {_load(r.load_avg[0])}, at the end "
                    f"{_load(r.load_avg[1])}") + ".")
    for note in r.notes:
        lines.append(f"_{note}._")
    return "\n".join(lines)


def _load(v) -> str:
    return ", ".join(f"{x:.2f}" for x in v)


def settings_text(s: dict) -> str:
    """The run's settings in words.

    >>> settings_text({"max_degree": 2, "points": 8, "starts": 1, "anchor_starts": 2, "table2_starts": 4,
    ...                "active": False, "max_iter": 300, "seed": 0})
    'Degrees 0..2, 8 points of the shared BA grid, 1 random start per point and branch, 2 per anchor, 4 at the Table 2 point of a degree the bound does not seed; IPOPT at most 300 iterations per start, seed 0.'
    """
    k = s["starts"]
    return (f"Degrees 0..{s['max_degree']}, {s['points']} points of the shared BA grid, {k} random start"
            f"{'s' if k != 1 else ''} per point and branch"
            + (" (active fronts: only where the passive front has no point)" if s.get("active") else "")
            + f", {s['anchor_starts']} per anchor, {s.get('table2_starts', 0)} at the Table 2 point of a degree the "
              f"bound does not seed; IPOPT at most {s['max_iter']} iterations per start, seed {s['seed']}.")


def write_csv(path, r: LimitResult) -> Path:
    """One row per point of every front: front, degree, active, eps, RMS (SI), ratios, gap, origin."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["front", "degree", "active", "box", "eps_BA", "BA_m_s2", "SWS_m", "DTL_N", "BA_ratio",
                    "SWS_ratio", "DTL_ratio", "gap", "positive_real", "origin", "speed_m_s"])
        for f in r.fronts + r.active:
            for p in f.points:
                w.writerow(["limit", f.degree, f.active, "", p.eps_BA, p.rms["BA"], p.rms["SWS"], p.rms["DTL"],
                            p.ratios["BA"], p.ratios["SWS"], p.ratios["DTL"], "", p.positive_real, p.origin,
                            r.point.speed_m_s])
        for g in r.networks:
            for k, p in enumerate(g.front.points):
                w.writerow([g.network.name, g.network.reactive, False, g.network.box, p.eps_BA, p.rms["BA"],
                            p.rms["SWS"], p.rms["DTL"], p.ratios["BA"], p.ratios["SWS"], p.ratios["DTL"],
                            g.gaps[k] if k < len(g.gaps) else "", True, p.origin, r.point.speed_m_s])
    return path


#: the fronts figure's DTL axis ends at this multiple of DTL_pas (the least-BA ends rise far above)
DTL_AXIS = 1.3


def plot_fronts(path, r: LimitResult) -> Path:
    """The limit fronts as lines, the network fronts as markers, Z0 and Z0* marked."""
    import matplotlib  # heavy: only when a figure is drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 6.5))
    cmap = plt.get_cmap("viridis")
    n_max = max(1, len(r.fronts) - 1)
    colour = lambda n: cmap(0.9 * n / n_max)  # noqa: E731
    for f in r.fronts + r.active:
        if f.points:
            ax.plot([p.ba for p in f.points], [p.dtl for p in f.points], "--" if f.active else "-",
                    color=colour(f.degree), lw=1.8 if not f.active else 1.2,
                    label=f"limit n = {f.degree}{' active' if f.active else ''} (HV {f.hypervolume:.4f})")
    nine = [g for g in r.networks if g.network.source == "paper"]
    for g in r.networks:
        if g.front.points and g.network.source != "paper":
            wide = g.network.box == "wide"
            ax.plot([p.ba for p in g.front.points], [p.dtl for p in g.front.points], "o" if wide else "s", ms=5,
                    mfc=colour(min(g.network.reactive, n_max)) if wide else "none",
                    color=colour(min(g.network.reactive, n_max)),
                    label=f"{g.network.name} [{g.network.box}], K = {g.network.reactive}")
    shown = [g for g in nine if g.front.points]
    for k, g in enumerate(shown):
        ax.plot([p.ba for p in g.front.points], [p.dtl for p in g.front.points], "x", ms=5, color="0.45",
                label=f"the paper's nine, K = 4 ({', '.join(x.network.name for x in shown)})" if k == 0 else None)
    b = r.baseline_rms
    ax.plot(b["BA"], b["DTL"], "ks", ms=8, mfc="w", label="Z0 (baseline damper)")
    z = r.z0_star
    if z.get("rms"):
        ax.plot(z["rms"]["BA"], z["rms"]["DTL"], "k*", ms=13,
                label=f"Z0* (best damper, c = {z['damping_Ns_per_m']:.0f} N s/m)")
    ax.axvline(b["BA"], color="0.6", ls=":", lw=1)
    low = min([p.dtl for f in r.fronts + r.active for p in f.points] + [b["DTL"]])
    ax.set_ylim(0.97 * low, DTL_AXIS * b["DTL"])
    ax.set_xlabel("RMS body acceleration BA (m/s$^2$)")
    ax.set_ylabel("RMS dynamic tyre load DTL (N)")
    ax.set_title(f"Limit fronts of each McMillan degree (lines; markers: networks, filled wide box, open paper "
                 f"box), {r.point.speed_m_s:g} m/s, SWS <= SWS_pas\n(dotted: BA_pas; DTL axis cut at "
                 f"{DTL_AXIS:g} DTL_pas)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper right")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_gaps(path, r: LimitResult) -> Path:
    """Each network's relative BA gap at equal DTL to the limit front of its degree, along its front."""
    import matplotlib  # heavy: only when a figure is drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5.5))
    markers = "osD^v<>ph*"
    cmap = plt.get_cmap("tab10")
    k = 0
    for g in r.networks:
        pts = [(p.dtl, 100 * gap) for p, gap in zip(g.front.points, g.gaps) if gap is not None]
        if not pts:
            continue
        nine = g.network.source == "paper"
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ("--x" if nine else "-" + markers[k % len(markers)]),
                ms=4, lw=0.8 if nine else 1.2, color="0.6" if nine else cmap(k % 10),
                label=f"{g.network.name} [{g.network.box}], K = {g.network.reactive}")
        k += 0 if nine else 1
    ax.axhline(0.0, color="k", lw=1)
    ax.set_xlabel("RMS dynamic tyre load DTL (N)")
    ax.set_ylabel("BA above the limit front of degree K at equal DTL (%)")
    ax.set_title("Gap to the limit along the front (0: the network reaches the limit)", fontsize=10)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


#: the files :func:`write_outputs` writes (besides the checkpoints)
FILES = {"json": "limit.json", "csv": "limit.csv", "md": "limit.md", "fronts": "limit_fronts.png",
         "gaps": "limit_gaps.png"}


def write_outputs(r: LimitResult, out_dir) -> dict:
    """``limit.json``, ``limit.csv``, ``limit.md``, ``limit_fronts.png`` and ``limit_gaps.png`` in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"json": write_json(out / FILES["json"], r), "csv": write_csv(out / FILES["csv"], r),
             "md": out / FILES["md"], "png": [plot_fronts(out / FILES["fronts"], r), plot_gaps(out / FILES["gaps"], r)]}
    files["md"].write_text(markdown(r) + "\n")
    return {k: [str(p) for p in v] if isinstance(v, list) else str(v) for k, v in files.items()}


__all__ = ["FILES", "markdown", "plot_fronts", "plot_gaps", "rows", "settings_text", "write_csv", "write_outputs"]
