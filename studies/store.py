"""Append-only JSONL checkpoint of finished runs, so interrupted work resumes without repeats."""
from __future__ import annotations

import json
from pathlib import Path


class RunStore:
    """One JSON record per line, keyed by the fields in ``key_fields``."""

    def __init__(self, path, key_fields=("network", "solver", "seed", "budget", "speed_m_s", "noise_intensity",
                                         "baseline_damping_Ns_per_m")):
        self.path = Path(path)
        self.key_fields = tuple(key_fields)
        self.records: dict[tuple, dict] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                line = line.strip()
                if not line:
                    continue
                try:
                    rec = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by an interruption: that run is redone
                self.records[self.key(rec)] = rec

    def key(self, rec: dict) -> tuple:
        return tuple(rec.get(k) for k in self.key_fields)

    def __contains__(self, key: tuple) -> bool:
        return key in self.records

    def get(self, key: tuple):
        return self.records.get(key)

    def add(self, rec: dict) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a") as fh:
            fh.write(json.dumps(rec) + "\n")
            fh.flush()
        self.records[self.key(rec)] = rec

    def all(self) -> list[dict]:
        return list(self.records.values())
