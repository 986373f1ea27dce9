"""The atlas checkpoint: one :class:`NetworkResult` per line of ``atlas.jsonl`` (see :mod:`studies.store`),
and its archive: the checkpoint and the exact checks, xz-compressed, to ship a run and resume from it
(``hmdv atlas --resume-from DIR``).
"""
from __future__ import annotations

import lzma
from pathlib import Path

from ..files import FileProblem
from ..store import JsonlStore, copy_records
from .exact_check import ExactStore
from .record import NetworkResult


class AtlasStore(JsonlStore):
    """The results keyed by :meth:`NetworkResult.key` (name, operating point, starts, seed, iteration
    limit, route)."""

    kind = NetworkResult


#: the checkpoints of an atlas run's folder, each archived as NAME.xz
CHECKPOINTS: dict[str, type[JsonlStore]] = {"atlas.jsonl": AtlasStore, "atlas_exact.jsonl": ExactStore}


def export_archive(run_dir, archive_dir) -> dict:
    """Write ``archive_dir/NAME.xz`` of each checkpoint of the atlas run in ``run_dir``; {name: records}."""
    run_dir, archive_dir = Path(run_dir), Path(archive_dir)
    archive_dir.mkdir(parents=True, exist_ok=True)
    counts = {}
    for name in CHECKPOINTS:
        src = run_dir / name
        if not src.exists():
            continue
        counts[name] = len(CHECKPOINTS[name](src).all())     # refuses a file this version cannot read
        with lzma.open(archive_dir / f"{name}.xz", "wb", preset=9 | lzma.PRESET_EXTREME) as fh:
            fh.write(src.read_bytes())
    return counts


def import_archive(archive_dir, run_dir) -> dict:
    """Append the records of ``archive_dir``'s archives to the checkpoints in ``run_dir`` that lack them (a
    run there then resumes from them); {name: records copied}.

    Examples
    --------
    >>> import tempfile
    >>> from studies.atlas import run_atlas
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = run_atlas(max_reactive=0, starts=1, scheduler="sync", out_dir=f"{d}/a", progress=False, write=False)
    ...     _ = export_archive(f"{d}/a", f"{d}/ship")
    ...     copied = import_archive(f"{d}/ship", f"{d}/b")
    ...     again = run_atlas(max_reactive=0, starts=1, scheduler="sync", out_dir=f"{d}/b", progress=False, write=False)
    >>> copied, again.n_solved
    ({'atlas.jsonl': 1, 'atlas_exact.jsonl': 1}, 0)
    """
    archive_dir, run_dir = Path(archive_dir), Path(run_dir)
    found = [name for name in CHECKPOINTS if (archive_dir / f"{name}.xz").is_file()]
    if not found:
        raise FileProblem(f"{archive_dir} holds no atlas archive ({', '.join(f'{n}.xz' for n in CHECKPOINTS)})")
    return {name: copy_records([archive_dir / f"{name}.xz"], CHECKPOINTS[name](run_dir / name), lambda rec: True)
            for name in found}


__all__ = ["AtlasStore", "CHECKPOINTS", "export_archive", "import_archive"]
