"""Report sections of the Section-4 analyses (one formatter per analysis, in a registry)."""
from __future__ import annotations

from .common import figures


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


ANALYSES = (
    ("speed_sweep", "Speed sweep (Tables 4 and 5)", _fmt_speed_sweep),
    ("frequency_responses", "Frequency responses (Fig. 7)", _fmt_frequency_responses),
    ("equivalent_damping_ratio", "Equivalent damping ratio (Fig. 8, Eq. 18-23)", None),
    ("sensitivity_maps", "Sensitivity maps around our Z7 optimum (Figs. 9-12)", _fmt_sensitivity_maps),
    ("sensitivity_maps_paper_box", "Sensitivity maps over the paper's Table 6 box", _fmt_sensitivity_maps),
    ("time_domain", "Time-domain responses (Figs. 5 and 6)", _fmt_time_domain),
)


def analyses_section(section) -> str:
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
        lines += [""] + figures(a.get("files"))
    return "\n".join(lines)
