"""repmon: data-driven condition monitoring of machines that repeat the same work.

The C++ core as functions on numpy arrays: kernel density estimates and distances between them,
the CUSUM with its drift, the whole monitoring pipeline on a log of executions, the sech-tanh
speed weighting and its fit, discriminant weights from labelled executions, the simulated
two-link arm, and the paper's studies. Bad input raises ValueError with the message the
`repmon` program prints; a solver failure RuntimeError; Ctrl-C during a long call
KeyboardInterrupt. See docs/python.md.
"""
from ._repmon import (  # noqa: F401
    __version__,
    Density,
    Density2D,
    cusum,
    density,
    density2d,
    distance,
    distance2d,
    fit_sech_tanh,
    monitor as _monitor,
    _monitor_pooled,
    run,
    sample_distances,
    score,
    sech_tanh_weights,
    simulate,
)

from ._frames import monitor_frame, simulate_frame  # noqa: E402,F401

__all__ = ["__version__", "Density", "Density2D",
           "cusum", "density", "density2d", "distance", "distance2d",
           "fit_sech_tanh", "monitor", "monitor_frame", "run", "sample_distances", "score",
           "sech_tanh_weights", "simulate", "simulate_frame"]


def monitor(values, groups, *, streams=None, design="per-stream", **options):
    """`repmon monitor` on arrays; with `streams` (one label per value, as --stream-column) one
    monitor per stream, in order of first appearance: {"streams", "executions", "alarms",
    "per_stream": [{"stream", ...one monitor's result}]}; with design="pooled" (--design pooled)
    the drift and threshold come from every stream's nominal executions together, and the result
    has the "pooled_design" as the CLI's summary does. Without streams, one monitor's result
    (docs/python.md)."""
    if design not in ("per-stream", "pooled"):
        raise ValueError(f"design: expected 'per-stream' or 'pooled', got {design!r}")
    if streams is None:
        if design == "pooled":
            raise ValueError("design: 'pooled' pools the streams of a fleet; give streams=")
        return _monitor(values, groups, **options)
    import numpy as np

    values = np.asarray(values)
    groups, labels = _as_array(groups), _as_array(streams)
    if len(labels) != len(values):
        raise ValueError(f"streams: expected one label per value ({len(values)}), got {len(labels)}")
    names, rows = _stream_rows(labels)
    per_row = {}
    for key in ("speed", "tasks"):
        column = options.pop(key, None)
        if column is not None:
            per_row[key] = _as_array(column)
    if design == "pooled":
        def of_each(column):
            return [None if column is None else column[index] for index in rows]

        pooled = _monitor_pooled(of_each(values), of_each(groups), of_each(per_row.get("speed")),
                                 of_each(per_row.get("tasks")), [str(name) for name in names],
                                 **options)
        per_stream = [{"stream": name, **result}
                      for name, result in zip(names, pooled["per_stream"])]
        extra = {"pooled_design": pooled["pooled_design"]}
    else:
        per_stream, extra = [], {}
        for name, index in zip(names, rows):
            picked = dict(options, **{key: column[index] for key, column in per_row.items()})
            try:
                result = _monitor(values[index], groups[index], **picked)
            except ValueError as e:
                raise ValueError(f"stream '{name}': {e}") from None
            per_stream.append({"stream": name, **result})
    return {"streams": names, "executions": sum(len(r["execution"]) for r in per_stream),
            "alarms": sum(int(np.sum(r["alarm"])) for r in per_stream), "per_stream": per_stream,
            **extra}


def _stream_rows(labels):
    """The streams in order of first appearance and each one's rows in log order (numpy, no
    Python object per row)."""
    import numpy as np

    if labels.dtype.kind == "O":
        labels = labels.astype(str)  # objects of mixed types do not sort; their texts do
    uniques, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    rows_by_stream = np.argsort(inverse, kind="stable")
    ends = np.cumsum(np.bincount(inverse, minlength=len(uniques)))
    starts = ends - np.bincount(inverse, minlength=len(uniques))
    order = np.argsort(first, kind="stable")
    return ([uniques[u].item() for u in order], [rows_by_stream[starts[u]:ends[u]] for u in order])


def _as_array(labels):
    """Labels as a numpy array (integers and strings keep their dtype; other objects are kept
    as objects, which the core converts with str())."""
    import numpy as np

    array = np.asarray(labels)
    return array if array.ndim == 1 else np.asarray(list(labels), dtype=object)
