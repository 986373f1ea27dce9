"""The bench on a real Dask cluster (``dask scheduler`` and ``dask worker`` on 127.0.0.1): an outside
solver importable on the workers runs there, and a worker killed mid-bench loses and duplicates nothing."""
import json
import shutil
import threading
import time
from pathlib import Path

import pytest

from studies import bench
from test_atlas_dask import kill, real_cluster

pytestmark = [pytest.mark.dask, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two workers that can import ``random_search`` (the documented example)."""
    solver_dir = tmp_path / "solvers_here"
    solver_dir.mkdir()
    shutil.copy(ROOT / "docs" / "examples" / "random_search.py", solver_dir)
    with real_cluster(path=(ROOT, solver_dir)) as (address, workers):
        yield address, workers, solver_dir


def test_a_worker_killed_mid_bench_loses_nothing_and_duplicates_nothing(cluster, tmp_path, monkeypatch):
    address, workers, solver_dir = cluster
    monkeypatch.syspath_prepend(str(solver_dir))   # the client checks the spec before any run
    out = tmp_path / "b"
    problems = bench.problems("table2")
    solvers = ["pattern", "random_search:solve"]
    box = {}

    def go():
        box["res"] = bench.run_bench(problems, solvers, 1, out, scheduler=address, budget=150, progress=False)

    runner = threading.Thread(target=go)
    runner.start()
    store = out / "runs.jsonl"
    deadline = time.monotonic() + 180
    while not (store.exists() and len(store.read_text().splitlines()) >= 3):
        assert time.monotonic() < deadline and runner.is_alive(), "the bench did not start"
        time.sleep(0.05)
    kill(workers[0])
    runner.join(timeout=300)
    assert not runner.is_alive(), "the bench did not finish after the worker was killed"
    lines = [json.loads(x) for x in store.read_text().splitlines()]
    keys = [(d["problem"], d["solver"], d["seed"]) for d in lines]
    assert sorted(keys) == sorted((p.name, s, 0) for p in problems for s in solvers)   # each once, none lost
    records, info = box["res"]
    assert len(records) == 18 and not info["unresolved"]
    assert all((out / r.log).is_file() for r in records)
    outside = [r for r in records if r.solver == "random_search:solve"]
    assert all(r.failure is None and r.n_evals == r.claimed_n_evals == 150 for r in outside)
