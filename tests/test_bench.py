"""The bench and Table 2 studies: resuming, success rates, table contents."""
import json


import studies.bench as bench
from formulations.operating_point import OperatingPoint
from formulations.paper.data import TABLE2_SI
from studies.cli import main
from studies.records import RunRecord
from studies.table2 import table2


def test_bench_resumes_without_redoing_finished_runs(tmp_path, monkeypatch, capsys):
    argv = ["bench", "--networks", "Z7,Z9", "--solvers", "ipopt", "--seeds", "1", "--out", str(tmp_path),
            "--no-progress", "--json"]
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)
    lines = (tmp_path / "runs.jsonl").read_text().splitlines()
    assert len(lines) == 2
    # an interruption: the second run's line is cut short
    (tmp_path / "runs.jsonl").write_text(lines[0] + "\n" + lines[1][:40])
    calls = []
    real = bench.run
    monkeypatch.setattr(bench, "run", lambda *a, **k: calls.append(a[:2]) or real(*a, **k))
    assert main(argv) == 0
    second = json.loads(capsys.readouterr().out)
    assert calls == [("Z9", "ipopt")]
    assert second["networks"]["Z7"]["best_J"] == first["networks"]["Z7"]["best_J"]
    assert set(second["solvers"]["ipopt"]) >= {"success_rate", "median_evals", "median_wall_s"}
    assert (tmp_path / "data_profile.png").exists() and (tmp_path / "performance_profile.png").exists()


def test_success_rate_counts_only_runs_within_tolerance_of_best():
    def rec(net, solver, J, feasible=True):
        return RunRecord(network=net, netlist=None, solver=solver, seed=0, budget=None, point=OperatingPoint.at(),
                         values={"R": 1.0}, rms=None, baseline_rms={}, J=J, g=None, feasible=feasible,
                         violation=None, n_evals=100, wall_s=1.0, history=((10, J * 1.1), (50, J)))

    records = [rec("A", "good", 1.0), rec("A", "bad", 1.01), rec("B", "good", 2.0), rec("B", "bad", 2.0001),
               rec("C", "good", 5.0, feasible=False)]
    s = bench.summary(records)
    assert s["networks"]["A"]["best_J"] == 1.0 and s["networks"]["C"]["best_J"] is None
    assert s["solvers"]["good"]["success_rate"] == 1.0
    assert s["solvers"]["bad"]["success_rate"] == 0.5      # 2.0001 is within 1e-4 of 2.0, 1.01 is not
    assert s["solvers"]["good"]["median_evals"] == 50


def test_table2_rows_flag_bounds_and_mark_infeasible(tmp_path):
    rows = table2(tmp_path, solvers=("ipopt",), networks=("Z7", "Z1"), progress=False)
    by = {r.network: r for r in rows}
    assert rows[0].network == "Z0*" and rows[0].feasible and rows[0].J < 1
    z7, z1 = by["Z7"], by["Z1"]
    assert z7.feasible and z7.J < 1
    assert z7.bounds  # the optimum sits on the box: at least one element is flagged
    for k, side in z7.bounds.items():
        assert side in ("lower", "upper")
    assert not z1.feasible and z1.J is None       # never shown as an optimum
    assert "infeasible" in (tmp_path / "table2.md").read_text()
    assert z7.paper_values_in_model.values == TABLE2_SI["Z7"]
    data = json.loads((tmp_path / "table2.json").read_text())
    assert [d["network"] for d in data] == ["Z0*", "Z7", "Z1"]
    assert set(data[0]) >= {"network", "values", "rms", "J", "solver"}


def _record(network, J, feasible, violation, point=None, seed=0):
    rms = {"BA": 1.3, "SWS": 0.012, "DTL": 1000.0 * J}
    return RunRecord(network=network, netlist=None, solver="ipopt", seed=seed, budget=None,
                     point=point or OperatingPoint.at(), values=dict(TABLE2_SI[network]), rms=rms,
                     baseline_rms={"BA": 1.34, "SWS": 0.0147, "DTL": 1000.0}, J=J, g=(0.1, -0.2, -0.3),
                     feasible=feasible, violation=violation, n_evals=7)


def test_table2_json_says_feasible_and_nulls_the_J_of_an_infeasible_row(tmp_path, monkeypatch, capsys):
    import studies.commands.table2 as command

    # the least-violating Z1 run has J = 10 at an infeasible point; it must not read as an optimum
    records = [_record("Z7", 0.9, True, 0.0), _record("Z1", 10.0, False, 0.25),
               _record("Z1", 12.0, False, 0.75, seed=1)]
    real = command.table2
    monkeypatch.setattr(command, "table2", lambda out, solvers, **kw: real(out, solvers, networks=("Z7", "Z1"),
                                                                            records=records, **kw))
    argv = ["table2", "--solvers", "ipopt", "--out", str(tmp_path), "--no-progress", "--no-passivity", "--json"]
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    written = json.loads((tmp_path / "table2.json").read_text())
    for rows in (printed, written):
        by = {r["network"]: r for r in rows}
        assert all("feasible" in r and "violation" in r for r in rows)
        assert by["Z1"]["feasible"] is False and by["Z1"]["J"] is None and by["Z1"]["violation"] == 0.25
        assert by["Z7"]["feasible"] is True and by["Z7"]["J"] == 0.9
    assert "least violation 0.25" in (tmp_path / "table2.md").read_text()


def test_run_store_key_is_the_operating_point_and_old_flat_records_load(tmp_path):
    from studies.store import RunStore

    store = RunStore(tmp_path / "runs.jsonl")
    a = _record("Z7", 0.9, True, 0.0)
    b = _record("Z7", 0.8, True, 0.0, point=OperatingPoint.at(noise_intensity=0.5))
    store.add(a)
    store.add(b)
    again = RunStore(tmp_path / "runs.jsonl")
    assert len(again.all()) == 2 and again.get(a.key()) == a and again.get(b.key()) == b
    flat = {k: v for k, v in a.to_dict().items() if k != "operating_point"}   # a record of before the point
    assert RunRecord.from_dict(flat).key() == a.key()
    extended = {**a.to_dict(), "starts": [1, 2]}                             # keys a caller added are kept
    assert RunRecord.from_dict(extended).to_dict()["starts"] == [1, 2]


def test_atlas3_suite_is_the_57_irreducible_networks_of_at_most_three_reactive_elements():
    members = bench.suite("atlas3")
    assert len(members) == 57                                  # the count the issue states
    assert all(m.irreducible and m.n_L + m.n_C <= 3 for m in members)
    assert len({m.netlist for m in members}) == 57


def test_suite_best_known_comes_from_an_atlas_at_the_same_operating_point(tmp_path):
    point = OperatingPoint.at()

    def rec(net, solver, J):
        return RunRecord(network=net, netlist=net, solver=solver, seed=0, budget=None, point=point,
                         values={"R": 1.0}, rms=None, baseline_rms={}, J=J, g=None, feasible=True,
                         violation=None, n_evals=100, wall_s=1.0, history=((50, J),))

    records = [rec("a-b:R", "s", 1.0), rec("a-b:R a-b:C1", "s", 0.9)]
    atlas = {"operating_point": point.to_dict(),
             "networks": [{"netlist": "a-b:R", "J": 0.5, "feasible": True},
                          {"netlist": "a-b:R a-b:C1", "J": 0.95, "feasible": True},
                          {"netlist": "a-b:L1", "J": 0.1, "feasible": True}]}
    path = tmp_path / "atlas.json"
    path.write_text(json.dumps(atlas))
    reference = bench.atlas_reference(path, point)
    s = bench.summary(records, reference, labels={"a-b:R": "R", "a-b:R a-b:C1": "R | C1"})
    assert s["networks"]["a-b:R"] == {"best_J": 0.5, "name": "R", "best_J_from": "atlas"}
    assert s["networks"]["a-b:R a-b:C1"] == {"best_J": 0.9, "name": "R | C1", "best_J_from": "runs"}
    assert "a-b:L1" not in s["networks"]                       # the atlas's other networks are not problems here
    assert s["solvers"]["s"]["success_rate"] == 0.5            # J = 1.0 is not within 1e-4 of the atlas's 0.5
    assert bench.atlas_reference(path, point.replace(speed_m_s=10.0)) == {}
    assert bench.atlas_reference(tmp_path / "missing.json", point) == {}
