"""repmon: data-driven condition monitoring of machines that repeat the same work.

The C++ core as functions on numpy arrays: kernel density estimates and distances between them,
the CUSUM with its drift, the whole monitoring pipeline on a log of executions, the sech-tanh
speed weighting and its fit, discriminant weights from labelled executions, the simulated
two-link arm, and the paper's studies. Bad input raises ValueError with the message the
`repmon` program prints; a solver failure RuntimeError; Ctrl-C during a long call
KeyboardInterrupt. See docs/python.md.
"""
from ._repmon import (  # noqa: F401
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
    sech_tanh_weights,
    simulate,
)

__all__ = ["Density", "Density2D", "cusum", "density", "density2d", "distance", "distance2d",
           "fit_sech_tanh", "monitor", "run", "sample_distances", "sech_tanh_weights", "simulate"]


def monitor(values, groups, *, streams=None, **options):
    """`repmon monitor` on arrays; with `streams` (one label per value, as --stream-column) one
    independent monitor per stream, in order of first appearance: {"streams", "executions",
    "alarms", "per_stream": [{"stream", ...one monitor's result}]}. Without it, one monitor's
    result (docs/python.md)."""
    if streams is None:
        return _monitor(values, groups, **options)
    import numpy as np

    values = np.asarray(values)
    groups = list(groups)
    labels = list(streams)
    if len(labels) != len(values):
        raise ValueError(f"streams: expected one label per value ({len(values)}), got {len(labels)}")
    rows = {}
    for i, label in enumerate(labels):
        rows.setdefault(label, []).append(i)
    per_stream = []
    for label, index in rows.items():
        picked = dict(options)
        for key in ("speed", "tasks"):
            if picked.get(key) is not None:
                picked[key] = [picked[key][i] for i in index] if key == "tasks" else \
                    np.asarray(picked[key])[index]
        try:
            result = _monitor(values[index], [groups[i] for i in index], **picked)
        except ValueError as e:
            raise ValueError(f"stream '{label}': {e}") from None
        per_stream.append({"stream": label, **result})
    return {"streams": list(rows), "executions": sum(len(r["execution"]) for r in per_stream),
            "alarms": sum(int(np.sum(r["alarm"])) for r in per_stream), "per_stream": per_stream}
