"""Typed results of the Pareto study: evaluation counts, front points, dominance, fronts, a run of fronts.

Everything is a frozen dataclass; ``to_dict()`` (used only when writing JSON or CSV) gives the
keys the study has always written.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

from formulations.operating_point import OperatingPoint

#: the provenance fields a front and its points carry (``SuspensionProblem.provenance``), flat in ``to_dict()``
PROVENANCE_KEYS = ("network", "netlist", "speed_m_s", "noise_intensity", "baseline_damping_Ns_per_m",
                   "motor_constant", "coil_resistance_ohm", "coil_inductance_H", "operating_point")


def _provenance(d: dict) -> dict:
    return {k: d[k] for k in PROVENANCE_KEYS if k in d}


@dataclass(frozen=True)
class Evaluations:
    """Evaluations a front spent: solves, f/g calls, gradient calls and Hessian calls."""

    solves: int = 0
    n_evals: int = 0
    n_grad_evals: int = 0
    n_hess_evals: int = 0

    @property
    def total(self) -> int:
        return self.n_evals + self.n_grad_evals + self.n_hess_evals

    def to_dict(self) -> dict:
        return {"solves": self.solves, "n_evals": self.n_evals, "n_grad_evals": self.n_grad_evals,
                "n_hess_evals": self.n_hess_evals, "total": self.total}

    @classmethod
    def from_dict(cls, d: dict) -> "Evaluations":
        return cls(int(d["solves"]), int(d["n_evals"]), int(d["n_grad_evals"]), int(d["n_hess_evals"]))


@dataclass(frozen=True)
class FrontPoint:
    """One design on (or offered to) a front, re-evaluated by :mod:`formulations` (the arbiter).

    ``rms`` and ``ratios`` map BA, SWS, DTL to SI values and to ratios against Z0 (None where
    the loop is not stable). The dominance fields are set by :meth:`Front.with_dominance`.
    """

    provenance: dict
    solver: str
    seed: int | None
    origin: str
    eps_BA: float | None
    x: tuple[float, ...]
    values: dict
    rms: dict | None
    ratios: dict | None
    feasible: bool
    status: str
    paper_problem: bool = False
    meets_table2_problem: bool | None = None
    dominates_conventional: bool | None = None
    dtl_reduction_N: float | None = None
    dtl_reduction_pct: float | None = None

    @property
    def ba(self) -> float:
        """RMS body acceleration, m/s^2."""
        return self.rms["BA"]

    @property
    def dtl(self) -> float:
        """RMS dynamic tyre load, N."""
        return self.rms["DTL"]

    def to_dict(self) -> dict:
        out = {**self.provenance, "solver": self.solver, "seed": self.seed, "origin": self.origin,
               "eps_BA": self.eps_BA, "x": list(self.x), "values": dict(self.values),
               "rms": None if self.rms is None else dict(self.rms),
               "ratios": None if self.ratios is None else dict(self.ratios),
               "feasible": self.feasible, "status": self.status, "paper_problem": self.paper_problem}
        if self.meets_table2_problem is not None:
            out["meets_table2_problem"] = self.meets_table2_problem
        if self.dominates_conventional is not None:
            out.update(dominates_conventional=self.dominates_conventional, dtl_reduction_N=self.dtl_reduction_N,
                       dtl_reduction_pct=self.dtl_reduction_pct)
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "FrontPoint":
        """The point of :meth:`to_dict` (a checkpoint read back)."""
        return cls(provenance=_provenance(d), solver=d["solver"], seed=d["seed"], origin=d["origin"],
                   eps_BA=d["eps_BA"], x=tuple(d["x"]), values=dict(d["values"]),
                   rms=None if d["rms"] is None else dict(d["rms"]),
                   ratios=None if d["ratios"] is None else dict(d["ratios"]), feasible=bool(d["feasible"]),
                   status=d["status"], paper_problem=bool(d["paper_problem"]),
                   meets_table2_problem=d.get("meets_table2_problem"),
                   dominates_conventional=d.get("dominates_conventional"), dtl_reduction_N=d.get("dtl_reduction_N"),
                   dtl_reduction_pct=d.get("dtl_reduction_pct"))


@dataclass(frozen=True)
class PointMark:
    """Where one front point stands against the conventional front (see :func:`~studies.pareto.dominance.dominance`)."""

    dominates: bool
    reduction_N: float | None
    reduction_pct: float | None


@dataclass(frozen=True)
class AtBAPas:
    """Our Table 2 point (eps = BA_pas) against the best damper with the same BA."""

    BA: float
    DTL: float
    DTL_conventional: float | None

    @property
    def reduction_N(self) -> float | None:
        return None if self.DTL_conventional is None else self.DTL_conventional - self.DTL

    @property
    def reduction_pct(self) -> float | None:
        return None if self.DTL_conventional is None else 100 * self.reduction_N / self.DTL_conventional

    def to_dict(self) -> dict:
        return {"BA": self.BA, "DTL": self.DTL, "DTL_conventional": self.DTL_conventional,
                "reduction_N": self.reduction_N, "reduction_pct": self.reduction_pct}


@dataclass(frozen=True)
class Dominance:
    """The part of a network front that dominates the conventional front, and its DTL reductions.

    ``marks`` has one :class:`PointMark` per front point (in the front's order).
    """

    conventional_BA_range: tuple[float, float]
    ba_range: tuple[float, float] | None
    n_dominating: int
    contiguous: bool | None
    max_dtl_reduction_N: float | None
    max_dtl_reduction_pct: float | None
    at_BA: float | None
    reaches_below_conventional_BA: bool
    at_BA_pas: AtBAPas | None = None
    marks: tuple[PointMark, ...] = ()

    def to_dict(self) -> dict:
        out = {"conventional_BA_range": list(self.conventional_BA_range),
               "ba_range": None if self.ba_range is None else list(self.ba_range),
               "n_dominating": self.n_dominating, "contiguous": self.contiguous,
               "max_dtl_reduction_N": self.max_dtl_reduction_N, "max_dtl_reduction_pct": self.max_dtl_reduction_pct,
               "at_BA": self.at_BA, "reaches_below_conventional_BA": self.reaches_below_conventional_BA}
        if self.at_BA_pas is not None:
            out["at_BA_pas"] = self.at_BA_pas.to_dict()
        return out


@dataclass(frozen=True)
class Front:
    """A front: feasible, non-dominated points sorted by BA, with how it was found and what it cost.

    Optional fields belong to some methods only: ``anchors`` (networks), ``eps_grid``
    (eps-constraint fronts), ``baseline_point`` and ``monotone`` (the conventional front),
    ``infeasible``, ``least_SWS_ratio`` and ``closest`` (a network without a feasible point),
    ``dominance`` (a network front against the conventional one).
    """

    label: str
    method: str
    names: tuple[str, ...]
    provenance: dict
    baseline_rms: dict
    points: tuple[FrontPoint, ...]
    n_dominated: int
    n_infeasible: int
    paper_point: FrontPoint | None
    evaluations: Evaluations
    wall_s: float
    hypervolume: float
    reference_point: tuple[float, float]
    settings: dict = field(default_factory=dict)
    eps_grid: tuple[float, ...] | None = None
    anchors: dict | None = None
    infeasible: str | None = None
    least_SWS_ratio: float | None = None
    closest: FrontPoint | None = None
    baseline_point: FrontPoint | None = None
    monotone: bool | None = None
    dominance: Dominance | None = None

    @property
    def netlist(self) -> str | None:
        return self.provenance["netlist"]

    @property
    def operating_point(self) -> OperatingPoint:
        return OperatingPoint.from_dict(self.provenance["operating_point"])

    def with_dominance(self, d: Dominance) -> "Front":
        """This front with ``d`` attached and every point marked by it."""
        if len(d.marks) != len(self.points):
            raise ValueError(f"{len(d.marks)} dominance marks for {len(self.points)} points")
        points = tuple(replace(p, dominates_conventional=m.dominates, dtl_reduction_N=m.reduction_N,
                               dtl_reduction_pct=m.reduction_pct) for p, m in zip(self.points, d.marks))
        return replace(self, points=points, dominance=d)

    def to_dict(self) -> dict:
        out = {**self.provenance, "label": self.label, "method": self.method, "names": list(self.names),
               "baseline_rms": dict(self.baseline_rms), "points": [p.to_dict() for p in self.points],
               "n_dominated": self.n_dominated, "n_infeasible": self.n_infeasible,
               "paper_point": None if self.paper_point is None else self.paper_point.to_dict(),
               "evaluations": self.evaluations.to_dict(), "wall_s": self.wall_s, "hypervolume": self.hypervolume,
               "reference_point": list(self.reference_point), "settings": dict(self.settings)}
        if self.anchors is not None:
            out["anchors"] = {k: p.to_dict() for k, p in self.anchors.items()}
        if self.eps_grid is not None:
            out["eps_grid"] = list(self.eps_grid)
        if self.infeasible is not None:
            out.update(infeasible=self.infeasible, least_SWS_ratio=self.least_SWS_ratio,
                       closest=None if self.closest is None else self.closest.to_dict())
        if self.baseline_point is not None:
            out["baseline_point"] = self.baseline_point.to_dict()
        if self.monotone is not None:
            out["monotone"] = self.monotone
        if self.dominance is not None:
            out["dominance"] = self.dominance.to_dict()
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "Front":
        """The front of :meth:`to_dict` (a checkpoint read back); a ``dominance`` is not restored
        (attach it again with :meth:`with_dominance`)."""
        point = lambda p: None if p is None else FrontPoint.from_dict(p)  # noqa: E731
        return cls(label=d["label"], method=d["method"], names=tuple(d["names"]), provenance=_provenance(d),
                   baseline_rms=dict(d["baseline_rms"]), points=tuple(FrontPoint.from_dict(p) for p in d["points"]),
                   n_dominated=int(d["n_dominated"]), n_infeasible=int(d["n_infeasible"]),
                   paper_point=point(d["paper_point"]), evaluations=Evaluations.from_dict(d["evaluations"]),
                   wall_s=float(d["wall_s"]), hypervolume=float(d["hypervolume"]),
                   reference_point=tuple(d["reference_point"]), settings=dict(d["settings"]),
                   eps_grid=None if d.get("eps_grid") is None else tuple(d["eps_grid"]),
                   anchors=None if d.get("anchors") is None else {k: point(p) for k, p in d["anchors"].items()},
                   infeasible=d.get("infeasible"), least_SWS_ratio=d.get("least_SWS_ratio"),
                   closest=point(d.get("closest")), baseline_point=point(d.get("baseline_point")),
                   monotone=d.get("monotone"))


@dataclass(frozen=True)
class FrontSet:
    """The fronts of one run (``"Z0"`` the conventional one) at one operating point.

    Attributes
    ----------
    fronts : dict
        Name (preset or netlist text; ``"Z0"``) -> :class:`Front`, whose ``points`` hold the
        designs (values, RMS, ratios) sorted by BA and whose ``hypervolume`` is its quality.
    point : OperatingPoint
    wall_s : float
        Wall time of the run, Dask start-up included.
    cluster_startup_s : float
    reference_point : tuple of float
        Hypervolume reference in (BA / BA_pas, DTL / DTL_pas).

    Examples
    --------
    >>> from studies.pareto.run import run_fronts
    >>> fs = run_fronts([], points=3, progress=False)
    >>> fs.speed_m_s, sorted(fs.to_dict())[:2]
    (20.0, ['cluster_startup_s', 'fronts'])
    """

    fronts: dict
    point: OperatingPoint
    wall_s: float
    cluster_startup_s: float
    reference_point: tuple[float, float]

    @property
    def speed_m_s(self) -> float:
        return self.point.speed_m_s

    def with_front(self, name: str, front: Front) -> "FrontSet":
        return replace(self, fronts={**self.fronts, name: front})

    def without(self, names) -> "FrontSet":
        drop = set(names)
        return replace(self, fronts={k: f for k, f in self.fronts.items() if k not in drop})

    def to_dict(self) -> dict:
        return {"fronts": {k: f.to_dict() for k, f in self.fronts.items()}, "wall_s": self.wall_s,
                "cluster_startup_s": self.cluster_startup_s, "reference_point": list(self.reference_point),
                "speed_m_s": self.speed_m_s, "operating_point": self.point.to_dict()}


__all__ = ["AtBAPas", "Dominance", "Evaluations", "Front", "FrontPoint", "FrontSet", "PointMark"]
