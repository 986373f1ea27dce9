"""``hmdv calibrate``: fit c_pas and the noise intensity to the paper's Z0 rows."""
from __future__ import annotations

from formulations.paper.calibration import calibrate
from formulations.model.quartercar import OUTPUTS
from studies.options import emit
from studies.options import positive_float


def register(sub):
    p = sub.add_parser("calibrate", help="fit the baseline damper c_pas and noise intensity q to the paper's Z0",
                       description="Least-squares fit (log residuals) of c_pas and q to the Z0 rows of "
                                   "Tables 3, 4 and 5 of the paper.")
    p.add_argument("--noise-intensity", type=positive_float, default=None, metavar="Q",
                   help="hold q fixed at this value and fit c_pas only")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    cal = calibrate(noise_intensity=args.noise_intensity)
    payload = {"damping_Ns_per_m": cal.damping_Ns_per_m, "noise_intensity": cal.noise_intensity,
               "rows": [{k: r[k] for k in ("speed_m_s", "paper", "model")} for r in cal.rows]}
    lines = [f"c_pas = {cal.damping_Ns_per_m:.2f} N s/m, q = {cal.noise_intensity:.4f}"
             f"{' (held)' if args.noise_intensity else ' (fitted)'}; sum of squared log residuals {cal.cost:.4g}",
             "", "| speed (m/s) | output | paper | model | residual |", "|---|---|---|---|---|"]
    for r in cal.rows:
        for k in OUTPUTS:
            lines.append(f"| {r['speed_m_s']:g} | {k} | {r['paper'][k]:.5g} | {r['model'][k]:.5g} | "
                         f"{r['residual_pct'][k]:+.2f}% |")
    emit(args, payload, "\n".join(lines))
    return 0
