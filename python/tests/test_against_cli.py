"""Each binding against the `repmon` program on the same data: identical numbers."""
import csv
import json
import os

import numpy as np
import pytest
from scipy import stats

import repmon


def write_column(path, name, values):
    with open(path, "w") as f:
        f.write(name + "\n")
        for v in values:
            f.write(repr(float(v)) + "\n")  # shortest round-trip text, as repmon writes it


def read_table(text):
    return list(csv.DictReader(text.splitlines()))


@pytest.fixture(scope="module")
def samples():
    rng = np.random.default_rng(12)
    return rng.normal(1.0, 0.5, 800), rng.normal(1.2, 0.6, 700)


def test_density_matches_the_cli(tmp_path, cli, samples):
    write_column(tmp_path / "a.csv", "tau", samples[0])
    rows = read_table(cli("density", "--input", tmp_path / "a.csv", "--grid-size", 257))
    d = repmon.density(samples[0], grid_size=257)
    np.testing.assert_array_equal(d.x, [float(r["x"]) for r in rows])
    np.testing.assert_array_equal(d.density, [float(r["density"]) for r in rows])


def test_distance_matches_the_cli(tmp_path, cli, samples):
    write_column(tmp_path / "a.csv", "tau", samples[0])
    write_column(tmp_path / "b.csv", "tau", samples[1])
    for metric in ("hellinger", "kl", "js", "tv", "bhattacharyya", "wasserstein", "ks"):
        out = json.loads(cli("distance", "--input", tmp_path / "a.csv", "--reference",
                             tmp_path / "b.csv", "--metric", metric))
        assert repmon.distance(samples[0], samples[1], metric) == out["value"]
    # Two estimates on one grid give the same value as the arrays.
    grid = np.linspace(-2.0, 4.0, 512)
    a, b = repmon.density(samples[0], grid), repmon.density(samples[1], grid)
    assert abs(repmon.distance(a, b) - repmon.distance(samples[0], samples[1])) < 0.01


def test_cusum_matches_the_cli(tmp_path, cli):
    increments = np.abs(np.random.default_rng(5).normal(0.01, 0.004, 40))
    increments[25:] += 0.03
    write_column(tmp_path / "s.csv", "increment", increments)
    rows = read_table(cli("cusum", "--input", tmp_path / "s.csv", "--nominal", 10,
                          "--threshold", 0.02))
    r = repmon.cusum(increments, nominal=10, threshold=0.02)
    np.testing.assert_array_equal(r["statistic"], [float(x["statistic"]) for x in rows])
    np.testing.assert_array_equal(r["alarm"], [x["alarm"] == "1" for x in rows])
    assert r["first_alarm"] == next(i for i, x in enumerate(rows) if x["alarm"] == "1")
    # nominal counts executions: 10 of them are the first 9 increments.
    nominal = increments[:9]
    assert r["drift"] == pytest.approx(nominal.mean() + 3 * nominal.std(ddof=1), rel=1e-12)
    assert repmon.cusum(increments, nominal_increments=9, threshold=0.02)["drift"] == r["drift"]
    # A threshold designed for an average run length: the same h as the CLI's.
    for method in ("gamma", "gaussian"):
        cli("cusum", "--input", tmp_path / "s.csv", "--nominal", 10, "--arl", 2000,
            "--arl-method", method, "--summary", tmp_path / "summary.json")
        h = json.loads((tmp_path / "summary.json").read_text())["threshold"]
        assert repmon.cusum(increments, nominal=10, arl=2000, arl_method=method)["threshold"] == h


SHORT_TASK = {"name": "short", "start": [0.2, -0.3], "initial_dwell": 0.1,
              "moves": [{"target": [0.6, -0.7], "dwell": 0.1}, {"target": [0.2, -0.3], "dwell": 0.1}]}


@pytest.fixture(scope="module")
def simulated(tmp_path_factory, cli):
    folder = tmp_path_factory.mktemp("simulated")
    (folder / "task.json").write_text(json.dumps(SHORT_TASK))
    config = {"tasks": ["task.json"], "executions": 8, "seed": 4,
              "temperature": {"mode": "uniform", "low": 30, "high": 60},
              "wear": {"mode": "profile", "w0": 0, "wf": 40, "jm": 5, "b": 1}}
    (folder / "config.json").write_text(json.dumps(config))
    cli("simulate", folder / "config.json", "--out", folder / "out", "--threads", 2)
    return folder, config


def test_simulate_matches_the_cli(simulated):
    folder, config = simulated
    r = repmon.simulate(config, threads=1, base_dir=str(folder))
    with open(folder / "out" / "executions.csv") as f:
        rows = list(csv.DictReader(f))
    for name in ("t", "tau1", "tau2", "dphi1", "phi2", "q1", "temperature", "wear"):
        np.testing.assert_array_equal(r["columns"][name], [float(x[name]) for x in rows], err_msg=name)
    np.testing.assert_array_equal(r["columns"]["execution"], [int(x["execution"]) for x in rows])
    with open(folder / "out" / "executions.json") as f:
        assert r["executions"] == json.load(f)


@pytest.mark.parametrize("skip, reference, grid_policy",
                         [(0, "first", "commissioning"), (1, "pooled", "commissioning"),
                          (0, "first", "look-ahead")])
def test_monitor_matches_the_cli(simulated, cli, skip, reference, grid_policy):
    folder, _ = simulated
    log = folder / "out" / "executions.csv"
    rows = read_table(cli("monitor", "--input", log, "--value-column", "tau1", "--group-column",
                          "execution", "--speed-column", "dphi1", "--weighting", "sech-tanh",
                          "--nominal", 4, "--threshold", 0.05, "--skip", skip,
                          "--reference", reference, "--grid-policy", grid_policy))
    with open(log) as f:
        table = list(csv.DictReader(f))
    values = np.array([float(x["tau1"]) for x in table])
    speed = np.array([float(x["dphi1"]) for x in table])
    r = repmon.monitor(values, [x["execution"] for x in table], speed=speed, weighting="sech-tanh",
                       skip=skip, nominal=4, reference=reference, threshold=0.05,
                       grid_policy=grid_policy)
    assert r["execution"] == [x["execution"] for x in rows]
    np.testing.assert_array_equal(r["distance_to_reference"],
                                  [float(x["distance_to_reference"]) for x in rows])
    np.testing.assert_array_equal(r["increment"][1:], [float(x["increment"]) for x in rows[1:]])
    np.testing.assert_array_equal(r["cusum"], [float(x["cusum"]) for x in rows])
    np.testing.assert_array_equal(r["alarm"], [x["alarm"] == "1" for x in rows])


def test_monitor_leaves_out_as_the_cli_does(tmp_path, cli):
    # Missing values, a constant execution and an automatic grid: the CLI's flags as keywords.
    rng = np.random.default_rng(11)
    groups, values = [], []
    for j in range(9):
        x = rng.normal(0.05 * max(0, j - 4), 0.001 if j == 6 else 1.0, 80)
        if j == 6:
            x[:] = 2.5
        x[[3, 40]] = np.nan
        groups += [f"e{j}"] * 80
        values += list(x)
    values = np.array(values)
    with open(tmp_path / "log.csv", "w") as f:
        f.write("g,y\n")
        for g, v in zip(groups, values):
            f.write(f"{g},{'NA' if np.isnan(v) else repr(v)}\n")
    rows = read_table(cli("monitor", "--input", tmp_path / "log.csv", "--value-column", "y",
                          "--group-column", "g", "--missing", "skip", "--on-degenerate", "skip",
                          "--grid-size", "auto", "--nominal", 4, "--threshold", 0.1,
                          "--bandwidth", 0.01))
    r = repmon.monitor(values, groups, missing="skip", on_degenerate="skip", grid_size="auto",
                       nominal=4, threshold=0.1, bandwidth=0.01)
    assert r["grid_size"] > 1024  # a bandwidth of 0.01 needs a finer grid than the default
    assert r["execution"] == [x["execution"] for x in rows]
    assert r["note"] == [x["note"] for x in rows]
    assert r["note"][6].startswith("left out: all 78 samples are equal")

    def number(cell):
        return float(cell) if cell else np.nan
    for column in ("distance_to_reference", "increment", "cusum"):
        np.testing.assert_array_equal(r[column][1:], [number(x[column]) for x in rows[1:]])
    with pytest.raises(ValueError, match="missing='skip'"):
        repmon.monitor(values, groups, on_degenerate="skip")
    with pytest.raises(ValueError, match="grid_size"):
        repmon.monitor(values, groups, missing="skip", grid_size="fine")


def test_monitor_with_tasks_matches_the_cli(tmp_path, cli):
    rng = np.random.default_rng(3)
    pattern = "ABBABAABBABABAAB"
    groups, tasks, values = [], [], []
    for j, task in enumerate(pattern):
        wear = 0.4 * max(0, j - 9)
        x = rng.normal(0.0 if task == "A" else 4.0, 1.0 if task == "A" else 0.5, 300) + wear
        groups += [f"r{j}"] * 300
        tasks += [task] * 300
        values += list(x)
    with open(tmp_path / "log.csv", "w") as f:
        f.write("run,task,torque\n")
        for g, t, v in zip(groups, tasks, values):
            f.write(f"{g},{t},{v!r}\n")
    rows = read_table(cli("monitor", "--input", tmp_path / "log.csv", "--value-column", "torque",
                          "--group-column", "run", "--task-column", "task", "--nominal", 4,
                          "--arl", 5000, "--arl-method", "gamma"))
    # (4 nominal executions are too few for the resampled design at kappa 3: none of their
    # distances exceeds the drift.)
    r = repmon.monitor(np.array(values), groups, tasks=tasks, nominal=4, arl=5000,
                       arl_method="gamma")
    assert [t["task"] for t in r["tasks"]] == ["A", "B"]
    assert "drift" not in r
    np.testing.assert_array_equal(r["distance_to_reference"],
                                  [float(x["distance_to_reference"]) for x in rows])
    np.testing.assert_array_equal(r["cusum"], [float(x["cusum"]) for x in rows])
    np.testing.assert_array_equal(r["alarm"], [x["alarm"] == "1" for x in rows])
    # Each task's first execution (r0 for A, r1 for B) ends no increment.
    assert np.isnan(r["increment"][0]) and np.isnan(r["increment"][1])
    assert rows[1]["increment"] == ""


def test_run_matches_the_cli(tmp_path, cli, source_dir):
    config_path = os.path.join(source_dir, "configs", "quick", "wear-test.json")
    cli("run", config_path, "--out", tmp_path / "cli", "--no-figures", "--threads", 2)
    with open(config_path) as f:
        config = json.load(f)
    summary = repmon.run(config, threads=1, base_dir=os.path.dirname(config_path))
    with open(tmp_path / "cli" / "summary.json") as f:
        assert summary == json.load(f)
    # With `out` the tables stay there.
    repmon.run(config, out=str(tmp_path / "py"), base_dir=os.path.dirname(config_path))
    assert (tmp_path / "py" / "summary.json").exists()


def test_a_sweep_runs_and_matches_the_cli(tmp_path, cli, source_dir):
    config = {"study": "wear-test", "task": "../tasks/pick-and-place.json", "executions": 12,
              "nominal_executions": 4, "wear_profile": {"w0": 0, "wf": 50, "jm": 6, "b": 1},
              "sweep": {"parameters": [{"path": "/seed", "values": [1, 2]}]}}
    sweeps = os.path.join(source_dir, "configs", "sweeps")
    summary = repmon.run(config, out=str(tmp_path / "py"), base_dir=sweeps, threads=1)
    with open(tmp_path / "py" / "summary.json") as f:
        assert summary == json.load(f)
    # The CLI on the same config, written where its relative task path resolves alike.
    (tmp_path / "configs" / "sweeps").mkdir(parents=True)
    (tmp_path / "configs" / "tasks").symlink_to(os.path.join(source_dir, "configs", "tasks"))
    path = tmp_path / "configs" / "sweeps" / "sweep.json"
    path.write_text(json.dumps(config))
    cli("run", path, "--out", tmp_path / "cli", "--no-figures", "--threads", 2)
    with open(tmp_path / "py" / "cases.csv") as a, open(tmp_path / "cli" / "cases.csv") as b:
        assert a.read() == b.read()


def test_pandas_columns_work_as_arrays():
    pd = pytest.importorskip("pandas")
    rng = np.random.default_rng(1)
    frame = pd.DataFrame({"tau": rng.normal(size=600), "execution": np.repeat(np.arange(6), 100)})
    from_frame = repmon.monitor(frame["tau"], frame["execution"], nominal=3)
    from_arrays = repmon.monitor(frame["tau"].to_numpy(), list(frame["execution"]), nominal=3)
    np.testing.assert_array_equal(from_frame["distance_to_reference"],
                                  from_arrays["distance_to_reference"])


def test_resampled_design_with_guarantee_matches_the_cli(tmp_path, cli):
    rng = np.random.default_rng(11)
    groups, values = [], []
    for j in range(40):
        groups += [f"e{j}"] * 200
        values += list(rng.gamma(4.0, 1.0, 200))
    with open(tmp_path / "log.csv", "w") as f:
        f.write("run,torque\n")
        for g, v in zip(groups, values):
            f.write(f"{g},{v!r}\n")
    cli("monitor", "--input", tmp_path / "log.csv", "--value-column", "torque", "--group-column",
        "run", "--nominal", 30, "--kappa", 1, "--arl", 200, "--arl-guarantee", 0.9,
        "--bootstrap-replicates", 20, "--reset-after-alarm", "--output", tmp_path / "out.csv",
        "--summary", tmp_path / "summary.json")
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    r = repmon.monitor(np.array(values), groups, nominal=30, kappa=1.0, arl=200,
                       arl_guarantee=0.9, bootstrap_replicates=20, reset_after_alarm=True)
    assert r["threshold_design"] == summary["threshold_design"]
    assert r["threshold"] == summary["threshold"]
    design = summary["threshold_design"]
    assert design["method"] == "resampled"
    assert design["guarantee"]["adjusted_threshold"] == summary["threshold"]
    assert design["guarantee"]["unadjusted_threshold"] == design["simulation"]["threshold"]
    # The bootstrap's CARLs of the adjusted chart: ordered, and the share reaching the target
    # at least the coverage asked for (20 replicates: 18 or more).
    carl = design["guarantee"]["bootstrap_carl_quantiles"]
    assert carl["q10"] <= carl["q50"] <= carl["q90"]
    assert 0.9 <= design["guarantee"]["bootstrap_share_reaching"] <= 1.0
    assert design["commissioning_diagnostics"][0]["increments"] == 29
    # Sen's slope of the 29 nominal increments and its 99 % interval, as SciPy computes them.
    sen = stats.theilslopes(np.array(r["increment"][1:30]), alpha=0.99)
    diagnostics = design["commissioning_diagnostics"][0]
    scale = np.ptp(r["increment"][1:30])
    assert abs(diagnostics["trend_slope"] - sen.slope) <= 1e-12 * scale
    np.testing.assert_allclose(diagnostics["trend_slope_interval"], [sen.low_slope, sen.high_slope],
                               rtol=0, atol=1e-12 * scale)
    rows = read_table((tmp_path / "out.csv").read_text())
    np.testing.assert_array_equal(r["cusum"], [float(x["cusum"]) for x in rows])
    # A neighbourhood given: the same design on both sides, and the summary says which.
    cli("monitor", "--input", tmp_path / "log.csv", "--value-column", "torque", "--group-column",
        "run", "--nominal", 30, "--kappa", 1, "--arl", 200, "--design-neighbours", 5,
        "--output", tmp_path / "near.csv", "--summary", tmp_path / "near.json")
    with open(tmp_path / "near.json") as f:
        near = json.load(f)
    r = repmon.monitor(np.array(values), groups, nominal=30, kappa=1.0, arl=200,
                       design_neighbours=5)
    assert r["threshold_design"] == near["threshold_design"]
    assert near["threshold_design"]["neighbours"] == [5]


def test_streams_match_the_cli_stream_column(tmp_path, cli):
    rng = np.random.default_rng(11)
    streams, groups, values = [], [], []
    for j in range(12):
        for name, level in (("A", 0.0), ("B", 0.5), ("C", 1.0)):
            streams += [name] * 80
            groups += [f"e{j}"] * 80
            values += list(rng.normal(level + (0.3 if name == "B" and j > 8 else 0.0), 1.0, 80))
    with open(tmp_path / "fleet.csv", "w") as f:
        f.write("robot,run,torque\n")
        for s_, g, v in zip(streams, groups, values):
            f.write(f"{s_},{g},{v!r}\n")
    cli("monitor", "--input", tmp_path / "fleet.csv", "--value-column", "torque", "--group-column",
        "run", "--stream-column", "robot", "--nominal", 6, "--kappa", 1, "--arl", 200,
        "--output", tmp_path / "out.csv", "--summary", tmp_path / "summary.json")
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    r = repmon.monitor(np.array(values), groups, streams=streams, nominal=6, kappa=1.0, arl=200)
    assert r["streams"] == ["A", "B", "C"]
    assert r["executions"] == summary["executions"] and r["alarms"] == summary["alarms"]
    rows = read_table((tmp_path / "out.csv").read_text())
    for mine, theirs in zip(r["per_stream"], summary["per_stream"]):
        assert mine["stream"] == theirs["stream"]
        assert mine["threshold"] == theirs["summary"]["threshold"]
        assert mine["threshold_design"] == theirs["summary"]["threshold_design"]
        cli_cusum = [float(x["cusum"]) for x in rows if x["robot"] == mine["stream"]]
        np.testing.assert_array_equal(mine["cusum"], cli_cusum)
    with pytest.raises(ValueError, match="stream 'A'"):
        repmon.monitor(np.array(values), groups, streams=streams, nominal=6, skip=10)


def test_pooled_streams_match_the_cli_design_pooled(tmp_path, cli):
    # Three alike robots, one of them drifting late: the pooled drift and threshold, and every
    # stream's rows, as `repmon monitor --design pooled` gives them.
    rng = np.random.default_rng(5)
    streams, groups, values = [], [], []
    for j in range(8):
        for name in ("A", "B", "C"):
            streams += [name] * 60
            groups += [f"e{j}"] * 60
            values += list(rng.normal(0.4 if name == "B" and j > 5 else 0.0, 1.0, 60))
    with open(tmp_path / "fleet.csv", "w") as f:
        f.write("robot,run,torque\n")
        for s_, g, v in zip(streams, groups, values):
            f.write(f"{s_},{g},{v!r}\n")
    cli("monitor", "--input", tmp_path / "fleet.csv", "--value-column", "torque", "--group-column",
        "run", "--stream-column", "robot", "--design", "pooled", "--nominal", 4, "--kappa", 1,
        "--arl", 100, "--output", tmp_path / "out.csv", "--summary", tmp_path / "summary.json")
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    r = repmon.monitor(np.array(values), groups, streams=streams, design="pooled", nominal=4,
                       kappa=1.0, arl=100)
    assert r["pooled_design"] == summary["pooled_design"]
    assert r["executions"] == summary["executions"] and r["alarms"] == summary["alarms"]
    rows = read_table((tmp_path / "out.csv").read_text())
    for mine, theirs in zip(r["per_stream"], summary["per_stream"]):
        assert mine["stream"] == theirs["stream"]
        assert mine["threshold"] == theirs["summary"]["threshold"]
        assert mine["drift"] == theirs["summary"]["drift"]["value"]
        own = [x for x in rows if x["robot"] == mine["stream"]]
        np.testing.assert_array_equal(mine["distance_to_reference"],
                                      [float(x["distance_to_reference"]) for x in own])
        np.testing.assert_array_equal(mine["cusum"], [float(x["cusum"]) for x in own])
        np.testing.assert_array_equal(mine["alarm"], [x["alarm"] == "1" for x in own])
    with pytest.raises(ValueError, match="give streams="):
        repmon.monitor(np.array(values), groups, design="pooled", nominal=4)
    with pytest.raises(ValueError, match="design: expected"):
        repmon.monitor(np.array(values), groups, streams=streams, design="both")


def test_pooled_streams_that_differ_in_level_warn():
    # Robot B's executions alternate between two levels, so its consecutive increments are far
    # larger than A's: the Kruskal-Wallis test rejects one law, as the CLI's warning line says.
    rng = np.random.default_rng(1)
    streams, groups, values = [], [], []
    for j in range(10):
        for name in ("A", "B"):
            streams += [name] * 50
            groups += [f"e{j}"] * 50
            values += list(rng.normal(0 if name == "A" else (2 if j % 2 else -2), 1.0, 50))
    with pytest.warns(UserWarning, match="differ in level"):
        r = repmon.monitor(np.array(values), groups, streams=streams, design="pooled", nominal=8,
                           kappa=1.0, threshold=1.0)
    assert r["pooled_design"]["tasks"][0]["level_test"]["p_value"] < 0.01


def test_score_matches_the_cli(tmp_path, cli):
    # Two robots' monitored tables (the CLI's monitor output with a usage label), scored both ways.
    rng = np.random.default_rng(8)
    rows = []
    for robot in ("A", "B"):
        for cycle in range(30):
            shift = 0.8 if robot == "A" and cycle >= 20 else 0.0
            rows += [(robot, cycle, v, cycle) for v in rng.normal(shift, 1.0, 150)]
    with open(tmp_path / "fleet.csv", "w") as f:
        f.write("robot,cycle,tau,usage\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]},{r[2]!r},{r[3]}\n")
    cli("monitor", "--input", tmp_path / "fleet.csv", "--value-column", "tau", "--group-column",
        "cycle", "--stream-column", "robot", "--nominal", 8, "--kappa", 1, "--threshold", 0.05,
        "--reset-after-alarm", "--keep", "usage", "--output", tmp_path / "mon.csv")
    cli("score", "--input", tmp_path / "mon.csv", "--stream-column", "robot", "--fault-if",
        "usage>=20", "--within", 2, "--output", tmp_path / "streams.csv", "--summary",
        tmp_path / "score.json")
    table = read_table((tmp_path / "mon.csv").read_text())
    with open(tmp_path / "score.json") as f:
        summary = json.load(f)
    r = repmon.score([x["alarm"] == "1" for x in table], [int(x["usage"]) >= 20 for x in table],
                     np.array([float(x["cusum"]) for x in table]),
                     statistic=np.array([float(x["increment"]) if x["increment"] else np.nan
                                         for x in table]),
                     streams=[x["robot"] for x in table], within=2)
    assert r["fleet"] == summary["fleet"]
    assert r["auc"]["cusum"] == summary["auc"]["cusum"]
    assert r["auc"]["statistic_auc"] == summary["auc"]["statistic_auc"]
    streams = read_table((tmp_path / "streams.csv").read_text())
    assert [s["stream"] for s in r["per_stream"]] == [s["robot"] for s in streams]
    for got, row in zip(r["per_stream"], streams):
        for key in ("executions", "healthy", "faulty", "false_alarms", "first_fault",
                    "first_alarm", "delay"):
            assert (got[key] if got[key] is not None else "") == \
                (int(row[key]) if row[key] else ""), key
        assert got["detected_within"] == (row["detected_within"] == "1")
