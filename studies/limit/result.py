"""Typed results of the limit fronts: a point (:class:`LimitPoint`), a front of one degree and chain
(:class:`LimitFront`), a network front against its limit (:class:`NetworkGap`), a run
(:class:`LimitResult`, whose :meth:`~LimitResult.summary` is the ``--json`` shape)."""
from __future__ import annotations

from dataclasses import dataclass, field

from formulations.bound import BoundSpec
from formulations.operating_point import OperatingPoint

from ..pareto.results import Front
from .networks import Network


@dataclass(frozen=True)
class LimitPoint:
    """A point of a limit front, re-evaluated by the numpy path (SI), with its admittance and verdict.

    ``eps_BA`` is the BA bound it solves (None for an anchor: ``anchor`` is then ``"BA"`` or
    ``"DTL"``); ``spec`` the branch that won; ``origin`` the start it came from (``sweep``,
    ``pad:proper``, ``net:<name>``, ``random0``, ``polish`` of one of those ...); ``admittance`` the
    network admittance Y(s) (``num``, ``den``, descending, SI) of its minimal realisation.
    """

    spec: BoundSpec
    eps_BA: float | None
    anchor: str | None
    origin: str
    kept: str
    x: tuple[float, ...]
    rms: dict
    ratios: dict
    admittance: dict | None = None
    positive_real: bool | None = None
    verdict: str | None = None
    table2: bool = False

    @property
    def ba(self) -> float:
        return self.rms["BA"]

    @property
    def dtl(self) -> float:
        return self.rms["DTL"]

    def public(self) -> dict:
        """The ``--json`` point: RMS (SI), ratios to the baseline, the admittance."""
        adm = None if self.admittance is None else {"num": self.admittance["num"], "den": self.admittance["den"]}
        return {"BA": self.rms["BA"], "SWS": self.rms["SWS"], "DTL": self.rms["DTL"],
                "BA_ratio": self.ratios["BA"], "DTL_ratio": self.ratios["DTL"], "admittance": adm}

    def to_dict(self) -> dict:
        return {**self.public(), "SWS_ratio": self.ratios["SWS"], "eps_BA": self.eps_BA, "anchor": self.anchor,
                "branch": self.spec.branch, "origin": self.origin, "kept": self.kept, "x": list(self.x),
                "degree_of_admittance": None if self.admittance is None else self.admittance["degree"],
                "positive_real": self.positive_real, "verdict": self.verdict, "table2": self.table2}


@dataclass(frozen=True)
class LimitFront:
    """The front of the best admittance of McMillan degree ``degree`` (positive real, or any stable one
    with ``active``): non-dominated points sorted by BA, its hypervolume against the network fronts'
    reference point, its Table 2 point (eps = BA_pas; None outside its range) and how many eps the
    refinement added."""

    degree: int
    active: bool
    points: tuple[LimitPoint, ...]
    hypervolume: float
    table2: LimitPoint | None
    refined: int
    n_eps: int

    @property
    def pairs(self) -> list[tuple[float, float]]:
        return [(p.ba, p.dtl) for p in self.points]

    def to_dict(self) -> dict:
        return {"degree": self.degree, "active": self.active, "hypervolume": self.hypervolume,
                "points": [p.to_dict() for p in self.points],
                "table2": None if self.table2 is None else self.table2.to_dict(), "refined": self.refined,
                "n_eps": self.n_eps}


@dataclass(frozen=True)
class NetworkGap:
    """A network's front (:class:`studies.pareto.Front`, on the limit's BA grid) against the passive
    limit front of its degree (its number of reactive elements).

    ``gaps`` hold each point's relative BA gap at equal DTL (:mod:`.gaps`), ``max_gap`` and
    ``mean_gap`` their largest and mean, ``max_gap_at`` where the largest is and ``end`` which end of
    the front that is; ``reach`` the share of its points within
    :data:`~studies.limit.settings.REACH_RTOL` of the limit (``reach_BA_range`` their BA span);
    ``below`` the indices of points the limit does not weakly dominate (a failed check: empty);
    ``admittances`` each point's Y(s) coefficients; ``end_gaps`` the mean gap of the points in each
    third of the limit front's BA range (``comfort``, ``middle``, ``tyre load``); ``max_dtl_gap``
    the largest relative DTL excess at equal BA.
    """

    network: Network
    front: Front
    gaps: tuple
    max_gap: float | None
    mean_gap: float | None
    max_gap_at: dict | None
    end: str | None
    reach: float | None
    reach_BA_range: list | None
    below: tuple[int, ...]
    admittances: tuple = ()
    end_gaps: dict = field(default_factory=dict)
    max_dtl_gap: float | None = None

    @property
    def pairs(self) -> list[tuple[float, float]]:
        return [(p.ba, p.dtl) for p in self.front.points]

    def public(self) -> dict:
        """The ``--json`` network entry."""
        pts = []
        for k, p in enumerate(self.front.points):
            adm = self.admittances[k] if k < len(self.admittances) else None
            pts.append({"BA": p.rms["BA"], "SWS": p.rms["SWS"], "DTL": p.rms["DTL"], "BA_ratio": p.ratios["BA"],
                        "DTL_ratio": p.ratios["DTL"], "admittance": adm, "values": dict(p.values),
                        "gap": self.gaps[k] if k < len(self.gaps) else None})
        n = self.network
        return {"name": n.name, "netlist": n.netlist, "degree": n.reactive, "box": n.box, "max_gap": self.max_gap,
                "mean_gap": self.mean_gap, "hypervolume": self.front.hypervolume, "points": pts}

    def to_dict(self) -> dict:
        return {**self.public(), "source": self.network.source, "atlas_J": self.network.J,
                "max_gap_at": self.max_gap_at, "end": self.end, "reach": self.reach,
                "reach_BA_range": self.reach_BA_range, "below": list(self.below), "end_gaps": dict(self.end_gaps),
                "max_dtl_gap": self.max_dtl_gap,
                "infeasible": self.front.infeasible, "front": self.front.to_dict()}


@dataclass(frozen=True)
class LimitResult:
    """A run of the limit fronts at one operating point.

    Attributes
    ----------
    point : OperatingPoint
    settings : dict
        Degrees, points, starts, seed, iteration limit, active, networks per degree.
    grid, active_grid : tuple of float
        The shared BA bounds (m/s^2) of the passive chain and of the active one.
    fronts, active : tuple of LimitFront
        The passive limit fronts of degrees 0..max_degree and (``active=True``) the active ones.
    networks : tuple of NetworkGap
    checks : dict
        Nesting, networks below their limit, degree 0 against the damper's exact 1-D front, active
        against passive, the verdicts, the Table 2 points (and the bound's J where given).
    baseline_rms : dict
        Z0 (BA, SWS, DTL), SI.
    reference_point : tuple of float
        Hypervolume reference in (BA / BA_pas, DTL / DTL_pas), the network fronts'.
    z0_star : dict
        The retuned damper Z0* (damping, J, RMS).
    notes : tuple of str
        What was given but not used (an atlas at another operating point).
    n_solved, n_resumed : int
        Solves run now and read back from the checkpoint.
    wall_s, cluster_startup_s : float
    scheduler : str
    stage_s : dict
        Wall time of each stage (anchors and grid, network fronts, passive and active fronts, verdicts).
    load_avg : tuple, optional
        The machine's load average (1, 5, 15 min) at the start and at the end of the run (None where the
        system does not tell), to read the wall times by.

    Examples
    --------
    >>> from studies.limit import run_limit
    >>> r = run_limit(max_degree=0, points=3, anchor_starts=0, networks=False, scheduler="sync", out_dir=None,
    ...               progress=False)
    >>> r.fronts[0].degree, r.checks["damper"]["max_rel_diff"] < 1e-6
    (0, True)
    """

    point: OperatingPoint
    settings: dict
    grid: tuple[float, ...]
    active_grid: tuple[float, ...]
    fronts: tuple[LimitFront, ...]
    active: tuple[LimitFront, ...]
    networks: tuple[NetworkGap, ...]
    checks: dict
    baseline_rms: dict
    reference_point: tuple[float, float]
    z0_star: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    n_solved: int = 0
    n_resumed: int = 0
    wall_s: float = 0.0
    cluster_startup_s: float = 0.0
    scheduler: str = ""
    stage_s: dict = field(default_factory=dict)
    load_avg: tuple | None = None

    def front(self, degree: int, active: bool = False) -> LimitFront | None:
        return next((f for f in (self.active if active else self.fronts) if f.degree == degree), None)

    def summary(self) -> dict:
        """The ``hmdv pareto --limit --json`` shape of issue 19."""
        return {"operating_point": self.point.to_dict(),
                "limit": [{"degree": f.degree, "active": f.active, "hypervolume": f.hypervolume,
                           "points": [p.public() for p in f.points]} for f in self.fronts + self.active],
                "networks": [g.public() for g in self.networks]}

    def to_dict(self) -> dict:
        return {"operating_point": self.point.to_dict(), "settings": dict(self.settings), "grid": list(self.grid),
                "active_grid": list(self.active_grid), "baseline_rms": dict(self.baseline_rms),
                "z0_star": dict(self.z0_star),
                "reference_point": list(self.reference_point),
                "limit": [f.to_dict() for f in self.fronts], "active": [f.to_dict() for f in self.active],
                "networks": [g.to_dict() for g in self.networks], "checks": self.checks, "notes": list(self.notes),
                "n_solved": self.n_solved, "n_resumed": self.n_resumed, "wall_s": self.wall_s,
                "cluster_startup_s": self.cluster_startup_s, "scheduler": self.scheduler,
                "stage_s": dict(self.stage_s), "load_avg": None if self.load_avg is None else
                [list(v) for v in self.load_avg]}


__all__ = ["LimitFront", "LimitPoint", "LimitResult", "NetworkGap"]
