"""The typed result of one start of a limit-front solve: a line of ``limit.jsonl``."""
from __future__ import annotations

from dataclasses import dataclass, fields

from formulations.bound import BoundSpec
from formulations.h2.lyapunov import RMS
from formulations.operating_point import OperatingPoint

from ..bound.record import box_key, spec_key


def eps_key(eps_BA: float | None) -> str:
    """The exact text of a BA bound (``repr`` of the float; ``"-"`` for an anchor).

    >>> eps_key(1.25), eps_key(None)
    ('1.25', '-')
    """
    return "-" if eps_BA is None else repr(float(eps_BA))


@dataclass(frozen=True)
class LimitSolve:
    """One IPOPT start on one scalarised limit problem, re-evaluated by the numpy path (SI).

    ``objective`` is ``"DTL"`` with a BA bound ``eps_BA`` (m/s^2, an epsilon-constraint point) or
    ``"BA"``/``"DTL"`` without one (an anchor). ``x`` is the point kept: IPOPT's end point, or the
    start itself where that is feasible and at least as good (``kept == "start"``). ``f`` is the
    objective's ratio to the baseline and ``rms`` the RMS values at ``x`` (``None`` where the loop is
    not stable or the start could not be built: ``status`` says why). ``x0_digest`` fingerprints
    the start (for a network's design: its netlist and values), ``box`` the parameter box
    (:func:`box_key`; ``""`` on a line written before it was recorded, which no key matches).
    """

    spec: BoundSpec
    point: OperatingPoint
    objective: str
    eps_BA: float | None
    label: str
    seed: int
    max_iter: int
    tol: float
    x0_digest: str
    x: tuple[float, ...]
    f: float | None
    feasible: bool
    rms: RMS | None
    kept: str
    iterations: int
    solve_s: float
    build_s: float
    status: str
    box: str = ""

    @property
    def ba(self) -> float | None:
        return None if self.rms is None else self.rms["BA"]

    @property
    def dtl(self) -> float | None:
        return None if self.rms is None else self.rms["DTL"]

    def key(self) -> tuple:
        return solve_key(self.spec, self.objective, self.eps_BA, self.label, self.seed, self.point, self.max_iter,
                         self.tol, self.x0_digest, self.box)

    def to_dict(self) -> dict:
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out.update(spec=self.spec.to_dict(), point=self.point.to_dict(), x=list(self.x),
                   rms=None if self.rms is None else self.rms.to_dict())
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "LimitSolve":
        known = {f.name: d[f.name] for f in fields(cls) if f.name != "box"}
        known.update(box=str(d.get("box", "")), spec=BoundSpec.from_dict(d["spec"]), point=OperatingPoint.from_dict(d["point"]),
                     x=tuple(float(v) for v in d["x"]), rms=None if d["rms"] is None else RMS.from_dict(d["rms"]))
        return cls(**known)


def solve_key(spec: BoundSpec, objective: str, eps_BA, label: str, seed: int, point: OperatingPoint,
              max_iter: int, tol: float, x0_digest: str, box: str | None = None) -> tuple:
    """Identity of a solve in the store: spec, scalarisation, start label, seed, operating point,
    iteration limit, tolerance, the start's fingerprint and the parameter box (default: the spec's
    box today, :func:`box_key`)."""
    return (spec_key(spec), str(objective), eps_key(eps_BA), str(label), int(seed), point.key(), int(max_iter),
            repr(float(tol)), str(x0_digest), box_key(spec) if box is None else str(box))


__all__ = ["LimitSolve", "eps_key", "solve_key"]
