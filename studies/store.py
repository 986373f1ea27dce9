"""Append-only JSONL checkpoints, so interrupted work resumes without repeats.

Only the process that runs the work writes the file (Dask workers return their results), so
nothing depends on a shared file system. A line cut short by an interruption is skipped and its
work done again; a key already stored is never written twice.
"""
from __future__ import annotations

import json
from pathlib import Path

from .options import dumps
from .records import RunRecord


class JsonlStore:
    """Typed results in ``path``, one per line, keyed by their ``key()``; ``kind`` has ``from_dict``."""

    kind: type = RunRecord

    def __init__(self, path):
        self.path = Path(path)
        self.records: dict[tuple, object] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                if not line.strip():
                    continue
                try:
                    rec = self.kind.from_dict(json.loads(line))
                except json.JSONDecodeError:
                    continue  # a line cut short by an interruption: that work is redone
                self.records.setdefault(rec.key(), rec)

    def __contains__(self, key: tuple) -> bool:
        return key in self.records

    def get(self, key: tuple):
        return self.records.get(key)

    def add(self, rec) -> bool:
        """Append ``rec`` unless its key is stored already; True if it was written."""
        if rec.key() in self.records:
            return False
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a") as fh:
            fh.write(dumps(rec, indent=None) + "\n")
            fh.flush()
        self.records[rec.key()] = rec
        return True

    def all(self) -> list:
        return list(self.records.values())


class RunStore(JsonlStore):
    """One :class:`RunRecord` per line, keyed by :meth:`RunRecord.key` (network, solver, seed, budget
    and the operating point)."""

    kind = RunRecord


__all__ = ["JsonlStore", "RunStore"]
