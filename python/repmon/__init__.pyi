"""Type stubs of repmon (the functions live in repmon._repmon)."""
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Bandwidth = Union[str, float]  # "normal" | "silverman" | "scott" | "sj" | a value > 0

__version__: str  # as `repmon --version` prints it

class Density:
    """A Gaussian kernel density estimate on a uniform grid."""
    @property
    def x(self) -> np.ndarray: ...          # grid points
    @property
    def density(self) -> np.ndarray: ...    # values at x, integrating to 1 (trapezoid)
    @property
    def bandwidth(self) -> float: ...
    @property
    def sample_count(self) -> int: ...

def density(samples: ArrayLike, grid: Optional[ArrayLike] = None, *, bandwidth: Bandwidth = "normal",
            method: str = "binned", weights: Optional[ArrayLike] = None, grid_size: int = 1024,
            range: Optional[Tuple[float, float]] = None) -> Density:
    """Estimate on `grid` (equally spaced), or on a grid of `grid_size` points covering the data
    (4 bandwidths beyond it) or `range`. method: "binned" (linear binning, convolution) or "exact".
    `weights` (>= 0) weight each sample's kernel."""

def distance(a: Union[Density, ArrayLike], b: Union[Density, ArrayLike], metric: str = "hellinger",
             *, bandwidth: Bandwidth = "normal", grid_size: int = 1024) -> float:
    """Between two estimates on one grid, or two sample arrays estimated on a shared grid as
    `repmon distance` does. metric: hellinger | kl | js | tv | bhattacharyya | wasserstein | ks."""

class Density2D:
    """A 2-D Gaussian kernel density estimate (product kernel) on a product grid."""
    @property
    def x(self) -> np.ndarray: ...          # grid points on x (rows of density)
    @property
    def y(self) -> np.ndarray: ...          # grid points on y (columns of density)
    @property
    def density(self) -> np.ndarray: ...    # density[i, j] at (x[i], y[j]), integrating to 1
    @property
    def bandwidth(self) -> Tuple[float, float]: ...
    @property
    def sample_count(self) -> int: ...

def density2d(x: ArrayLike, y: ArrayLike, grid: Optional[Tuple[ArrayLike, ArrayLike]] = None, *,
              bandwidth: Optional[Tuple[float, float]] = None, method: str = "binned",
              weights: Optional[ArrayLike] = None, grid_size: int = 256) -> Density2D:
    """Estimate of the samples (x[k], y[k]) on `grid` (two equally spaced point arrays), or on a
    grid_size x grid_size grid covering the data (4 bandwidths beyond it). bandwidth: (hx, hy), by
    default Scott's rule per axis. method: "binned" (bilinear binning, separable convolution) or
    "exact" (the direct sum)."""

def distance2d(p: Density2D, q: Density2D, metric: str = "hellinger") -> float:
    """Between two 2-D estimates on one grid: hellinger | kl | js | tv | bhattacharyya."""

def cusum(increments: ArrayLike, *, drift: Optional[float] = None, nominal: Optional[int] = None,
          kappa: float = 3.0, threshold: Optional[float] = None, arl: Optional[float] = None,
          arl_method: str = "gamma") -> dict:
    """One-sided CUSUM with the drift given, or mean + kappa sd of the first `nominal` increments.
    `arl` (with nominal): the threshold designed for that in-control average run length from the
    nominal increments, modelled by arl_method: gamma | empirical | gaussian. Returns statistic,
    alarm, first_alarm, drift, threshold."""

def monitor(values: ArrayLike, groups: Sequence[Any], *, streams: Optional[Sequence[Any]] = None,
            design: str = "per-stream", speed: Optional[ArrayLike] = None,
            weighting: Union[None, str, Mapping[str, float]] = None,
            tasks: Optional[Sequence[Any]] = None, skip: int = 0, nominal: int = 5,
            reference: str = "first", kappa: float = 3.0, threshold: Optional[float] = None,
            arl: Optional[float] = None, arl_method: str = "resampled",
            arl_guarantee: Optional[float] = None, arl_tolerance: float = 0.0,
            bootstrap_replicates: int = 200, design_paths: int = 4000,
            design_neighbours: Optional[int] = None, reset_after_alarm: bool = False,
            metric: str = "hellinger", bandwidth: Bandwidth = "normal",
            grid_size: Union[int, str] = 1024, grid_policy: str = "commissioning",
            missing: str = "error", on_degenerate: str = "error") -> dict:
    """`repmon monitor` on arrays: one sample per entry of `values`, its execution in `groups`
    (contiguous). weighting: "sech-tanh[:ALPHA,BETA]", {"alpha", "beta"[, "amplitude"]} or the
    path of a fit.json of `repmon weights` (needs `speed`, rad/s). The other keywords as the CLI's
    flags. Returns, for the executions after the skipped, execution, distance_to_reference,
    increment (NaN first), cusum, alarm, drift, mean, sd, threshold and threshold_design (as the
    CLI's summary). With `streams` (a label per value, as --stream-column): {"streams",
    "executions", "alarms", "per_stream": [{"stream", ...that stream's result}]}; with
    design="pooled" (--design pooled) also "pooled_design", as the CLI's summary."""

def sech_tanh_weights(speed: ArrayLike, alpha: float, beta: float, amplitude: float = 1.0) -> np.ndarray:
    """amplitude sech(beta v) tanh(alpha v); alpha, beta in s/rad, v in rad/s."""

def fit_sech_tanh(speed: ArrayLike, weights: ArrayLike) -> dict:
    """Ceres fit of amplitude sech(beta v) tanh(alpha v): alpha, beta, amplitude, their standard
    errors, peak_speed, half_max_band, converged, termination, message, initial_cost, cost,
    points, iterations, ceres_report (the same keys as fit.json of `repmon weights`)."""

def simulate(config: Mapping[str, Any], *, threads: Optional[int] = None, base_dir: str = ".",
             max_rows: float = 2e7) -> dict:
    """`repmon simulate` on a config dict (task paths relative to base_dir); refused when the
    executions would record more than max_rows rows (as `--max-rows`). Returns "columns"
    (execution, task, temperature, wear, t, q_ref1 ... q2 as numpy arrays, rows of successful
    executions) and "executions" (per-execution metadata as executions.json)."""

def run(config: Mapping[str, Any], *, out: Optional[str] = None, threads: Optional[int] = None,
        base_dir: str = ".") -> dict:
    """`repmon run` on a config dict (a study or a sweep); its tables go to `out` (created; a
    temporary folder when None) and its summary.json is returned."""

def monitor_frame(frame: Any, value: str, group: str, *, speed: Optional[str] = None,
                  task: Optional[str] = None, stream: Optional[str] = None,
                  keep: Sequence[str] = (), **options: Any) -> Any:
    """`monitor` on a pandas DataFrame's columns: a DataFrame with one row per execution (the
    stream first, the figures, the `keep` columns), the summary in `.attrs["summary"]`."""

def simulate_frame(config: Mapping[str, Any], **options: Any) -> Any:
    """`simulate` as a DataFrame of the recorded columns; `.attrs["executions"]` the records."""

def score(alarm: ArrayLike, faulty: ArrayLike, cusum: ArrayLike, *,
          statistic: Optional[ArrayLike] = None, streams: Optional[Sequence[Any]] = None,
          within: int = 10) -> dict:
    """`repmon score` on arrays (one entry per execution in log order): {"per_stream": [...],
    "fleet": {...}, "auc": {"cusum", "statistic_auc"}}, the same figures as its table and
    summary."""
