"""The checkpoints of a run (:mod:`studies.store`): ``limit.jsonl`` one solve per line, ``verdicts.jsonl``
one front point's admittance and verdict per line (``networks.jsonl``: :mod:`.networks`)."""
from __future__ import annotations

from dataclasses import dataclass

from formulations.bound import BoundSpec
from formulations.operating_point import OperatingPoint

from ..bound.record import spec_key
from ..store import JsonlStore
from .record import LimitSolve


class LimitStore(JsonlStore):
    """The solves, keyed by :meth:`LimitSolve.key`."""

    kind = LimitSolve


def open_store(kind: type, path):
    """A ``kind`` store (a :class:`~studies.store.JsonlStore`) on ``path``, or, with ``path=None``, one
    kept in memory only (a run without an output folder: no resume)."""
    if path is not None:
        return kind(path)
    store = kind.__new__(kind)
    store.path, store.records = None, {}
    store.add = lambda rec: store.records.setdefault(rec.key(), rec) is rec
    return store


@dataclass(frozen=True)
class VerdictRecord:
    """The admittance of a front point (``num``, ``den``, ``degree``) and the project's verdict on it."""

    spec: BoundSpec
    point: OperatingPoint
    x_digest: str
    verdict: dict

    def key(self) -> tuple:
        return (spec_key(self.spec), self.point.key(), self.x_digest)

    def to_dict(self) -> dict:
        return {"spec": self.spec.to_dict(), "point": self.point.to_dict(), "x_digest": self.x_digest,
                "verdict": dict(self.verdict)}

    @classmethod
    def from_dict(cls, d: dict) -> "VerdictRecord":
        return cls(BoundSpec.from_dict(d["spec"]), OperatingPoint.from_dict(d["point"]), d["x_digest"],
                   dict(d["verdict"]))


class VerdictStore(JsonlStore):
    kind = VerdictRecord


__all__ = ["LimitStore", "VerdictRecord", "VerdictStore", "open_store"]
