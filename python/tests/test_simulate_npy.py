"""`repmon simulate --format npy`: numpy.load reads each column, and it holds the bits of the CSV."""
import csv

import numpy as np


def test_npy_columns_hold_the_csv_values(tmp_path, cli, source_dir):
    task = source_dir + "/configs/tasks/stop-and-go.json"
    (tmp_path / "c.json").write_text(
        '{"tasks": ["%s"], "executions": 2, "seed": 5, "wear": {"mode": "fixed", "value": 12}}' % task)
    cli("simulate", tmp_path / "c.json", "--out", tmp_path / "csv")
    cli("simulate", tmp_path / "c.json", "--out", tmp_path / "npy", "--format", "npy",
        "--columns", "execution,task,t,tau1,dphi2,wear")
    with open(tmp_path / "csv" / "executions.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for name in ["t", "tau1", "dphi2", "wear"]:
        column = np.load(tmp_path / "npy" / (name + ".npy"))
        assert column.dtype == np.float64 and column.shape == (len(rows),)
        # Python's float() rounds correctly and the CSV is shortest round-trip: equal bits.
        np.testing.assert_array_equal(column, [float(r[name]) for r in rows])
    execution = np.load(tmp_path / "npy" / "execution.npy")
    assert execution.dtype == np.int64
    np.testing.assert_array_equal(execution, [int(r["execution"]) for r in rows])
    task_names = np.load(tmp_path / "npy" / "task.npy")
    assert task_names.dtype.kind == "U"
    assert list(task_names) == [r["task"] for r in rows]
    assert sorted(p.name for p in (tmp_path / "npy").iterdir()) == [
        "dphi2.npy", "execution.npy", "executions.json", "t.npy", "task.npy", "tau1.npy", "wear.npy"]
