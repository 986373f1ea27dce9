"""The atlas checkpoint: one :class:`NetworkResult` per line of ``atlas.jsonl`` (see :mod:`studies.store`)."""
from __future__ import annotations

from ..store import JsonlStore
from .record import NetworkResult


class AtlasStore(JsonlStore):
    """The results keyed by :meth:`NetworkResult.key` (name, operating point, starts, seed, iteration
    limit, route)."""

    kind = NetworkResult


__all__ = ["AtlasStore"]
