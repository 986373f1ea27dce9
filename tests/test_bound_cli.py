"""``hmdv bound``: the --json shape of issue 11, several speeds, the benchmark, bad input in one line
(exit 2), and the same results on a Dask LocalCluster as in-process."""

import json

import pytest

from formulations.operating_point import OperatingPoint
from studies.bound import run_bound
from studies.cli import main
from test_atlas_dask import cluster  # noqa: F401 -- a fixture: a scheduler and two workers of the dask tools

DEGREE_KEYS = {"n", "J", "rms", "admittance", "positive_real", "best_network", "gap"}
ACTIVE_KEYS = {"n", "J", "rms", "admittance"}
TINY = ["--scheduler", "sync", "--no-progress"]


@pytest.fixture(scope="module")
def atlas_file(tmp_path_factory):
    from test_bound_study import fake_atlas

    path = tmp_path_factory.mktemp("atlas") / "atlas.json"
    path.write_text(json.dumps(fake_atlas()))
    return path


def test_json_has_the_issues_shape(tmp_path, capsys, atlas_file):
    assert main(["bound", "--max-degree", "1", "--starts", "1", "--out", str(tmp_path), "--json",
                 "--atlas", str(atlas_file), *TINY]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) == {"operating_point", "degrees", "active", "wall_s"}
    assert [r["n"] for r in d["degrees"]] == [0, 1] and [r["n"] for r in d["active"]] == [0, 1]
    for r in d["degrees"]:
        assert set(r) == DEGREE_KEYS and set(r["admittance"]) == {"num", "den"}
        assert set(r["best_network"]) == {"name", "J", "box"} and r["best_network"]["box"] == "wide"
        assert r["gap"] == pytest.approx(r["best_network"]["J"] / r["J"] - 1)
        assert r["admittance"]["den"][0] == 1.0  # monic, descending powers of s
    assert all(set(r) == ACTIVE_KEYS for r in d["active"])
    assert d["operating_point"]["speed_m_s"] == 20.0


def test_several_speeds_print_a_list(tmp_path, capsys):
    assert main(["bound", "--max-degree", "0", "--starts", "0", "--no-active", "--speed", "10,30",
                 "--out", str(tmp_path), "--json", *TINY]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [r["operating_point"]["speed_m_s"] for r in d] == [10.0, 30.0]
    assert (tmp_path / "10ms" / "bound.md").exists() and (tmp_path / "30ms" / "bound.json").exists()
    assert d[0]["active"] == [] and d[0]["degrees"][0]["best_network"] is None


def test_bench_prints_time_and_iterations(capsys):
    assert main(["bound", "--bench", "--max-degree", "1", "--starts", "1", "--no-active", *TINY]) == 0
    out = capsys.readouterr().out
    assert "wall" in out and "IPOPT iterations per solve" in out and "solves" in out


@pytest.mark.parametrize("argv", [
    ["--speed", "abc"], ["--speed", "-3"], ["--speed", ","], ["--atlas", "/nonexistent/atlas.json"],
    ["--max-degree", "-1"], ["--starts", "x"], ["--motor-constant", "0"],
])
def test_bad_input_is_one_line_and_exit_2(argv, capsys):
    try:
        status = main(["bound", *argv, *TINY])
    except SystemExit as exc:  # argparse's own errors
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1


@pytest.mark.dask
@pytest.mark.slow
def test_a_local_cluster_gives_the_in_process_results(tmp_path):
    kw = dict(max_degree=1, starts=2, active=True, progress=False, point=OperatingPoint.at())
    local = run_bound(scheduler=None, out_dir=tmp_path / "dask", **kw)
    sync = run_bound(scheduler="sync", out_dir=tmp_path / "sync", **kw)
    assert local.scheduler.startswith("LocalCluster") and local.n_solved == sync.n_solved
    assert [d.J for d in local.degrees + local.active] == pytest.approx([d.J for d in sync.degrees + sync.active],
                                                                         rel=1e-12)


@pytest.mark.dask
@pytest.mark.slow
def test_a_real_dask_cluster_gives_the_in_process_results(tmp_path, cluster):
    """On a scheduler and two workers started with the ``dask`` tools (the fixture of test_atlas_dask.py)."""
    address, _ = cluster
    kw = dict(max_degree=1, starts=2, active=False, progress=False)
    remote = run_bound(scheduler=address, out_dir=tmp_path / "remote", **kw)
    sync = run_bound(scheduler="sync", out_dir=tmp_path / "sync", **kw)
    assert remote.scheduler == address and remote.n_solved == sync.n_solved
    assert [d.J for d in remote.degrees] == pytest.approx([d.J for d in sync.degrees], rel=1e-12)
