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
    monitor,
    run,
    sample_distances,
    sech_tanh_weights,
    simulate,
)

__all__ = ["Density", "Density2D", "cusum", "density", "density2d", "distance", "distance2d",
           "fit_sech_tanh", "monitor", "run", "sample_distances", "sech_tanh_weights", "simulate"]
