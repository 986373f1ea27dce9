"""Shared pieces of the analyses: the budgets, paper tables by speed, units and helpers.

Output helpers (directories, Agg figures, CSV), RMS and provenance shorthands at an
:class:`~formulations.operating_point.OperatingPoint`, the injectable solver
(:func:`default_solver`, :func:`optimise` and its typed :class:`Optimum`) and :func:`build_models`.
"""
from __future__ import annotations

import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from formulations.h2.lyapunov import NotStable, evaluate
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.operating_point import OperatingPoint
from formulations.paper import data as paper
from formulations.paper.presets import resolve
from formulations.problems.retuned import best_damper
from solvers import SOLVERS

from ..files import atomic_open
from ..runs import record

#: the speeds of the paper's Tables 4, 3 and 5, m/s
PAPER_SPEEDS_M_S = tuple(paper.TABLES_BY_SPEED_M_S)
#: the paper's Tables 3-5 by speed
PAPER_BY_SPEED = paper.TABLES_BY_SPEED_M_S
UNITS = {"BA": "m/s²", "SWS": "m", "DTL": "N"}

#: keyword arguments of each analysis for the two budgets (see the notes of :mod:`studies.analyses`)
BUDGETS = {
    "quick": {
        "speed_sweep": dict(speeds=PAPER_SPEEDS_M_S, n_starts=2),
        "frequency_responses": dict(n_freq=200),
        "equivalent_damping_ratio": dict(n_freq=200),
        "sensitivity_maps": dict(n=15, n_r=31),
        "time_domain": dict(speeds=PAPER_SPEEDS_M_S, duration_s=120.0, dt_s=2e-3),
    },
    "full": {
        "speed_sweep": dict(speeds=(10.0, 15.0, 20.0, 25.0, 30.0), n_starts=16),
        "frequency_responses": dict(n_freq=800),
        "equivalent_damping_ratio": dict(n_freq=800),
        "sensitivity_maps": dict(n=41, n_r=101),
        "time_domain": dict(speeds=PAPER_SPEEDS_M_S, duration_s=600.0, dt_s=1e-3),
    },
}


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def _progress(iterable, progress, **kw):
    return tqdm(iterable, file=sys.stderr, disable=not progress, leave=False, **kw)


def _out(out_dir) -> Path:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return out


def _figure(rows, cols, w=4.2, h=3.2):
    # matplotlib is the heaviest import of the package: loaded only when a figure is drawn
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
    with atomic_open(path, newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})
    return str(path)


def _point(point: OperatingPoint | None) -> OperatingPoint:
    return point if point is not None else OperatingPoint.at()


def _point_provenance(point: OperatingPoint) -> dict:
    """The flat operating-point fields of a provenance, beside the whole point."""
    return {"speed_m_s": point.speed_m_s, "noise_intensity": point.noise_intensity,
            "baseline_damping_Ns_per_m": point.baseline_damping_Ns_per_m,
            "motor_constant": point.motor_constant, "operating_point": point.to_dict()}


def _rms(model, params, point: OperatingPoint) -> dict | None:
    try:
        return {k: float(v) for k, v in evaluate(model, params, point.road, point.vehicle).to_dict().items()}
    except NotStable:
        return None


def _baseline(point: OperatingPoint) -> dict | None:
    """RMS of Z0, the conventional suspension with the point's baseline damper."""
    return _rms(QuarterCar(None), {"c": point.baseline_damping_Ns_per_m}, point)


def _ratios(rms, base):
    return None if rms is None else {k: rms[k] / base[k] for k in OUTPUTS}


def _feasible(ratios) -> bool:
    return ratios is not None and all(ratios[k] <= 1.0 for k in OUTPUTS)


def default_solver(n_starts: int = 4, budget: int | None = None):
    """``solver(problem, x0=None, seed=0) -> Result``: IPOPT multistart, in process, x0 as first start."""
    def solve(problem, x0=None, seed=0):
        return SOLVERS["multistart"](problem, x0=x0, budget=budget, seed=seed, n_starts=n_starts, scheduler="sync")

    solve.description = f"multistart(ipopt, n_starts={n_starts}, scheduler=sync, max_iter={budget or 'default'})"
    return solve


def _solver_name(solver) -> str:
    return getattr(solver, "description", getattr(solver, "__name__", repr(solver)))


@dataclass(frozen=True)
class Start:
    """Outcome of one solver run of :func:`optimise`."""

    J: float | None
    feasible: bool
    status: str

    def to_dict(self) -> dict:
        return {"J": self.J, "feasible": self.feasible, "status": self.status}


@dataclass(frozen=True)
class Optimum:
    """Best of the solver runs of :func:`optimise`.

    ``values``, ``rms``, ``J``, ``feasible``, ``violation`` and ``x`` (log10 values) are the best
    run's; ``starts`` has one :class:`Start` per run; ``record`` is the best run's record from
    :func:`studies.runs.record` (without its history).
    """

    values: dict | None
    rms: dict | None
    J: float | None
    feasible: bool
    violation: float | None
    x: tuple
    starts: tuple
    solver: str
    record: dict

    def to_dict(self) -> dict:
        return {**self.record, "x": list(self.x), "starts": [s.to_dict() for s in self.starts],
                "solver": self.solver}


def optimise(problem, solver, warm_starts=(), seed: int = 0) -> Optimum:
    """Best of ``solver`` runs from each warm start (one run from its default if none).

    Warm start ``i`` runs with seed ``seed + i``; the best run is the feasible one of least J,
    else the one of least constraint violation.
    """
    warm = [None] if not len(warm_starts) else [np.clip(np.asarray(w, float), problem.lower, problem.upper)
                                                 for w in warm_starts]
    results = [solver(problem, x0=w, seed=seed + i) for i, w in enumerate(warm)]
    best = min(results, key=lambda r: (0, r.f) if r.feasible else (1, float(np.sum(np.maximum(
        np.nan_to_num(np.asarray(r.g, float), nan=np.inf), 0.0)))))
    rec = record(problem, best)
    rec.pop("history", None)
    return Optimum(values=rec["values"], rms=rec["rms"], J=rec["J"], feasible=rec["feasible"],
                   violation=rec["violation"], x=tuple(float(v) for v in best.x),
                   starts=tuple(Start(r.f if r.feasible else None, bool(r.feasible), r.status) for r in results),
                   solver=_solver_name(solver), record=rec)


def _x_of(problem, values: dict) -> np.ndarray:
    return np.array([math.log10(values[n]) for n in problem.table2.names])


def build_models(labels, optimised: dict, point: OperatingPoint | None = None,
                 z0_star_damping: float | None = None) -> dict:
    """``{label: (QuarterCar, params)}`` for ``Z0``, ``Z0*`` and preset networks with ``optimised[label]`` values.

    Z0 has the point's baseline damper; Z0* the damper ``z0_star_damping`` (N s/m) if given, else
    :func:`formulations.problems.retuned.best_damper` at ``point`` (default :meth:`OperatingPoint.at`).
    """
    point = _point(point)
    models = {}
    for label in labels:
        if label == "Z0":
            models[label] = (QuarterCar(None), {"c": point.baseline_damping_Ns_per_m})
        elif label == "Z0*":
            c = best_damper(point).damping_Ns_per_m if z0_star_damping is None else z0_star_damping
            models[label] = (QuarterCar(None), {"c": float(c)})
        else:
            models[label] = (QuarterCar(resolve(label)), dict(optimised[label]))
    return models


def _model_provenance(models: dict) -> dict:
    return {label: {"netlist": None if m.network is None else m.network.text(), "values": dict(p)}
            for label, (m, p) in models.items()}
