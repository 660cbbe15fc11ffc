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


def monitor(values, groups, *, streams=None, **options):
    """`repmon monitor` on arrays; with `streams` (one label per value, as --stream-column) one
    independent monitor per stream, in order of first appearance: {"streams", "executions",
    "alarms", "per_stream": [{"stream", ...one monitor's result}]}. Without it, one monitor's
    result (docs/python.md)."""
    if streams is None:
        return _monitor(values, groups, **options)
    import numpy as np

    values = np.asarray(values)
    groups, labels = _as_array(groups), _as_array(streams)
    if len(labels) != len(values):
        raise ValueError(f"streams: expected one label per value ({len(values)}), got {len(labels)}")
    # Streams in order of first appearance, each with its rows in log order (numpy, no Python
    # object per row).
    if labels.dtype.kind == "O":
        labels = labels.astype(str)  # objects of mixed types do not sort; their texts do
    uniques, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rows_by_stream = np.argsort(inverse, kind="stable")
    ends = np.cumsum(np.bincount(inverse, minlength=len(uniques)))
    starts = ends - np.bincount(inverse, minlength=len(uniques))
    per_stream, names = [], []
    for u in order:
        index = rows_by_stream[starts[u]:ends[u]]
        label = uniques[u].item()
        picked = dict(options)
        for key in ("speed", "tasks"):
            if picked.get(key) is not None:
                picked[key] = _as_array(picked[key])[index]
        try:
            result = _monitor(values[index], groups[index], **picked)
        except ValueError as e:
            raise ValueError(f"stream '{label}': {e}") from None
        per_stream.append({"stream": label, **result})
        names.append(label)
    return {"streams": names, "executions": sum(len(r["execution"]) for r in per_stream),
            "alarms": sum(int(np.sum(r["alarm"])) for r in per_stream), "per_stream": per_stream}


def _as_array(labels):
    """Labels as a numpy array (integers and strings keep their dtype; other objects are kept
    as objects, which the core converts with str())."""
    import numpy as np

    array = np.asarray(labels)
    return array if array.ndim == 1 else np.asarray(list(labels), dtype=object)
