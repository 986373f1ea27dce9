"""The atlas on a real Dask cluster started with the ``dask`` command-line tools on 127.0.0.1: the same
results as the local run, and no network lost or written twice when a worker dies mid-run."""

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from formulations.atlas import enumerate_networks
from formulations.operating_point import OperatingPoint
from studies.atlas import run_atlas, solve_networks

pytestmark = [pytest.mark.dask, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[1]
DASK = str(Path(sys.executable).parent / "dask")
SMALL = dict(max_reactive=2, starts=3, progress=False)
START_TIMEOUT_S = 60


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def spawn(*argv, path=(ROOT,)):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(map(str, path))}
    # a session of its own, so that the worker and its nanny die together
    return subprocess.Popen([DASK, *argv], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def kill(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)


def n_workers(address) -> int:
    from distributed import Client

    with Client(address, timeout=5) as c:
        return len(c.scheduler_info()["workers"])


@contextlib.contextmanager
def real_cluster(path=(ROOT,)):
    """A scheduler and two single-threaded worker processes whose ``PYTHONPATH`` is ``path``; yields
    (address, [worker processes]) and kills them all on exit."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [spawn("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", path=path)]
    try:
        workers = [spawn("worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", path=path)
                   for _ in range(2)]
        procs += workers
        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            try:
                if n_workers(address) == 2:
                    break
            except OSError:
                pass
            assert time.monotonic() < deadline, "the Dask cluster did not start in time"
            time.sleep(0.5)
        yield address, workers
    finally:
        for p in reversed(procs):
            kill(p)


@pytest.fixture
def cluster():
    """A scheduler and two single-threaded worker processes; yields (address, [worker processes])."""
    with real_cluster() as c:
        yield c


def test_the_cluster_gives_the_local_results(cluster, tmp_path):
    address, _ = cluster
    # the five networks of one reactive element against this process: the comparison needs no more (the
    # killed-worker test below runs the larger set on the same cluster)
    small = dict(SMALL, max_reactive=1)
    remote = run_atlas(scheduler=address, out_dir=tmp_path / "remote", **small)
    local = run_atlas(scheduler="sync", out_dir=tmp_path / "local", **small)
    assert remote.n_solved == local.n_solved == len(enumerate_networks(1))
    a, b = ({r.name: r for r in x.networks} for x in (remote, local))
    assert a.keys() == b.keys()
    for name in a:
        ra, rb = a[name], b[name]
        assert ra.feasible == rb.feasible, name
        if ra.J is None:
            assert rb.J is None, name
        else:
            assert abs(ra.J - rb.J) <= 1e-9 * abs(rb.J), (name, ra.J, rb.J)
        assert ra.reduces_to == rb.reduces_to and ra.positive_real == rb.positive_real, name
    # an infeasible network whose least-violating point moved with the number of BLAS threads (J 12.36
    # in a process with two, 9.67 on a worker with one) until every process had one (formulations.threads)
    net = [n for n in enumerate_networks(2) if n.name == "C1 + (R | L1)"]
    (a,), (b,) = (list(solve_networks(net, OperatingPoint.at(), starts=3, scheduler=s)) for s in (address, "sync"))
    assert not a.feasible and abs(a.J - b.J) <= 1e-9 * abs(b.J), (a.J, b.J)


def test_a_worker_killed_mid_run_loses_nothing(cluster, tmp_path):
    address, workers = cluster
    store = tmp_path / "atlas.jsonl"
    box = {}
    # one start per network: the bookkeeping is under test, not the optima
    runner = threading.Thread(target=lambda: box.update(result=run_atlas(scheduler=address, out_dir=tmp_path,
                                                                         **dict(SMALL, starts=1))))
    runner.start()
    total = len(enumerate_networks(2))
    deadline = time.monotonic() + 120
    # kill one worker once a few networks are in: it is busy with a task, whose result is lost with it
    while not (store.exists() and len(store.read_text().splitlines()) >= 3):
        assert time.monotonic() < deadline and runner.is_alive(), "the atlas did not start"
        time.sleep(0.05)
    done_before = len(store.read_text().splitlines())
    kill(workers[0])
    runner.join(timeout=180)
    assert not runner.is_alive(), "the atlas did not finish after the worker was killed"
    assert done_before < total
    names = [json.loads(line)["name"] for line in store.read_text().splitlines()]
    assert sorted(names) == sorted(n.name for n in enumerate_networks(2))  # each once, none lost
    result = box["result"]
    assert len(result.networks) == total and all(r is not None for r in result.networks)
    assert result.n_solved == total
