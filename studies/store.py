"""Append-only JSONL checkpoints, so interrupted work resumes without repeats.

Only the process that runs the work writes the file (Dask workers return their results), so
nothing depends on a shared file system. A line cut short by an interruption is skipped and its
work done again; a key already stored is never written twice.

A record's key holds everything that produced it (the operating point, the budget, the seed...),
so work at another operating point is simply not found and is computed afresh, beside the old
lines. A line that is JSON but not a record this version can read (a file of another version, or
another kind of checkpoint) is refused with a :class:`~studies.files.FileProblem` naming the file
and the line: appending to it would leave a file that no version reads whole, and skipping it
would hide finished work; moving the file away (or another ``--out``) is the user's choice.
"""
from __future__ import annotations

import json
import lzma
from pathlib import Path

from .files import FileProblem
from .options import dumps
from .records import RunRecord


class JsonlStore:
    """Typed results in ``path``, one per line, keyed by their ``key()``; ``kind`` has ``from_dict``."""

    kind: type = RunRecord

    def __init__(self, path):
        self.path = Path(path)
        self.records: dict[tuple, object] = {}
        #: the file ends in a line cut short: the next record starts on a new line
        self._torn = False
        if self.path.exists():
            text = self._read()
            self._torn = bool(text) and not text.endswith("\n")
            for number, line in enumerate(text.splitlines(), 1):
                if not line.strip():
                    continue
                try:
                    data = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by an interruption: that work is redone
                self._keep(data, number)

    def _read(self) -> str:
        try:
            if self.path.suffix == ".xz":       # an archive (read only): see studies.atlas.store
                with lzma.open(self.path, "rt", encoding="utf-8") as fh:
                    return fh.read()
            return self.path.read_text(encoding="utf-8")
        except (lzma.LZMAError, EOFError) as exc:
            raise FileProblem(f"checkpoint archive {self.path} is not a whole xz file ({exc})") from None
        except OSError as exc:
            raise FileProblem(f"cannot read checkpoint {self.path}: {exc.strerror or type(exc).__name__}") from None
        except UnicodeDecodeError:
            raise FileProblem(f"checkpoint {self.path} is not a JSONL checkpoint (not UTF-8 text); move it away "
                              "or choose another --out") from None

    def _keep(self, data, number: int):
        try:
            if not isinstance(data, dict):
                raise TypeError("not a JSON object")
            rec = self.kind.from_dict(data)
            key = rec.key()
        except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
            what = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            raise FileProblem(f"checkpoint {self.path} line {number} is not a {self.kind.__name__} this version "
                              f"reads ({what}); move the file away or choose another --out") from None
        self.records.setdefault(key, rec)

    def __contains__(self, key: tuple) -> bool:
        return key in self.records

    def get(self, key: tuple):
        return self.records.get(key)

    def add(self, rec) -> bool:
        """Append ``rec`` unless its key is stored already; True if it was written."""
        if rec.key() in self.records:
            return False
        line = dumps(rec, indent=None) + "\n"
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with self.path.open("a", encoding="utf-8") as fh:
                fh.write(("\n" if self._torn else "") + line)
                fh.flush()
        except OSError as exc:
            raise FileProblem(f"cannot write checkpoint {self.path}: {exc.strerror or type(exc).__name__}") from None
        self._torn = False
        self.records[rec.key()] = rec
        return True

    def all(self) -> list:
        return list(self.records.values())


class RunStore(JsonlStore):
    """One :class:`RunRecord` per line, keyed by :meth:`RunRecord.key` (network, solver, seed, budget
    and the operating point)."""

    kind = RunRecord


def copy_records(sources, target: JsonlStore, keep) -> int:
    """Append to ``target`` the records of the checkpoint files ``sources`` that ``keep`` accepts and
    ``target`` lacks, so that work another run finished is read instead of done again (each record
    keeps what produced it). Missing files are skipped; returns how many records were copied."""
    copied = 0
    for path in sources:
        if Path(path) == target.path or not Path(path).exists():
            continue
        for rec in type(target)(path).all():
            copied += bool(keep(rec) and target.add(rec))
    return copied


__all__ = ["JsonlStore", "RunStore", "copy_records"]
