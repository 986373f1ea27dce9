"""Shared pieces of the analyses: the budgets, paper tables by speed, units and helpers.

Output helpers (directories, Agg figures, CSV), road and RMS shorthands, the injectable
solver (:func:`default_solver`, :func:`optimise`) and :func:`build_models`.
"""
from __future__ import annotations

import csv
import math
import sys
from pathlib import Path

import numpy as np

from formulations.paper import data as paper
from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.h2.lyapunov import NotStable, evaluate
from formulations.paper.presets import resolve
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.problems.retuned import best_damper
from formulations.defaults import DEFAULT_NOISE_INTENSITY
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle

from ..runs import record


#: keyword arguments of each analysis for the two budgets (see the notes of :mod:`studies.analyses`)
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
UNITS = {"BA": "m/s²", "SWS": "m", "DTL": "N"}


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

    Z0* is computed with :func:`formulations.problems.retuned.best_damper` unless ``z0_star_damping`` is given.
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
