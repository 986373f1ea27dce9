"""The paper's Section 3.3 and 4 analyses, each a short composition returning plain JSON-able dicts.

Every function takes its inputs and an ``out_dir``, writes its PNG(s) and CSV there and
returns ``{..numbers.., "files": {...paths...}, "provenance": {...}}``; non-finite numbers
become None (strict JSON). Physics lives in :mod:`formulations` (``retuned`` for Z0*,
``responses`` for frequency responses, equivalent damping ratio, batched RMS and
common-road simulation); this module only composes and plots (matplotlib's
object-oriented ``Figure``, Agg canvas, no global pyplot state).

=========================  ==============================================================
function                   paper counterpart
=========================  ==============================================================
:func:`speed_sweep`        Tables 3-5 (Z0, Z0*, networks fixed at 20 m/s and re-optimised)
:func:`frequency_responses`  Fig. 7
:func:`equivalent_damping_ratio`  Eq. (18)-(23), Fig. 8
:func:`sensitivity_maps`   Table 6, Figs. 9-12
:func:`time_domain`        Figs. 5-6, Tables 4-5 (simulated RMS beside the H2 RMS)
:func:`motor_constant_study`  (not in the paper) how far k_t k_e limits the networks
=========================  ==============================================================

Budgets
-------
:data:`BUDGETS` holds the keyword arguments of each function for ``quick`` and ``full``.
Measured on the 2-core machine, one process, with the speed sweep over Z1, Z3, Z7 (and the
sensitivity maps run twice, at our optimum and at the paper's Table 2 values):

=========================  =========  =========
analysis                   quick (s)  full (s)
=========================  =========  =========
speed_sweep                  2.6        27
frequency_responses          0.8         1.4
equivalent_damping_ratio     0.6         1.0
sensitivity_maps (each)      2.5         3.0
time_domain                  1.4         8.1
motor_constant_study         7.6       283   (full: all nine networks, 15 constants)
total                       18         327
=========================  =========  =========

Optimisations go through an injectable ``solver(problem, x0=None, seed=0) -> Result``;
the default, :func:`default_solver`, is IPOPT multistart (``solvers.SOLVERS["multistart"]``,
in-process ``scheduler="sync"``, the warm start as the first start).
"""
from __future__ import annotations

import csv
import math
import sys
import time
from pathlib import Path

import numpy as np

from formulations import paper
from formulations import responses as resp
from formulations.simulate import simulate_many
from formulations.baseline import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.h2 import NotStable, evaluate
from formulations.networks import resolve
from formulations.quartercar import OUTPUTS, QuarterCar
from formulations.retuned import best_damper
from formulations.road import DEFAULT_NOISE_INTENSITY, Road
from formulations.vehicle import Vehicle
from solvers.result import jsonable

from .problems import table2_problem
from .runs import record

#: keyword arguments of each analysis for the two budgets (see the module notes)
BUDGETS = {
    "quick": {
        "speed_sweep": dict(speeds=(10.0, 20.0, 30.0), n_starts=4),
        "frequency_responses": dict(n_freq=200),
        "equivalent_damping_ratio": dict(n_freq=200),
        "sensitivity_maps": dict(n=21, n_r=41),
        "time_domain": dict(speeds=(10.0, 20.0, 30.0), duration_s=120.0, dt_s=2e-3),
        "motor_constant_study": dict(networks=("Z1", "Z3", "Z7"), n_constants=8, n_starts=3),
    },
    "full": {
        "speed_sweep": dict(speeds=(10.0, 15.0, 20.0, 25.0, 30.0), n_starts=16),
        "frequency_responses": dict(n_freq=800),
        "equivalent_damping_ratio": dict(n_freq=800),
        "sensitivity_maps": dict(n=41, n_r=101),
        "time_domain": dict(speeds=(10.0, 20.0, 30.0), duration_s=600.0, dt_s=1e-3),
        "motor_constant_study": dict(networks=tuple(f"Z{i}" for i in range(1, 10)), n_constants=15, n_starts=8),
    },
}
#: the paper's Tables 3-5 by speed
PAPER_BY_SPEED = {10.0: paper.TABLE4_10MS, 20.0: paper.TABLE3, 30.0: paper.TABLE5_30MS}
#: Table 6's pairs and the figure each belongs to
DEFAULT_PAIRS = (("C1", "C2"), ("L1", "L2"), ("C1", "L1"), ("C2", "L1"), ("R", "C1"), ("R", "L1"))
PAIR_FIGURE = {("C1", "C2"): "Fig. 9(a-c)", ("L1", "L2"): "Fig. 9(d-f)", ("C1", "L1"): "Fig. 10(a-c)",
               ("C2", "L1"): "Fig. 10(d-f)", ("R", "C1"): "Fig. 11(a-c)", ("R", "L1"): "Fig. 11(d-f)"}
UNITS = {"BA": "m/s²", "SWS": "m", "DTL": "N"}
#: |simulated - H2| within this many standard errors counts as agreement
AGREEMENT_SE = 3.0


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def _progress(iterable, progress, **kw):
    from tqdm import tqdm

    return tqdm(iterable, file=sys.stderr, disable=not progress, leave=False, **kw)


def _out(out_dir) -> Path:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return out


def _figure(rows, cols, w=4.2, h=3.2):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w * cols, h * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes


def _write_csv(path: Path, rows: list[dict]) -> str:
    keys: list = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})
    return str(path)


def _road(speed, noise_intensity) -> Road:
    return Road(speed_m_s=float(speed), noise_intensity=noise_intensity or DEFAULT_NOISE_INTENSITY)


def _rms(model, params, road, vehicle) -> dict | None:
    try:
        return {k: float(v) for k, v in evaluate(model, params, road, vehicle).as_dict().items()}
    except NotStable:
        return None


def _ratios(rms, base):
    return None if rms is None else {k: rms[k] / base[k] for k in OUTPUTS}


def _feasible(ratios) -> bool:
    return ratios is not None and all(ratios[k] <= 1.0 for k in OUTPUTS)


def default_solver(n_starts: int = 4, budget: int | None = None):
    """``solver(problem, x0=None, seed=0) -> Result``: IPOPT multistart, in process, x0 as first start."""
    from solvers import SOLVERS

    def solve(problem, x0=None, seed=0):
        return SOLVERS["multistart"](problem, x0=x0, budget=budget, seed=seed, n_starts=n_starts, scheduler="sync")

    solve.description = f"multistart(ipopt, n_starts={n_starts}, scheduler=sync, max_iter={budget or 'default'})"
    return solve


def _solver_name(solver) -> str:
    return getattr(solver, "description", getattr(solver, "__name__", repr(solver)))


def optimise(problem, solver, warm_starts=(), seed: int = 0) -> dict:
    """Best of ``solver`` runs from each warm start (one run from its default if none), as a run record.

    Warm start ``i`` runs with seed ``seed + i``; the record has ``starts`` (J, feasible per run).
    """
    warm = [None] if not len(warm_starts) else [np.clip(np.asarray(w, float), problem.lower, problem.upper)
                                                 for w in warm_starts]
    results = [solver(problem, x0=w, seed=seed + i) for i, w in enumerate(warm)]
    best = min(results, key=lambda r: (0, r.f) if r.feasible else (1, float(np.sum(np.maximum(
        np.nan_to_num(np.asarray(r.g, float), nan=np.inf), 0.0)))))
    rec = record(problem, best)
    rec.pop("history", None)
    rec["x"] = [float(v) for v in best.x]
    rec["starts"] = [{"J": r.f if r.feasible else None, "feasible": bool(r.feasible), "status": r.status}
                     for r in results]
    rec["solver"] = _solver_name(solver)
    return rec


def _x_of(problem, values: dict) -> np.ndarray:
    return np.array([math.log10(values[n]) for n in problem.table2.names])


def build_models(labels, optimised: dict, baseline_damping: float = DEFAULT_BASELINE_DAMPING_NS_PER_M,
                 z0_star_damping: float | None = None, road: Road = Road(), vehicle: Vehicle = Vehicle()) -> dict:
    """``{label: (QuarterCar, params)}`` for ``Z0``, ``Z0*`` and preset networks with ``optimised[label]`` values.

    Z0* is computed with :func:`formulations.retuned.best_damper` unless ``z0_star_damping`` is given.
    """
    models = {}
    for label in labels:
        if label == "Z0":
            models[label] = (QuarterCar(None), {"c": float(baseline_damping)})
        elif label == "Z0*":
            c = z0_star_damping or best_damper(road, vehicle, baseline_damping)["damping_Ns_per_m"]
            models[label] = (QuarterCar(None), {"c": float(c)})
        else:
            models[label] = (QuarterCar(resolve(label)), dict(optimised[label]))
    return models


def _model_provenance(models: dict) -> dict:
    return {label: {"netlist": None if m.network is None else m.network.text(), "values": dict(p)}
            for label, (m, p) in models.items()}


# ---------------------------------------------------------------------------------------------
# Tables 3-5: speed sweep
# ---------------------------------------------------------------------------------------------
def speed_sweep(optimised: dict | None = None, speeds=(10.0, 20.0, 30.0), out_dir="results/speed_sweep",
                networks=("Z7",), reference_speed: float = 20.0, reoptimise: bool = True,
                noise_intensity: float | None = None, baseline_damping: float | None = None,
                vehicle: Vehicle = Vehicle(), solver=None, n_starts: int = 4, seed: int = 0,
                progress: bool = True) -> dict:
    """Z0, Z0*, the networks optimised at ``reference_speed`` and re-optimised at each speed.

    Parameters
    ----------
    optimised
        ``{network: SI values}`` optimised at ``reference_speed`` (as the paper evaluates its
        Table 2 values at 10 and 30 m/s). None: optimise ``networks`` at ``reference_speed`` here.
    speeds
        Speeds in m/s; each has its own baseline Z0 (c_pas fixed) that the ratios refer to.
    reoptimise
        Also re-solve each network (warm-started from its reference values) and retune Z0* at each speed.
    solver
        ``solver(problem, x0=None, seed=0) -> Result``; default :func:`default_solver` (``n_starts``).

    Returns
    -------
    dict
        ``rows`` (one per speed and suspension: mode ``"fixed"`` = reference-speed design,
        ``"reoptimised"``; rms, ratios to Z0 at that speed, J, feasible, the paper's numbers where
        it has them), ``reference`` (the reference designs), ``files``, ``provenance``.
    """
    t_start = time.perf_counter()
    solver = solver or default_solver(n_starts)
    c_pas = float(baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M)
    speeds = tuple(float(s) for s in speeds)
    reference, runs = {}, {}
    if optimised is None:
        for net in _progress(networks, progress, desc=f"optimise at {reference_speed} m/s"):
            problem = table2_problem(net, reference_speed, noise_intensity, c_pas, vehicle)
            runs[(net, float(reference_speed))] = rec = optimise(problem, solver, seed=seed)
            reference[net] = rec["values"]
    else:
        reference = {k: dict(v) for k, v in optimised.items()}
    networks = tuple(reference)
    ref_road = _road(reference_speed, noise_intensity)
    z_star_ref = best_damper(ref_road, vehicle, c_pas)
    rows = []
    for speed in _progress(speeds, progress, desc="speeds"):
        road = _road(speed, noise_intensity)
        base = _rms(QuarterCar(None), {"c": c_pas}, road, vehicle)
        paper_rows = PAPER_BY_SPEED.get(speed, {})

        def add(label, mode, params, rms, extra=None):
            ratios = _ratios(rms, base)
            p = paper_rows.get(label)
            p_base = paper_rows.get("Z0")
            rows.append({
                "speed_m_s": speed, "suspension": label, "mode": mode, "values": params, "rms": rms,
                "ratios": ratios, "J": None if ratios is None else ratios["DTL"], "feasible": _feasible(ratios),
                "paper_rms": p, "paper_ratios": None if (p is None or p_base is None)
                else {k: p[k] / p_base[k] for k in OUTPUTS}, **(extra or {})})

        add("Z0", "fixed", {"c": c_pas}, base)
        add("Z0*", "fixed", {"c": z_star_ref["damping_Ns_per_m"]},
            _rms(QuarterCar(None), {"c": z_star_ref["damping_Ns_per_m"]}, road, vehicle),
            {"tuned_at_m_s": float(reference_speed)})
        if reoptimise:
            z = best_damper(road, vehicle, c_pas)
            add("Z0*", "reoptimised", {"c": z["damping_Ns_per_m"]}, z["rms"], {"tuned_at_m_s": speed})
        for net in networks:
            add(net, "fixed", reference[net], _rms(QuarterCar(resolve(net)), reference[net], road, vehicle),
                {"tuned_at_m_s": float(reference_speed)})
            if reoptimise:
                key = (net, speed)
                if key not in runs:
                    problem = table2_problem(net, speed, noise_intensity, c_pas, vehicle)
                    runs[key] = optimise(problem, solver, [_x_of(problem, reference[net])], seed)
                rec = runs[key]
                add(net, "reoptimised", rec["values"], rec["rms"],
                    {"tuned_at_m_s": speed, "solver_feasible": rec["feasible"], "starts": rec["starts"]})
    out = _out(out_dir)
    flat = []
    for r in rows:
        f = {k: r[k] for k in ("speed_m_s", "suspension", "mode", "tuned_at_m_s", "J", "feasible") if k in r}
        for k in OUTPUTS:
            f[k] = None if r["rms"] is None else r["rms"][k]
            f[f"{k}_ratio"] = None if r["ratios"] is None else r["ratios"][k]
            f[f"paper_{k}"] = None if r["paper_rms"] is None else r["paper_rms"][k]
        f["values"] = " ".join(f"{k}={v:.6g}" for k, v in (r["values"] or {}).items())
        flat.append(f)
    csv_path = _write_csv(out / "speed_sweep.csv", flat)
    png = out / "speed_sweep.png"
    fig, axes = _figure(1, 3)
    for i, k in enumerate(OUTPUTS):
        ax = axes[0, i]
        for label in dict.fromkeys((r["suspension"], r["mode"]) for r in rows):
            pts = [(r["speed_m_s"], r["ratios"][k]) for r in rows
                   if (r["suspension"], r["mode"]) == label and r["ratios"] is not None]
            if pts:
                ax.plot(*zip(*pts), "o-" if label[1] == "fixed" else "s--", label=f"{label[0]} ({label[1]})")
        for net in ("Z7",):
            pts = [(s, PAPER_BY_SPEED[s][net][k] / PAPER_BY_SPEED[s]["Z0"][k]) for s in speeds
                   if s in PAPER_BY_SPEED and net in PAPER_BY_SPEED[s]]
            if pts:
                ax.plot(*zip(*pts), "kx:", label=f"{net} (paper)")
        ax.axhline(1.0, color="gray", lw=0.8)
        ax.set_ylim(0.7, 1.1)
        off = sorted({r["suspension"] for r in rows if r["ratios"] is not None and not 0.7 <= r["ratios"][k] <= 1.1})
        if off:
            ax.text(0.02, 0.02, "off scale: " + ", ".join(off), transform=ax.transAxes, fontsize=7)
        ax.set_xlabel("speed (m/s)")
        ax.set_ylabel(f"{k} / {k} of Z0")
        ax.set_title(f"RMS {k} relative to Z0")
    axes[0, 0].legend(fontsize=7)
    fig.savefig(png, dpi=120)
    return jsonable({
        "rows": rows, "reference": reference, "z0_star_reference": z_star_ref,
        "wall_s": time.perf_counter() - t_start,
        "files": {"csv": csv_path, "png": str(png)},
        "provenance": {"networks": list(networks), "speeds_m_s": list(speeds), "reference_speed_m_s": reference_speed,
                       "noise_intensity": noise_intensity or DEFAULT_NOISE_INTENSITY,
                       "baseline_damping_Ns_per_m": c_pas, "motor_constant": vehicle.motor_constant,
                       "solver": _solver_name(solver), "seed": seed, "reoptimise": reoptimise,
                       "reference_values_from": "given" if optimised is not None else "optimised here"},
    })


# ---------------------------------------------------------------------------------------------
# Fig. 7: frequency responses
# ---------------------------------------------------------------------------------------------
def frequency_responses(models: dict | None = None, out_dir="results/frequency", f_min_hz: float = 0.1, f_max_hz: float = 50.0,
                        n_freq: int = 200, per: str = "road_displacement", speed_m_s: float = 20.0,
                        noise_intensity: float | None = None, vehicle: Vehicle = Vehicle(),
                        report_hz=(1.0, 2.0, 5.0, 10.0), optimised: dict | None = None,
                        labels=("Z0", "Z0*", "Z1", "Z3", "Z7"), baseline_damping: float | None = None) -> dict:
    """|H(j 2 pi f)| of BA, SWS, DTL for each ``{label: (QuarterCar, params)}``; one PNG, three log-log panels.

    ``models=None`` builds ``labels`` with :func:`build_models` from ``optimised`` (network values)
    and ``baseline_damping`` (Z0* retuned at ``speed_m_s``).

    ``per="road_displacement"`` (default): gain per metre of road displacement, BA in (m/s²)/m,
    SWS in m/m, DTL in N/m (speed-independent); ``per="white_noise"``: per unit of the road
    white noise w, including the road filter (see :mod:`formulations.responses`).

    Returns per label the peak gain and its frequency of each output, the gains at
    ``report_hz``, and the ratio of each gain to the first label's (Z0 by convention) there.
    """
    road = _road(speed_m_s, noise_intensity)
    if models is None:
        models = build_models(labels, optimised or {}, baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M,
                              road=road, vehicle=vehicle)
    f = np.logspace(math.log10(f_min_hz), math.log10(f_max_hz), int(n_freq))
    H = {label: {k: np.abs(v) for k, v in resp.frequency_response(m, p, f, road, vehicle, per).items()}
         for label, (m, p) in models.items()}
    at = {}
    for label, (m, p) in models.items():
        g = resp.frequency_response(m, p, list(report_hz), road, vehicle, per)
        at[label] = {k: {str(hz): float(abs(g[k][j])) for j, hz in enumerate(report_hz)} for k in OUTPUTS}
    first = next(iter(models))
    summary = {}
    for label, h in H.items():
        summary[label] = {k: {"peak_gain": float(h[k].max()), "peak_hz": float(f[int(np.argmax(h[k]))]),
                              "gain_at_hz": at[label][k],
                              "relative_to_" + first: {hz: at[label][k][hz] / at[first][k][hz] for hz in at[label][k]}}
                          for k in OUTPUTS}
    out = _out(out_dir)
    unit = {"road_displacement": {"BA": "(m/s²)/m", "SWS": "m/m", "DTL": "N/m"},
            "white_noise": {"BA": "(m/s²) per unit w", "SWS": "m per unit w", "DTL": "N per unit w"}}[per]
    fig, axes = _figure(1, 3)
    for i, k in enumerate(OUTPUTS):
        ax = axes[0, i]
        for label, h in H.items():
            ax.loglog(f, h[k], label=label, lw=1.2)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"|H_{k}| {unit[k]}")
        ax.set_title(f"{k} gain ({'per road displacement' if per == 'road_displacement' else 'per unit w'})")
        ax.grid(True, which="both", lw=0.3)
    axes[0, 0].legend(fontsize=8)
    png = out / "frequency_responses.png"
    fig.savefig(png, dpi=120)
    rows = [{"f_hz": float(fi), **{f"{label}_{k}": float(H[label][k][j]) for label in H for k in OUTPUTS}}
            for j, fi in enumerate(f)]
    csv_path = _write_csv(out / "frequency_responses.csv", rows)
    return jsonable({"summary": summary, "per": per, "units": unit,
                     "files": {"png": str(png), "csv": csv_path},
                     "provenance": {"models": _model_provenance(models), "speed_m_s": speed_m_s,
                                    "noise_intensity": road.noise_intensity, "motor_constant": vehicle.motor_constant,
                                    "f_hz": [f_min_hz, f_max_hz, int(n_freq)]}})


# ---------------------------------------------------------------------------------------------
# Eq. (18)-(23), Fig. 8: equivalent damping ratio
# ---------------------------------------------------------------------------------------------
#: what the text of Section 4.2 reads off Fig. 8 (at the Table 2 values)
FIG8_CLAIMS = {
    "Z7": "stays around 0.2 after 2 Hz",
    "Z1": "maximum near 0.9 Hz, then falls towards 0.17",
    "Z3": "0.13 already at 0.1 Hz and rising; above Z7 from 12 Hz",
}


def equivalent_damping_ratio(values: dict, networks=("Z1", "Z3", "Z7"), out_dir="results/damping_ratio",
                             f_min_hz: float = 0.1, f_max_hz: float = 50.0, n_freq: int = 200,
                             vehicle: Vehicle = Vehicle(), dampers: dict | None = None,
                             report_hz=(0.1, 0.9, 2.0, 12.0, 50.0)) -> dict:
    """zeta_e(f) = |k_t k_e Y(j 2 pi f)| / (2 sqrt(k_s m_s)) at our ``values`` and at the paper's Table 2 values.

    ``values`` is ``{network: SI values}`` (ours); ``dampers`` optional ``{label: c}`` drawn as the
    constant zeta of Eq. (18) (e.g. Z0 and Z0*). Also evaluates the paper's printed forms at
    its own values (Eq. (20)/(21) as printed, i.e. k |Z_e|; Eq. (22) as printed) and records
    the symbolic check of Eq. (19)-(22) (:func:`formulations.responses.printed_eq22_check`).
    """
    f = np.logspace(math.log10(f_min_hz), math.log10(f_max_hz), int(n_freq))
    k = vehicle.motor_constant
    ours = {n: resp.equivalent_damping_ratio(resolve(n), values[n], f, vehicle) for n in networks if n in values}
    theirs = {n: resp.equivalent_damping_ratio(resolve(n), paper.TABLE2_SI[n], f, vehicle) for n in networks}
    crit = resp.critical_damping(vehicle)
    printed_forms = {n: {form: resp.printed_T_modulus(n, paper.TABLE2_SI[n], report_hz, k, form) / crit
                         for form in ("eq21", "eq22", "admittance")} for n in networks}
    printed_paper_units = {n: resp.printed_T_modulus(n, paper.TABLE2_mF_mH[n], report_hz, k, "eq21") / crit
                           for n in networks}
    zeta_dampers = {label: resp.damper_damping_ratio(c, vehicle) for label, c in (dampers or {}).items()}

    def at(curves):
        return {n: {str(hz): float(resp.equivalent_damping_ratio(resolve(n), src, [hz], vehicle)[0])
                    for hz in report_hz} for n, src in curves.items()}

    out = _out(out_dir)
    fig, axes = _figure(1, 2, w=5.0)
    for ax, curves, title in ((axes[0, 0], ours, "our optimised values"),
                              (axes[0, 1], theirs, "paper's Table 2 values")):
        for n, z in curves.items():
            ax.loglog(f, z, label=n)
        for label, z in zeta_dampers.items():
            ax.axhline(z, ls="--", lw=0.9, color="gray")
            ax.text(f[0], z, f" {label} ζ={z:.3f}", fontsize=7, va="bottom")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("ζ_e = |k_t k_e Y(j2πf)| / 2√(k_s m_s)")
        ax.set_title(title)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    png = out / "equivalent_damping_ratio.png"
    fig.savefig(png, dpi=120)
    rows = [{"f_hz": float(fi), **{f"ours_{n}": float(z[j]) for n, z in ours.items()},
             **{f"paper_values_{n}": float(z[j]) for n, z in theirs.items()}} for j, fi in enumerate(f)]
    csv_path = _write_csv(out / "equivalent_damping_ratio.csv", rows)
    check = resp.printed_eq22_check()
    return jsonable({
        "ours_at_hz": at({n: values[n] for n in ours}),
        "paper_values_at_hz": at({n: paper.TABLE2_SI[n] for n in networks}),
        "ours_range": {n: [float(z.min()), float(z.max())] for n, z in ours.items()},
        "paper_values_range": {n: [float(z.min()), float(z.max())] for n, z in theirs.items()},
        "printed_forms_at_paper_values": {n: {form: dict(zip(map(str, report_hz), v.tolist()))
                                              for form, v in d.items()} for n, d in printed_forms.items()},
        "printed_eq21_in_paper_units_mF_mH": {n: dict(zip(map(str, report_hz), v.tolist()))
                                              for n, v in printed_paper_units.items()},
        "dampers": zeta_dampers, "fig8_claims": FIG8_CLAIMS,
        "eq22_check": check, "findings": check["findings"],
        "files": {"png": str(png), "csv": csv_path},
        "provenance": {"networks": list(networks), "values": values, "paper_values": {n: paper.TABLE2_SI[n] for n in networks},
                       "motor_constant": k, "critical_damping_Ns_per_m": crit, "f_hz": [f_min_hz, f_max_hz, int(n_freq)]},
    })


# ---------------------------------------------------------------------------------------------
# Table 6, Figs. 9-12: sensitivity maps
# ---------------------------------------------------------------------------------------------
def _trend(x, y) -> str:
    y = np.asarray(y, float)
    ok = np.isfinite(y)
    if ok.sum() < 3:
        return "undefined"
    x, y = np.asarray(x, float)[ok], y[ok]
    rel = (y.max() - y.min()) / abs(np.median(y))
    if rel < 1e-3:
        return f"flat (range {rel:.1e} relative)"
    i = int(np.argmin(y))
    j = int(np.argmax(y))
    d = np.diff(y)
    if np.all(d >= 0):
        return f"increasing ({rel:.2%} range)"
    if np.all(d <= 0):
        return f"decreasing ({rel:.2%} range)"
    if 0 < i < len(y) - 1:
        return f"minimum inside at {x[i]:.4g} ({rel:.2%} range)"
    if 0 < j < len(y) - 1:
        return f"maximum inside at {x[j]:.4g} ({rel:.2%} range)"
    return f"non-monotone ({rel:.2%} range)"


def sensitivity_maps(values: dict, network: str = "Z7", out_dir="results/sensitivity", pairs=DEFAULT_PAIRS,
                     span: float = 0.5, n: int = 15, n_r: int = 31, speed_m_s: float = 20.0,
                     noise_intensity: float | None = None, baseline_damping: float | None = None,
                     vehicle: Vehicle = Vehicle(), parallelization: str = "serial", progress: bool = True) -> dict:
    """BA, SWS, DTL RMS on n x n grids of element pairs, each over (1 -/+ span) x its value (Table 6).

    ``values`` are the centre (our optimum, or ``paper.TABLE2_SI["Z7"]`` for the paper's own
    Table 6 box); the other elements stay at the centre. Every grid is one batched evaluation
    (:func:`formulations.responses.batch_rms`: CasADi ``Function.map`` over the grid columns +
    batched eigenvalue stability test); unstable points are NaN (grey in the maps). Plus a 1-D
    sweep of R over the same span (Fig. 12). Reports evaluations per second, the trend of each
    output along each axis through the centre, and the relative range over each map.
    """
    road = _road(speed_m_s, noise_intensity)
    c_pas = float(baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M)
    model = QuarterCar(resolve(network))
    names = model.parameter_names
    centre = np.array([float(values[k]) for k in names])
    base = _rms(QuarterCar(None), {"c": c_pas}, road, vehicle)
    centre_rms = _rms(model, dict(zip(names, centre)), road, vehicle)
    axis = np.linspace(1 - span, 1 + span, int(n))
    out = _out(out_dir)
    results, flat, n_evals, t_eval = {}, [], 0, 0.0
    resp.batch_rms(model, centre[:, None], road, vehicle)     # build the mapped functions outside the timing
    for a, b in _progress(pairs, progress, desc="sensitivity maps"):
        ia, ib = names.index(a), names.index(b)
        A, Bm = np.meshgrid(axis * centre[ia], axis * centre[ib], indexing="xy")   # rows: b, columns: a
        P = np.repeat(centre[:, None], A.size, axis=1)
        P[ia], P[ib] = A.ravel(), Bm.ravel()
        res = resp.batch_rms(model, P, road, vehicle, parallelization)
        n_evals += A.size
        t_eval += res["total_s"]
        grids = {k: res["rms"][:, i].reshape(A.shape) for i, k in enumerate(OUTPUTS)}
        mid = len(axis) // 2
        results[f"{a}-{b}"] = {
            "figure": PAIR_FIGURE.get((a, b), ""),
            "axis_a": (axis * centre[ia]).tolist(), "axis_b": (axis * centre[ib]).tolist(),
            "unstable_points": int(res["n_unstable"]), "fallback_points": int(res["n_fallback"]),
            "range": {k: [float(np.nanmin(g)), float(np.nanmax(g))] if np.isfinite(g).any() else None
                      for k, g in grids.items()},
            "relative_range": {k: float((np.nanmax(g) - np.nanmin(g)) / np.nanmedian(g)) if np.isfinite(g).any()
                               else None for k, g in grids.items()},
            "trend_along_" + a: {k: _trend(axis * centre[ia], g[mid, :]) for k, g in grids.items()},
            "trend_along_" + b: {k: _trend(axis * centre[ib], g[:, mid]) for k, g in grids.items()},
            "feasible_fraction": float(np.mean(np.all([grids[k] <= base[k] for k in OUTPUTS], axis=0))),
        }
        for j in range(A.size):
            flat.append({"pair": f"{a}-{b}", a: float(A.flat[j]), b: float(Bm.flat[j]),
                         **{k: float(grids[k].flat[j]) for k in OUTPUTS}})
        fig, axes = _figure(1, 3)
        for i, k in enumerate(OUTPUTS):
            ax = axes[0, i]
            ax.set_facecolor("0.75")
            g = np.ma.masked_invalid(grids[k])
            lo, hi = (np.nanmin(grids[k]), np.nanmax(grids[k])) if g.count() else (np.nan, np.nan)
            if g.count() >= 4 and hi > lo:
                if hi > 10 * lo > 0:           # wide range: log-spaced levels
                    from matplotlib.colors import LogNorm

                    cs = ax.contourf(A, Bm, g, levels=np.geomspace(lo, hi, 16), norm=LogNorm(lo, hi), cmap="viridis")
                else:
                    cs = ax.contourf(A, Bm, g, levels=15, cmap="viridis")
                fig.colorbar(cs, ax=ax, label=f"RMS {k} ({UNITS[k]})")
            elif g.count():
                ax.pcolormesh(A, Bm, g, cmap="viridis", shading="auto")
            ax.plot(centre[ia], centre[ib], "r+", ms=10)
            ax.set_xlabel(f"{a} (SI)")
            ax.set_ylabel(f"{b} (SI)")
            ax.set_title(f"{k}: {a}-{b} {PAIR_FIGURE.get((a, b), '')}  (grey = unstable)", fontsize=8)
        png = out / f"sensitivity_{a}_{b}.png"
        fig.savefig(png, dpi=110)
        results[f"{a}-{b}"]["png"] = str(png)
    # Fig. 12: R alone
    ir = names.index("R")
    r_axis = np.linspace(1 - span, 1 + span, int(n_r)) * centre[ir]
    P = np.repeat(centre[:, None], len(r_axis), axis=1)
    P[ir] = r_axis
    res = resp.batch_rms(model, P, road, vehicle, parallelization)
    n_evals += len(r_axis)
    t_eval += res["total_s"]
    fig, axes = _figure(1, 3)
    for i, k in enumerate(OUTPUTS):
        axes[0, i].plot(r_axis, res["rms"][:, i], "-")
        axes[0, i].axvline(centre[ir], color="r", lw=0.8)
        axes[0, i].set_xlabel("R (ohm)")
        axes[0, i].set_ylabel(f"RMS {k} ({UNITS[k]})")
        axes[0, i].set_title(f"{k} against R (Fig. 12)")
    png_r = out / "sensitivity_R.png"
    fig.savefig(png_r, dpi=110)
    for j, r in enumerate(r_axis):
        flat.append({"pair": "R", "R": float(r), **{k: float(res["rms"][j, i]) for i, k in enumerate(OUTPUTS)}})
    csv_path = _write_csv(out / "sensitivity.csv", flat)
    # throughput against the point-by-point numpy path on a sample
    sample = P[:, :: max(1, len(r_axis) // 10)]
    t0 = time.perf_counter()
    for col in sample.T:
        _rms(model, dict(zip(names, col)), road, vehicle)
    serial_rate = sample.shape[1] / (time.perf_counter() - t0)
    return jsonable({
        "maps": results,
        "R_sweep": {"R_ohm": r_axis.tolist(), **{k: res["rms"][:, i].tolist() for i, k in enumerate(OUTPUTS)},
                    "trend": {k: _trend(r_axis, res["rms"][:, i]) for i, k in enumerate(OUTPUTS)},
                    "unstable_points": int(res["n_unstable"])},
        "centre_rms": centre_rms, "baseline_rms": base,
        "throughput": {"evaluations": n_evals, "batched_s": t_eval, "batched_evals_per_s": n_evals / t_eval,
                       "serial_numpy_evals_per_s": serial_rate, "speedup": n_evals / t_eval / serial_rate},
        "files": {"csv": csv_path, "png": [r["png"] for r in results.values()] + [str(png_r)]},
        "provenance": {"network": network, "values": dict(zip(names, centre.tolist())), "span": span,
                       "grid": [int(n), int(n)], "n_r": int(n_r), "speed_m_s": speed_m_s,
                       "noise_intensity": road.noise_intensity, "baseline_damping_Ns_per_m": c_pas,
                       "motor_constant": vehicle.motor_constant, "parallelization": parallelization},
    })


# ---------------------------------------------------------------------------------------------
# Figs. 5-6, Tables 4-5: time domain
# ---------------------------------------------------------------------------------------------
def time_domain(models: dict | None = None, speeds=(10.0, 20.0, 30.0), out_dir="results/time_domain", duration_s: float = 120.0,
                dt_s: float = 2e-3, seed: int = 0, noise_intensity: float | None = None,
                vehicle: Vehicle = Vehicle(), plot_window_s: float = 10.0, batches: int = 20,
                progress: bool = True, optimised: dict | None = None, labels=("Z0", "Z0*", "Z7"),
                baseline_damping: float | None = None) -> dict:
    """Seeded road realisation per speed, all ``models`` on that same road; simulated RMS beside the H2 RMS.

    ``models=None`` builds ``labels`` with :func:`build_models` from ``optimised`` and
    ``baseline_damping`` (Z0* retuned at 20 m/s). The designs stay fixed across speeds.

    Speed ``i`` uses seed ``seed + i``. Each simulation starts from the stationary
    distribution and is discretised exactly (:func:`formulations.simulate.simulate_many`),
    so the simulated RMS differs from the H2 RMS by sampling error only: ``standard_error`` is
    the batch-means standard error (``batches`` batches), ``z`` = (simulated - H2) / standard error,
    and ``agrees`` means |z| <= :data:`AGREEMENT_SE`.
    """
    out = _out(out_dir)
    if models is None:
        models = build_models(labels, optimised or {}, baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M,
                              road=_road(20.0, noise_intensity), vehicle=vehicle)
    labels = list(models)
    per_speed, files = {}, []
    for i, speed in enumerate(_progress(speeds, progress, desc="time domain")):
        road = _road(speed, noise_intensity)
        t0 = time.perf_counter()
        sims = simulate_many([models[k] for k in labels], road, vehicle, duration_s, dt_s, seed + i)
        t, road_m = sims[0].time_s, sims[0].road_m
        wall = time.perf_counter() - t0
        rows = {}
        for label, sim in zip(labels, sims):
            m, p = models[label]
            h2v = _rms(m, p, road, vehicle)
            srms, se = sim.rms(), sim.rms_standard_error(batches)
            z = {k: (srms[k] - h2v[k]) / se[k] for k in OUTPUTS}
            rows[label] = {"simulated_rms": srms, "h2_rms": h2v, "standard_error": se, "z": z,
                           "agrees": bool(all(abs(v) <= AGREEMENT_SE for v in z.values()))}
        road_check = {"simulated_rms_m": float(np.sqrt(np.mean(road_m ** 2))),
                      "stationary_rms_m": math.sqrt(road.displacement_variance_m2)}
        per_speed[str(float(speed))] = {"models": rows, "seed": seed + i, "road": road_check, "sim_wall_s": wall,
                                        "paper": PAPER_BY_SPEED.get(float(speed))}
        w = t <= plot_window_s
        fig, axes = _figure(4, 1, w=8.0, h=2.0)
        axes[0, 0].plot(t[w], road_m[w] * 1e3, "k", lw=0.8)
        axes[0, 0].set_ylabel("road z_r (mm)")
        for j, k in enumerate(OUTPUTS):
            ax = axes[j + 1, 0]
            for label, sim in zip(labels, sims):
                ax.plot(t[w], sim.outputs[k][w], lw=0.7, label=f"{label} (RMS {rows[label]['simulated_rms'][k]:.4g})")
            ax.set_ylabel(f"{k} ({UNITS[k]})")
            ax.legend(fontsize=7, loc="upper right")
        axes[3, 0].set_xlabel("time (s)")
        axes[0, 0].set_title(f"{speed:g} m/s, seed {seed + i}, first {plot_window_s:g} s of {duration_s:g} s")
        png = out / f"time_domain_{speed:g}ms.png"
        fig.savefig(png, dpi=110)
        files.append(str(png))
    flat = [{"speed_m_s": float(s), "suspension": label, "output": k,
             "simulated": r["simulated_rms"][k], "h2": r["h2_rms"][k], "standard_error": r["standard_error"][k],
             "z": r["z"][k]} for s, d in per_speed.items() for label, r in d["models"].items() for k in OUTPUTS]
    csv_path = _write_csv(out / "time_domain.csv", flat)
    return jsonable({
        "speeds": per_speed, "all_agree": all(r["agrees"] for d in per_speed.values() for r in d["models"].values()),
        "max_abs_z": max(abs(v) for d in per_speed.values() for r in d["models"].values() for v in r["z"].values()),
        "files": {"png": files, "csv": csv_path},
        "provenance": {"models": _model_provenance(models), "speeds_m_s": list(speeds), "duration_s": duration_s,
                       "dt_s": dt_s, "seed": seed, "noise_intensity": noise_intensity or DEFAULT_NOISE_INTENSITY,
                       "motor_constant": vehicle.motor_constant, "batches": batches,
                       "agreement_rule": f"|simulated - H2| <= {AGREEMENT_SE} standard errors"},
    })


# ---------------------------------------------------------------------------------------------
# motor constant study
# ---------------------------------------------------------------------------------------------
def default_constants(n: int = 8, top: float = 1e4) -> list[float]:
    """``n`` log-spaced k_t k_e from Table 1's 0.9801 to ``top``."""
    return np.logspace(math.log10(Vehicle().motor_constant), math.log10(top), int(n)).tolist()


def _rescale(problem, x, k_old, k_new):
    """log10 values that realise the same mechanical network at motor constant k_new."""
    d = math.log10(k_new / k_old)
    sign = np.array([-1.0 if n[0] == "C" else 1.0 for n in problem.table2.names])
    return np.asarray(x, float) + sign * d


def crossing(constants, ratios, level: float):
    """First k where ``ratios`` falls to ``level`` or below, or the string "not reached".

    Log-linear interpolation between the last point above the level and the first at or below;
    where the point before that first one has no ratio (infeasible), the crossing is only
    bracketed: ``motor_constant`` is then the first point and ``bracket`` the interval.
    """
    for i, (k, r) in enumerate(zip(constants, ratios)):
        ok = r is not None and math.isfinite(r)
        if ok and r <= level:
            if i == 0:
                return {"motor_constant": float(k), "interpolated": False, "bracket": None,
                        "note": "already at the first constant"}
            k0, r0 = constants[i - 1], ratios[i - 1]
            if r0 is not None and math.isfinite(r0):
                t = (r0 - level) / (r0 - r)
                return {"motor_constant": float(10 ** (math.log10(k0) + t * (math.log10(k) - math.log10(k0)))),
                        "interpolated": True, "bracket": [float(k0), float(k)], "note": ""}
            return {"motor_constant": float(k), "interpolated": False, "bracket": [float(k0), float(k)],
                    "note": "previous constant infeasible: crossing lies in the bracket"}
    return "not reached"


def motor_constant_study(networks=("Z1", "Z3", "Z7"), constants=None, out_dir="results/motor_constant",
                         n_constants: int = 8, speed_m_s: float = 20.0, noise_intensity: float | None = None,
                         baseline_damping: float | None = None, solver=None, n_starts: int = 3, seed: int = 0,
                         margins=(0.05, 0.10), passes: int = 2, progress: bool = True) -> dict:
    """Best J of each network as k_t k_e grows from 0.98 to 1e4, against Z0* (which does not depend on it).

    With k_t k_e = 0.98 and C <= 0.8 F a capacitor is an inerter of at most 0.78 kg; R and L
    map to dampers k/R and springs k/L. Each (network, k) is re-optimised with ``solver``
    warm-started from the previous k's optimum twice (constant ``i`` uses seeds ``seed + 1000 i``
    onwards, so each k also gets fresh multistart points): as is and rescaled to realise the same
    mechanical network at the new k (R, L times k_new/k_old, C divided by it); with
    ``passes=2`` a backward pass then re-solves each k from the next k's optimum (rescaled) and
    keeps the better, so a local optimum found at one k is tried at its neighbours both ways.
    ``margins``: report the k at which a network's DTL is ``margin`` below Z0*'s
    (J_net <= (1 - margin) J_Z0*), by log-linear interpolation between the last point above and
    the first at or below the level (:func:`crossing`).
    """
    t_start = time.perf_counter()
    solver = solver or default_solver(n_starts)
    constants = [float(k) for k in (constants if constants is not None else default_constants(n_constants))]
    c_pas = float(baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M)
    road = _road(speed_m_s, noise_intensity)
    z_star = best_damper(road, Vehicle(), c_pas)
    J_star = z_star["J"]
    curves = {}

    def point(k, rec, pass_name):
        J = rec["J"] if rec["feasible"] else None
        return {"motor_constant": k, "J": J, "feasible": rec["feasible"], "values": rec["values"],
                "rms": rec["rms"], "violation": rec["violation"], "starts": rec["starts"],
                "ratio_to_z0_star": None if J is None else J / J_star, "max_inerter_kg": 0.8 * k,
                "found_in": pass_name, "x": rec["x"]}

    def better(new, old):
        if new["feasible"] != old["feasible"]:
            return new["feasible"]
        if new["feasible"]:
            return new["J"] < old["J"] - 1e-9
        return (new["violation"] or math.inf) < (old["violation"] or math.inf)

    for net in _progress(networks, progress, desc="networks"):
        problems = [table2_problem(net, speed_m_s, noise_intensity, c_pas, Vehicle().with_motor_constant(k))
                    for k in constants]
        pts = []
        for i, k in enumerate(_progress(constants, progress, desc=f"{net} forward")):
            warm = [] if i == 0 else [pts[-1]["x"], _rescale(problems[i], pts[-1]["x"], constants[i - 1], k)]
            pts.append(point(k, optimise(problems[i], solver, warm, seed + 1000 * i), "forward"))
        if passes > 1:                      # backward: warm-start each k from the next k's optimum
            for i in _progress(range(len(constants) - 2, -1, -1), progress, desc=f"{net} backward"):
                nxt = pts[i + 1]
                if not nxt["feasible"]:
                    continue
                warm = [_rescale(problems[i], nxt["x"], constants[i + 1], constants[i])]
                cand = point(constants[i], optimise(problems[i], solver, warm, seed + 1000 * i + 500), "backward")
                if better(cand, pts[i]):
                    pts[i] = cand
        for p in pts:
            p.pop("x")
        ratios = [p["ratio_to_z0_star"] for p in pts]
        curves[net] = {"points": pts,
                       "beats_z0_star_by": {f"{int(round(m * 100))}%": crossing(constants, ratios, 1 - m)
                                            for m in margins},
                       "best_J": min((p["J"] for p in pts if p["J"] is not None), default=None)}
    out = _out(out_dir)
    fig, axes = _figure(1, 2, w=5.0)
    for net, c in curves.items():
        ks = [p["motor_constant"] for p in c["points"]]
        axes[0, 0].semilogx(ks, [np.nan if p["J"] is None else p["J"] for p in c["points"]], "o-", label=net)
        axes[0, 1].semilogx(ks, [np.nan if p["ratio_to_z0_star"] is None else p["ratio_to_z0_star"]
                                 for p in c["points"]], "o-", label=net)
    axes[0, 0].axhline(J_star, color="k", ls="--", label=f"Z0* (J={J_star:.4f})")
    axes[0, 0].axhline(1.0, color="gray", lw=0.8)
    for m in margins:
        axes[0, 1].axhline(1 - m, color="gray", ls=":", lw=0.8)
    axes[0, 1].axhline(1.0, color="k", ls="--", lw=0.8)
    axes[0, 0].set_ylabel("best J = DTL / DTL(Z0)")
    axes[0, 1].set_ylabel("J / J(Z0*) = DTL / DTL(Z0*)")
    for ax in axes[0]:
        ax.set_xlabel("motor constant k_t k_e (N s/m per S)")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", lw=0.3)
    axes[0, 0].set_title("best achievable J (infeasible points omitted)")
    axes[0, 1].set_title("against the retuned damper Z0*")
    png = out / "motor_constant.png"
    fig.savefig(png, dpi=120)
    flat = [{"network": net, "motor_constant": p["motor_constant"], "J": p["J"], "feasible": p["feasible"],
             "ratio_to_z0_star": p["ratio_to_z0_star"], "violation": p["violation"],
             "values": " ".join(f"{a}={v:.6g}" for a, v in (p["values"] or {}).items())}
            for net, c in curves.items() for p in c["points"]]
    csv_path = _write_csv(out / "motor_constant.csv", flat)
    return jsonable({
        "constants": constants, "z0_star": {"damping_Ns_per_m": z_star["damping_Ns_per_m"], "J": J_star,
                                            "rms": z_star["rms"]},
        "networks": curves, "wall_s": time.perf_counter() - t_start,
        "files": {"png": str(png), "csv": csv_path},
        "provenance": {"networks": list(networks), "speed_m_s": speed_m_s, "noise_intensity": road.noise_intensity,
                       "baseline_damping_Ns_per_m": c_pas, "solver": _solver_name(solver), "seed": seed,
                       "warm_start": "previous optimum as is and rescaled to the same mechanical network",
                       "passes": passes,
                       "margins": list(margins)},
    })


__all__ = ["BUDGETS", "speed_sweep", "frequency_responses", "equivalent_damping_ratio", "sensitivity_maps",
           "time_domain", "motor_constant_study", "build_models", "default_solver", "optimise",
           "default_constants", "crossing"]
