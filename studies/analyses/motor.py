"""(Not in the paper) how far the motor constant k_t k_e limits the networks against Z0*."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from formulations.operating_point import OperatingPoint
from formulations.problems.retuned import best_damper
from ..options import jsonable

from ..problems import table2_problem
from .common import (Optimum, _figure, _out, _point, _point_provenance, _progress, _solver_name, _write_csv,
                     default_solver, optimise)


@dataclass(frozen=True)
class MotorPoint:
    """The best design of one network at one motor constant (:func:`motor_constant_study`).

    ``J`` is None where no feasible design was found; ``found_in`` is the pass (``"forward"``,
    ``"backward"``) that found it; ``max_inerter_kg`` is the largest capacitor of the box times k.
    """

    motor_constant: float
    optimum: Optimum
    J_z0_star: float
    max_inerter_kg: float
    found_in: str

    @property
    def J(self) -> float | None:
        return self.optimum.J if self.optimum.feasible else None

    @property
    def feasible(self) -> bool:
        return self.optimum.feasible

    @property
    def ratio_to_z0_star(self) -> float | None:
        return None if self.J is None else self.J / self.J_z0_star

    def better_than(self, other: "MotorPoint") -> bool:
        """Feasible first, then lower J; among infeasible ones the lower violation."""
        if self.feasible != other.feasible:
            return self.feasible
        if self.feasible:
            return self.J < other.J - 1e-9
        return self._violation() < other._violation()

    def _violation(self) -> float:
        return math.inf if self.optimum.violation is None else self.optimum.violation

    def to_dict(self) -> dict:
        o = self.optimum
        return {"motor_constant": self.motor_constant, "J": self.J, "feasible": self.feasible, "values": o.values,
                "rms": o.rms, "violation": o.violation, "starts": [s.to_dict() for s in o.starts],
                "ratio_to_z0_star": self.ratio_to_z0_star, "max_inerter_kg": self.max_inerter_kg,
                "found_in": self.found_in}


@dataclass(frozen=True)
class MotorCurve:
    """One network over the motor constants: its points, the crossings of each margin, its best J."""

    points: tuple
    beats_z0_star_by: dict
    best_J: float | None

    def to_dict(self) -> dict:
        return {"points": [p.to_dict() for p in self.points], "beats_z0_star_by": self.beats_z0_star_by,
                "best_J": self.best_J}


def default_constants(n: int = 8, top: float = 1e4, point: OperatingPoint | None = None) -> list[float]:
    """``n`` log-spaced k_t k_e from the point's (Table 1's 0.9801 by default) to ``top``."""
    return np.logspace(math.log10(_point(point).motor_constant), math.log10(top), int(n)).tolist()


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
                         n_constants: int = 8, point: OperatingPoint | None = None, solver=None, n_starts: int = 3,
                         seed: int = 0, margins=(0.05, 0.10), passes: int = 2, progress: bool = True) -> dict:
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
    the first at or below the level (:func:`crossing`). ``point`` (default :meth:`OperatingPoint.at`)
    gives everything but the motor constant, which each of ``constants`` replaces (default
    :func:`default_constants` from the point's).
    """
    t_start = time.perf_counter()
    solver = solver or default_solver(n_starts)
    point = _point(point)
    constants = [float(k) for k in (constants if constants is not None else default_constants(n_constants,
                                                                                              point=point))]
    z_star = best_damper(point)
    J_star = z_star.J
    c_max = point.box.capacitance_F[1]
    curves = {}

    def at(k, best, pass_name):
        return MotorPoint(k, best, J_star, c_max * k, pass_name)

    for net in _progress(networks, progress, desc="networks"):
        problems = [table2_problem(net, point.replace(motor_constant=k)) for k in constants]
        pts: list[MotorPoint] = []
        for i, k in enumerate(_progress(constants, progress, desc=f"{net} forward")):
            x = None if i == 0 else pts[-1].optimum.x
            warm = [] if i == 0 else [x, _rescale(problems[i], x, constants[i - 1], k)]
            pts.append(at(k, optimise(problems[i], solver, warm, seed + 1000 * i), "forward"))
        if passes > 1:                      # backward: warm-start each k from the next k's optimum
            for i in _progress(range(len(constants) - 2, -1, -1), progress, desc=f"{net} backward"):
                nxt = pts[i + 1]
                if not nxt.feasible:
                    continue
                warm = [_rescale(problems[i], nxt.optimum.x, constants[i + 1], constants[i])]
                cand = at(constants[i], optimise(problems[i], solver, warm, seed + 1000 * i + 500), "backward")
                if cand.better_than(pts[i]):
                    pts[i] = cand
        ratios = [p.ratio_to_z0_star for p in pts]
        curves[net] = MotorCurve(tuple(pts),
                                 {f"{int(round(m * 100))}%": crossing(constants, ratios, 1 - m) for m in margins},
                                 min((p.J for p in pts if p.J is not None), default=None))
    out = _out(out_dir)
    fig, axes = _figure(1, 2, w=5.0)
    for net, c in curves.items():
        ks = [p.motor_constant for p in c.points]
        axes[0, 0].semilogx(ks, [np.nan if p.J is None else p.J for p in c.points], "o-", label=net)
        axes[0, 1].semilogx(ks, [np.nan if p.ratio_to_z0_star is None else p.ratio_to_z0_star
                                 for p in c.points], "o-", label=net)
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
    flat = [{"network": net, "motor_constant": p.motor_constant, "J": p.J, "feasible": p.feasible,
             "ratio_to_z0_star": p.ratio_to_z0_star, "violation": p.optimum.violation,
             "values": " ".join(f"{a}={v:.6g}" for a, v in (p.optimum.values or {}).items())}
            for net, c in curves.items() for p in c.points]
    csv_path = _write_csv(out / "motor_constant.csv", flat)
    return jsonable({
        "constants": constants, "z0_star": {"damping_Ns_per_m": z_star.damping_Ns_per_m, "J": J_star,
                                            "rms": z_star.rms},
        "networks": {net: c.to_dict() for net, c in curves.items()},
        "wall_s": time.perf_counter() - t_start,
        "files": {"png": str(png), "csv": csv_path},
        "provenance": {**_point_provenance(point), "networks": list(networks), "solver": _solver_name(solver),
                       "seed": seed,
                       "warm_start": "previous optimum as is and rescaled to the same mechanical network",
                       "passes": passes,
                       "margins": list(margins)},
    })
