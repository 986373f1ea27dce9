"""Tables 3-5: Z0, Z0* and the networks across speeds, fixed and re-optimised."""
from __future__ import annotations

import time

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.paper.presets import resolve
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.problems.retuned import best_damper
from formulations.defaults import DEFAULT_NOISE_INTENSITY
from formulations.model.vehicle import Vehicle
from solvers.result import jsonable

from ..problems import table2_problem
from .common import (PAPER_BY_SPEED, _feasible, _figure, _out, _progress, _ratios, _rms, _road, _solver_name,
                     _write_csv, _x_of, default_solver, optimise)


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
