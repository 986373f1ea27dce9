"""Append-only JSONL checkpoint of finished runs, so interrupted work resumes without repeats."""
from __future__ import annotations

import json
from pathlib import Path

from .options import dumps
from .records import RunRecord


class RunStore:
    """One :class:`RunRecord` per line, keyed by :meth:`RunRecord.key` (network, solver, seed, budget
    and the operating point)."""

    def __init__(self, path):
        self.path = Path(path)
        self.records: dict[tuple, RunRecord] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                line = line.strip()
                if not line:
                    continue
                try:
                    rec = RunRecord.from_dict(json.loads(line))
                except json.JSONDecodeError:
                    continue  # a line cut short by an interruption: that run is redone
                self.records[rec.key()] = rec

    def __contains__(self, key: tuple) -> bool:
        return key in self.records

    def get(self, key: tuple) -> RunRecord | None:
        return self.records.get(key)

    def add(self, rec: RunRecord) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a") as fh:
            fh.write(dumps(rec, indent=None) + "\n")
            fh.flush()
        self.records[rec.key()] = rec

    def all(self) -> list[RunRecord]:
        return list(self.records.values())
