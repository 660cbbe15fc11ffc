"""The pandas frame functions against the array functions they wrap, and the version."""
import subprocess
import os

import numpy as np
import pandas as pd
import pytest

import repmon


@pytest.fixture(scope="module")
def fleet():
    rng = np.random.default_rng(5)
    n = 24
    return pd.DataFrame({
        "run": np.repeat(np.arange(n), 120),
        "tau": rng.gamma(4.0, 1.0, 120 * n),
        "speed": rng.normal(1.0, 0.2, 120 * n),
        "robot": np.repeat(np.where(np.arange(n) % 3 == 0, "A", "B"), 120),
        "shift": np.repeat(np.arange(n) // 8, 120),
    })


def test_version_is_the_programs():
    out = subprocess.run([os.environ["REPMON_EXE"], "--version"], capture_output=True,
                         text=True, check=True).stdout
    assert out.split() == ["repmon", repmon.__version__]


def test_monitor_frame_gives_the_arrays_numbers(fleet):
    options = dict(nominal=6, kappa=1.0, arl=200, design_paths=500)
    frame = repmon.monitor_frame(fleet, "tau", "run", keep=["shift"], **options)
    arrays = repmon.monitor(fleet["tau"].to_numpy(), [str(r) for r in fleet["run"]], **options)
    assert list(frame.columns) == ["execution", "distance_to_reference", "increment", "cusum",
                                   "alarm", "note", "shift"]
    assert list(frame["execution"]) == arrays["execution"]
    np.testing.assert_array_equal(frame["cusum"], arrays["cusum"])
    np.testing.assert_array_equal(frame["increment"], arrays["increment"])
    assert frame.attrs["summary"]["threshold"] == arrays["threshold"]
    assert frame.attrs["summary"]["threshold_design"] == arrays["threshold_design"]
    # Each execution's kept value is the one on its first row.
    np.testing.assert_array_equal(frame["shift"], np.arange(24) // 8)


def test_monitor_frame_per_stream(fleet):
    frame = repmon.monitor_frame(fleet, "tau", "run", stream="robot", keep=["shift"],
                                 speed="speed", weighting="sech-tanh", nominal=4,
                                 threshold=0.01)
    arrays = repmon.monitor(fleet["tau"].to_numpy(), fleet["run"].to_numpy(),
                            streams=fleet["robot"].to_numpy(), speed=fleet["speed"].to_numpy(),
                            weighting="sech-tanh", nominal=4, threshold=0.01)
    assert list(frame.columns[:2]) == ["robot", "execution"]
    assert frame.attrs["summary"]["streams"] == ["A", "B"] == arrays["streams"]
    for entry in arrays["per_stream"]:
        part = frame[frame["robot"] == entry["stream"]]
        assert list(part["execution"]) == entry["execution"]
        np.testing.assert_array_equal(part["cusum"], entry["cusum"])
        runs = np.array([int(e) for e in entry["execution"]])
        np.testing.assert_array_equal(part["shift"], runs // 8)
    assert [s["drift"] for s in frame.attrs["summary"]["per_stream"]] == \
        [s["drift"] for s in arrays["per_stream"]]


def test_labels_as_integers_strings_or_objects_give_one_result(fleet):
    values = fleet["tau"].to_numpy()
    runs = fleet["run"].to_numpy()
    results = [repmon.monitor(values, labels, nominal=5, threshold=0.01)
               for labels in (runs, runs.astype(np.uint16), runs.astype(str),
                              [str(r) for r in runs], runs.astype(object))]
    for r in results[1:]:
        assert r["execution"] == results[0]["execution"]
        np.testing.assert_array_equal(r["cusum"], results[0]["cusum"])
    # Non-ASCII labels come through as text.
    named = repmon.monitor(values, np.char.add("zyklus-ä", runs.astype(str)), nominal=5,
                           threshold=0.01)
    assert named["execution"][0] == "zyklus-ä0"


def test_a_missing_column_is_named(fleet):
    with pytest.raises(ValueError, match=r"value: no column 'torque' \(columns: run, tau"):
        repmon.monitor_frame(fleet, "torque", "run", nominal=5)
    with pytest.raises(ValueError, match="keep: no column 'station'"):
        repmon.monitor_frame(fleet, "tau", "run", keep=["station"], nominal=5)


def test_simulate_frame_holds_the_columns(source_dir):
    config = {"tasks": [source_dir + "/configs/tasks/pick-and-place.json"], "executions": 2,
              "seed": 3, "output_rate": 100}
    frame = repmon.simulate_frame(config)
    log = repmon.simulate(config)
    assert list(frame.columns) == list(log["columns"])
    for name, column in log["columns"].items():
        np.testing.assert_array_equal(frame[name].to_numpy(), column)
    assert frame.attrs["executions"] == log["executions"]
