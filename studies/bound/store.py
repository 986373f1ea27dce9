"""The bound checkpoint: one :class:`StartResult` per line of ``bound.jsonl`` (see :mod:`studies.store`)."""
from __future__ import annotations

from ..store import JsonlStore
from .record import StartResult


class BoundStore(JsonlStore):
    """The starts keyed by :meth:`StartResult.key` (spec, label, seed, operating point, iteration
    limit, start point)."""

    kind = StartResult


class MemoryStore(BoundStore):
    """The same interface, kept in memory only (a run without an output folder: no resume)."""

    def __init__(self):
        self.path, self.records = None, {}

    def add(self, rec) -> bool:
        return self.records.setdefault(rec.key(), rec) is rec


__all__ = ["BoundStore", "MemoryStore"]
