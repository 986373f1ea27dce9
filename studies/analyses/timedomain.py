"""Figs. 5-6, Tables 4-5: common-road simulations, simulated RMS beside the H2 RMS."""
from __future__ import annotations

import math
import time

import numpy as np

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.model.quartercar import OUTPUTS
from formulations.defaults import DEFAULT_NOISE_INTENSITY
from formulations.analysis.simulate import simulate_many
from formulations.model.vehicle import Vehicle
from solvers.result import jsonable

from .common import (PAPER_BY_SPEED, UNITS, _figure, _model_provenance, _out, _progress, _rms, _road, _write_csv,
                     build_models)


#: |simulated - H2| within this many standard errors counts as agreement
AGREEMENT_SE = 3.0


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
    distribution and is discretised exactly (:func:`formulations.analysis.simulate.simulate_many`),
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
