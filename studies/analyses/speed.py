"""Tables 3-5: Z0, Z0* and the networks across speeds, fixed and re-optimised."""
from __future__ import annotations

import time
from dataclasses import dataclass

from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.operating_point import OperatingPoint
from formulations.paper.presets import resolve
from formulations.problems.retuned import best_damper
from ..files import save_figure
from ..options import jsonable

from ..problems import table2_problem
from .common import (PAPER_BY_SPEED, PAPER_SPEEDS_M_S, _baseline, _feasible, _figure, _out, _point,
                     _point_provenance, _progress, _ratios, _rms, _solver_name, _write_csv, _x_of, default_solver, optimise)


@dataclass(frozen=True)
class SweepRow:
    """One suspension at one speed of :func:`speed_sweep`.

    ``mode`` is ``"fixed"`` (the design of the reference speed) or ``"reoptimised"``; ``ratios``
    are to Z0 at this speed; ``tuned_at_m_s``, ``solver_feasible`` and ``starts`` are left out of
    :meth:`to_dict` where ``None`` (Z0 has no tuning speed; only re-optimised networks have a solver).
    """

    speed_m_s: float
    suspension: str
    mode: str
    values: dict | None
    rms: dict | None
    ratios: dict | None
    paper_rms: dict | None
    paper_ratios: dict | None
    tuned_at_m_s: float | None = None
    solver_feasible: bool | None = None
    starts: tuple | None = None

    @property
    def J(self) -> float | None:
        return None if self.ratios is None else self.ratios["DTL"]

    @property
    def feasible(self) -> bool:
        return _feasible(self.ratios)

    def to_dict(self) -> dict:
        d = {"speed_m_s": self.speed_m_s, "suspension": self.suspension, "mode": self.mode,
             "values": self.values, "rms": self.rms, "ratios": self.ratios, "J": self.J,
             "feasible": self.feasible, "paper_rms": self.paper_rms, "paper_ratios": self.paper_ratios}
        if self.tuned_at_m_s is not None:
            d["tuned_at_m_s"] = self.tuned_at_m_s
        if self.solver_feasible is not None:
            d["solver_feasible"] = self.solver_feasible
        if self.starts is not None:
            d["starts"] = [s.to_dict() for s in self.starts]
        return d

    def csv_row(self) -> dict:
        """The flat row of ``speed_sweep.csv``."""
        f = {"speed_m_s": self.speed_m_s, "suspension": self.suspension, "mode": self.mode}
        if self.tuned_at_m_s is not None:
            f["tuned_at_m_s"] = self.tuned_at_m_s
        f.update(J=self.J, feasible=self.feasible)
        for k in OUTPUTS:
            f[k] = None if self.rms is None else self.rms[k]
            f[f"{k}_ratio"] = None if self.ratios is None else self.ratios[k]
            f[f"paper_{k}"] = None if self.paper_rms is None else self.paper_rms[k]
        f["values"] = " ".join(f"{k}={v:.6g}" for k, v in (self.values or {}).items())
        return f


def _row(speed, label, mode, params, rms, base, **extra) -> SweepRow:
    paper_rows = PAPER_BY_SPEED.get(speed, {})
    p, p_base = paper_rows.get(label), paper_rows.get("Z0")
    paper_ratios = None if p is None or p_base is None else {k: p[k] / p_base[k] for k in OUTPUTS}
    return SweepRow(speed, label, mode, params, rms, _ratios(rms, base), p, paper_ratios, **extra)


def speed_sweep(optimised: dict | None = None, speeds=PAPER_SPEEDS_M_S, out_dir="results/speed_sweep",
                networks=("Z7",), reference_speed: float | None = None, reoptimise: bool = True,
                point: OperatingPoint | None = None, solver=None, n_starts: int = 4, seed: int = 0,
                progress: bool = True) -> dict:
    """Z0, Z0*, the networks optimised at ``reference_speed`` and re-optimised at each speed.

    Parameters
    ----------
    optimised
        ``{network: SI values}`` optimised at ``reference_speed`` (as the paper evaluates its
        Table 2 values at 10 and 30 m/s). None: optimise ``networks`` at ``reference_speed`` here.
    speeds
        Speeds in m/s; each has its own baseline Z0 (the point's c_pas) that the ratios refer to.
    reference_speed
        Speed of the fixed designs and of the fixed Z0*, m/s; None: the point's speed.
    reoptimise
        Also re-solve each network (warm-started from its reference values) and retune Z0* at each speed;
        at ``reference_speed`` itself the ``optimised`` designs are that optimum already and are not
        solved again.
    point
        Operating point (vehicle, noise intensity, baseline damper, box); the speed is replaced by
        each of ``speeds``. Default :meth:`OperatingPoint.at`.
    solver
        ``solver(problem, x0=None, seed=0) -> Result``; default :func:`default_solver` (``n_starts``).

    Returns
    -------
    dict
        ``rows`` (:meth:`SweepRow.to_dict`, one per speed, suspension and mode), ``reference``
        (the reference designs), ``z0_star_reference``, ``wall_s``, ``files``, ``provenance``.
    """
    t_start = time.perf_counter()
    solver = solver or default_solver(n_starts)
    point = _point(point)
    ref_point = point if reference_speed is None else point.replace(speed_m_s=reference_speed)
    ref_speed = ref_point.speed_m_s
    speeds = tuple(float(s) for s in speeds)
    reference, runs = {}, {}
    if optimised is None:
        for net in _progress(networks, progress, desc=f"optimise at {ref_speed:g} m/s"):
            runs[(net, ref_speed)] = best = optimise(table2_problem(net, ref_point), solver, seed=seed)
            reference[net] = best.values
    else:
        reference = {k: dict(v) for k, v in optimised.items()}
    networks = tuple(reference)
    z_star_ref = best_damper(ref_point)
    c_star_ref = z_star_ref.damping_Ns_per_m
    rows: list[SweepRow] = []
    for speed in _progress(speeds, progress, desc="speeds"):
        at = ref_point.replace(speed_m_s=speed)
        base = _baseline(at)
        rows.append(_row(speed, "Z0", "fixed", {"c": at.baseline_damping_Ns_per_m}, base, base))
        rows.append(_row(speed, "Z0*", "fixed", {"c": c_star_ref}, _rms(QuarterCar(None), {"c": c_star_ref}, at),
                         base, tuned_at_m_s=ref_speed))
        if reoptimise:
            z = z_star_ref if speed == ref_speed else best_damper(at)
            rows.append(_row(speed, "Z0*", "reoptimised", {"c": z.damping_Ns_per_m}, z.rms, base,
                             tuned_at_m_s=speed))
        for net in networks:
            rows.append(_row(speed, net, "fixed", reference[net], _rms(QuarterCar(resolve(net)), reference[net], at),
                             base, tuned_at_m_s=ref_speed))
            if reoptimise and optimised is not None and speed == ref_speed:
                # the given designs were optimised at this very point: re-solving would repeat that work
                rows.append(_row(speed, net, "reoptimised", reference[net], rows[-1].rms, base, tuned_at_m_s=speed))
            elif reoptimise:
                if (net, speed) not in runs:
                    problem = table2_problem(net, at)
                    runs[(net, speed)] = optimise(problem, solver, [_x_of(problem, reference[net])], seed)
                best = runs[(net, speed)]
                rows.append(_row(speed, net, "reoptimised", best.values, best.rms, base, tuned_at_m_s=speed,
                                 solver_feasible=best.feasible, starts=best.starts))
    out = _out(out_dir)
    flat = [r.csv_row() for r in rows]
    csv_path = _write_csv(out / "speed_sweep.csv", flat)
    png = out / "speed_sweep.png"
    fig, axes = _figure(1, 3)
    for i, k in enumerate(OUTPUTS):
        ax = axes[0, i]
        for label in dict.fromkeys((r.suspension, r.mode) for r in rows):
            pts = [(r.speed_m_s, r.ratios[k]) for r in rows
                   if (r.suspension, r.mode) == label and r.ratios is not None]
            if pts:
                ax.plot(*zip(*pts), "o-" if label[1] == "fixed" else "s--", label=f"{label[0]} ({label[1]})")
        for net in ("Z7",):
            pts = [(s, PAPER_BY_SPEED[s][net][k] / PAPER_BY_SPEED[s]["Z0"][k]) for s in speeds
                   if s in PAPER_BY_SPEED and net in PAPER_BY_SPEED[s]]
            if pts:
                ax.plot(*zip(*pts), "kx:", label=f"{net} (paper)")
        ax.axhline(1.0, color="gray", lw=0.8)
        ax.set_ylim(0.7, 1.1)
        off = sorted({r.suspension for r in rows if r.ratios is not None and not 0.7 <= r.ratios[k] <= 1.1})
        if off:
            ax.text(0.02, 0.02, "off scale: " + ", ".join(off), transform=ax.transAxes, fontsize=7)
        ax.set_xlabel("speed (m/s)")
        ax.set_ylabel(f"{k} / {k} of Z0")
        ax.set_title(f"RMS {k} relative to Z0")
    axes[0, 0].legend(fontsize=7)
    save_figure(fig, png, dpi=120)
    return jsonable({
        "rows": [r.to_dict() for r in rows], "reference": reference, "z0_star_reference": z_star_ref,
        "wall_s": time.perf_counter() - t_start,
        "files": {"csv": csv_path, "png": str(png)},
        "provenance": {**_point_provenance(ref_point), "networks": list(networks), "speeds_m_s": list(speeds),
                       "reference_speed_m_s": ref_speed, "solver": _solver_name(solver), "seed": seed,
                       "reoptimise": reoptimise,
                       "reference_values_from": "given" if optimised is not None else "optimised here"},
    })
