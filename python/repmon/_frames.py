"""pandas in and out: thin wrappers over the array functions, which stay the core. pandas is
imported only when a frame function is called, so `import repmon` works without it."""

# The entries of a monitor result that have one value per execution, in the output's order.
_PER_EXECUTION = ("execution", "distance_to_reference", "increment", "cusum", "alarm", "note")


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - Debian's python3-pandas is a test dependency
        raise ImportError("repmon's frame functions need pandas (Debian: python3-pandas)") from e
    return pandas


def _column(frame, name, role):
    if name not in frame.columns:
        columns = ", ".join(map(str, frame.columns))
        raise ValueError(f"{role}: no column '{name}' (columns: {columns})")
    return frame[name]


def _labels(series):
    """A label column as the array functions take it: integer columns as they are, object
    columns (pandas' strings) as a fixed-width string array, each label str() of its value;
    both are read from their buffer."""
    values = series.to_numpy()
    return values.astype(str) if values.dtype.kind == "O" else values


def _table(result, pandas):
    return pandas.DataFrame({k: result[k] for k in _PER_EXECUTION})


def _kept(frame, keys, keep, table_keys):
    """Each execution's values of `keep` on its first row, in the order of `table_keys` (tuples
    of the label texts the monitor reports)."""
    firsts = frame.drop_duplicates(subset=keys, keep="first")
    index = {tuple(str(v) for v in row): i
             for i, row in enumerate(firsts[keys].itertuples(index=False, name=None))}
    rows = [index[k] for k in table_keys]
    return firsts[list(keep)].iloc[rows].reset_index(drop=True)


def monitor_frame(frame, value, group, *, speed=None, task=None, stream=None, keep=(), **options):
    """`repmon.monitor` on the columns of a DataFrame: one row per execution (the stream first
    when `stream` is given, then execution, distance_to_reference, increment, cusum, alarm,
    note, then the `keep` columns, each execution's value on its first row), the rest of the
    result in `.attrs["summary"]`. `options` are monitor's keywords."""
    pandas = _pandas()
    from . import monitor

    keep = tuple(keep)
    for name in keep:
        _column(frame, name, "keep")
    arguments = dict(options)
    if speed is not None:
        arguments["speed"] = _column(frame, speed, "speed").to_numpy(dtype=float)
    if task is not None:
        arguments["tasks"] = _labels(_column(frame, task, "task"))
    values = _column(frame, value, "value").to_numpy(dtype=float)
    groups = _labels(_column(frame, group, "group"))
    if stream is None:
        result = monitor(values, groups, **arguments)
        table = _table(result, pandas)
        keys, table_keys = [group], [(e,) for e in result["execution"]]
        summary = {k: v for k, v in result.items() if k not in _PER_EXECUTION}
    else:
        result = monitor(values, groups, streams=_labels(_column(frame, stream, "stream")),
                         **arguments)
        parts, table_keys, per_stream = [], [], []
        for entry in result["per_stream"]:
            part = _table(entry, pandas)
            part.insert(0, stream, str(entry["stream"]))
            parts.append(part)
            table_keys += [(str(entry["stream"]), e) for e in entry["execution"]]
            per_stream.append({k: v for k, v in entry.items() if k not in _PER_EXECUTION})
        table = pandas.concat(parts, ignore_index=True) if parts else pandas.DataFrame()
        keys = [stream, group]
        summary = {k: v for k, v in result.items() if k != "per_stream"}
        summary["per_stream"] = per_stream
    if keep:
        table = pandas.concat([table, _kept(frame, keys, keep, table_keys)], axis=1)
    table.attrs["summary"] = summary
    return table


def simulate_frame(config, **options):
    """`repmon.simulate` as a DataFrame of its recorded columns; the executions' records (task,
    temperature, wear, ...) in `.attrs["executions"]`."""
    pandas = _pandas()
    from . import simulate

    log = simulate(config, **options)
    table = pandas.DataFrame(log["columns"])
    table.attrs["executions"] = log["executions"]
    return table
