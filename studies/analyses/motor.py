"""(Not in the paper) how far the motor constant k_t k_e limits the networks against Z0*."""
from __future__ import annotations

import math
import time

import numpy as np

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.problems.retuned import best_damper
from formulations.model.vehicle import Vehicle
from solvers.result import jsonable

from ..problems import table2_problem
from .common import _figure, _out, _progress, _road, _solver_name, _write_csv, default_solver, optimise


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
