"""Append-only JSONL checkpoint of the atlas: one :class:`NetworkResult` per line.

Only the client writes it (workers return results), so nothing depends on a shared file system.
A line cut short by an interruption is skipped and its network solved again; a network already
in the store is never written twice.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..options import dumps
from .record import NetworkResult


class AtlasStore:
    """The results in ``path`` keyed by :meth:`NetworkResult.key` (name, operating point, starts, seed, iteration limit)."""

    def __init__(self, path):
        self.path = Path(path)
        self.results: dict[tuple, NetworkResult] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                if not line.strip():
                    continue
                try:
                    res = NetworkResult.from_dict(json.loads(line))
                except json.JSONDecodeError:
                    continue
                self.results.setdefault(res.key(), res)

    def __contains__(self, key: tuple) -> bool:
        return key in self.results

    def get(self, key: tuple) -> NetworkResult | None:
        return self.results.get(key)

    def add(self, res: NetworkResult) -> bool:
        """Append ``res`` unless its key is stored already; True if it was written."""
        if res.key() in self.results:
            return False
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a") as fh:
            fh.write(dumps(res, indent=None) + "\n")
            fh.flush()
        self.results[res.key()] = res
        return True


__all__ = ["AtlasStore"]
