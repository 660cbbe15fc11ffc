#pragma once
// The method end to end on a sequence of executions: density estimates on one shared grid, the
// distance of each to the first, consecutive increments, the drift from the nominal executions
// and the CUSUM (Sec. 2-3). `repmon monitor` and the Python module both run this.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "repmon/monitor/commissioning_diagnostics.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/shared_grid.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::monitor {

/// What each execution's distance_to_reference is measured from.
enum class ReferenceKind {
  kFirst,   ///< the first monitored execution (the paper's Ex. 2.2)
  kPooled,  ///< the density of all nominal executions' samples together, on the same grid
};

/// "first" or "pooled"; InputError otherwise.
ReferenceKind ParseReferenceKind(const std::string& text);
std::string ToString(ReferenceKind kind);

/// A task's grid under GridPolicy::kCommissioning (and always online): the range of its nominal
/// executions' samples widened on each side by this share of its width (and by
/// SharedGridOptions::padding_bandwidths bandwidths), so that later executions that drift still
/// fall on it.
inline constexpr double kOnlineGridWidening = 0.5;

/// Where each task's grid comes from.
enum class GridPolicy {
  /// From its nominal executions alone, widened (kOnlineGridWidening): what a monitor running
  /// online knows when it starts, so a log monitored whole gives the figures of the same log
  /// monitored online in pieces. The default.
  kCommissioning,
  /// Covering every execution of the log, padded (SharedGridOptions): it looks ahead at data an
  /// online monitor has not seen. Offline only.
  kLookAhead,
};

/// "commissioning" or "look-ahead"; InputError otherwise.
GridPolicy ParseGridPolicy(const std::string& text);
std::string ToString(GridPolicy policy);

/// What the pipeline does with an execution it cannot estimate a density of: fewer than 2
/// samples, or all of them equal.
enum class DegeneratePolicy {
  kError,  ///< InputError naming the execution
  kSkip,   ///< leave it out (PipelineResult::left_out says which and why)
};

/// "error" or "skip"; InputError otherwise.
DegeneratePolicy ParseDegeneratePolicy(const std::string& text);
std::string ToString(DegeneratePolicy policy);

/// The fewest nominal executions: their increments (one fewer) give the drift a mean and a
/// standard deviation, which needs two.
inline constexpr long kMinNominalExecutions = 3;

/// The pipeline's estimates keep the mass beyond their grid in overflow cells: its grids are
/// fixed by the commissioning, and a later execution far off them must count as far.
inline DensityOptions PipelineDensityOptions() {
  DensityOptions options;
  options.overflow_cells = true;
  return options;
}

struct PipelineOptions {
  DensityOptions density = PipelineDensityOptions();
  SharedGridOptions grid;
  GridPolicy grid_policy = GridPolicy::kCommissioning;
  Metric metric = Metric::kHellinger;
  /// Leading executions left out of everything (warm-up): the grid, the reference, the drift.
  long skip = 0;
  /// The first executions after the skipped ones, whose increments (nominal - 1 of them) set
  /// the drift.
  long nominal = 5;
  ReferenceKind reference = ReferenceKind::kFirst;
  DegeneratePolicy on_degenerate = DegeneratePolicy::kError;
  double kappa = 3.0;
  std::optional<double> threshold;  ///< empty: no alarms (unless arl is given)
  /// Design the threshold for this in-control average run length (in increments) from the
  /// nominal increments instead; excludes `threshold`.
  std::optional<double> arl;
  ArlMethod arl_method = ArlMethod::kResampled;
  /// The resampled design's paths and seed.
  SimulationDesignOptions simulation;
  /// The resampled design draws each execution's successor among those at most this far from
  /// it in commissioning order; 0: among all (exchangeable executions); empty: per task by
  /// ChooseNeighbours without a guarantee, all with one (its bootstrap presumes them
  /// exchangeable).
  std::optional<long> design_neighbours;
  /// With the resampled design: the probability that the conditional in-control ARL reaches
  /// `arl` (Gandy-Kvaløy's bootstrap over the nominal executions); empty: no guarantee.
  std::optional<double> arl_guarantee;
  /// With a guarantee: aim at (1 - tolerance) x arl.
  double arl_tolerance = 0.0;
  long bootstrap_replicates = kDefaultBootstrapReplicates;
  /// Restart the CUSUM from 0 after each alarm (CusumOptions::reset_after_alarm).
  bool reset_after_alarm = false;
  /// Measure everything and keep the commissioning (PipelineResult::commissioning), but design
  /// no threshold and raise no alarm: a design pooled over several streams comes after
  /// (pooled_design.hpp). Offline only.
  bool defer_threshold = false;

  /// InputError unless the threshold options fit together (a guarantee needs the resampled
  /// design and an arl, and so on).
  void CheckThresholdOptions() const;
};

/// How the threshold was designed, and the commissioning diagnostics it rests on.
struct ThresholdReport {
  ArlMethod method = ArlMethod::kResampled;
  double target = 0.0;
  std::optional<SimulatedDesign> simulated;    ///< the resampled design, unadjusted
  std::optional<GuaranteedDesign> guaranteed;  ///< with arl_guarantee
  GuaranteeOptions guarantee;                  ///< the guarantee's settings, when given
  /// Per task, of its nominal increments (when it has kMinDiagnosedValues of them).
  std::vector<std::optional<CommissioningDiagnostics>> diagnostics;
  /// Per task, with the resampled design: of its nominal executions' distances to the first
  /// one, in order. The design takes the executions as exchangeable; when these trend (a
  /// warm-up during the commissioning, say) distant executions differ more than neighbours,
  /// and resampled pairs overstate the increments, so h comes out too large.
  std::vector<std::optional<CommissioningDiagnostics>> exchangeability;
  /// Per task, with the resampled design: the neighbourhood its successors were drawn from
  /// (ExecutionPool::neighbours; 0: all).
  std::vector<long> neighbours;
};

/// One task's commissioning as a threshold design sees it.
struct TaskCommissioning {
  /// Between its nominal executions' estimates, in their order; only when the design resamples
  /// executions (ArlMethod::kResampled with an arl), else empty.
  Eigen::MatrixXd distances;
  Eigen::VectorXd increments;  ///< its nominal increments, distances(k - 1, k)
  double drift = 0.0;          ///< the drift of its own nominal increments
};

/// One task's part of a run (Sec. 3.2): its executions on their own shared grid, measured
/// against its own reference, with the drift of its own first nominal executions.
struct TaskFigures {
  std::string name;                         ///< its label in the task column; empty without one
  std::size_t executions = 0;               ///< monitored executions of this task
  Grid grid;                                ///< its estimates' shared grid (2-D: the x axis)
  std::optional<Grid> grid_y;               ///< 2-D estimates: the y axis of the grid
  double narrowest_bandwidth_in_steps = 0;  ///< under kMinStepsPerBandwidth: grid-dependent
  Drift drift;
};

/// Over the monitored executions (those after `skip`, without the left-out ones), in order.
struct PipelineResult {
  /// The executions after `skip` that were left out (DegeneratePolicy::kSkip): their position
  /// among the executions after `skip`, and why.
  std::vector<std::pair<std::size_t, std::string>> left_out;
  /// Position among the executions after `skip` of each monitored one.
  std::vector<std::size_t> monitored;
  /// One per task in order of first appearance; a single unnamed one without task labels.
  std::vector<TaskFigures> tasks;
  /// Per monitored execution: the task it belongs to (an index into `tasks`).
  std::vector<std::size_t> task_of;
  /// One per monitored execution, to its task's reference; 0 for each task's first with
  /// ReferenceKind::kFirst.
  Eigen::VectorXd distance_to_reference;
  /// In log order: the distance of each monitored execution to the previous one of its task
  /// (a task's first execution has none).
  Eigen::VectorXd increments;
  /// Per increment: the monitored execution (index into `monitored`) it ends at.
  std::vector<std::size_t> increment_end;
  std::optional<double> threshold;        ///< given, or designed from `arl`
  std::optional<ThresholdReport> design;  ///< with `arl`: how `threshold` was designed
  CusumResult cusum;                      ///< over the increments, each against its task's drift
  /// The CUSUM and its alarm before the first increment (not 0 when online monitoring goes on).
  double cusum_before = 0.0;
  bool alarm_before = false;
  /// Samples outside their task's grid (only online, whose grids are fixed by the first log).
  long samples_outside_grid = 0;
  /// Offline: per task, its commissioning; and the task of each nominal increment in log order
  /// as the resampled design interleaves them (empty for one task).
  std::vector<TaskCommissioning> commissioning;
  std::vector<std::size_t> commissioning_task_order;
};

/// InputError for fewer executions than skip + nominal (per task), nominal <
/// kMinNominalExecutions, skip < 0, or samples the estimates refuse; an execution with fewer
/// than 2 samples or all of them equal is named by its entry in `labels` (when given, one per
/// execution) or its index. `tasks` (empty, or one label per execution) splits the executions
/// into tasks, each monitored against itself; the increments of all of them feed one CUSUM.
PipelineResult MonitorExecutions(const std::vector<Eigen::VectorXd>& executions,
                                 const PipelineOptions& options,
                                 const std::vector<std::string>& labels = {},
                                 const std::vector<std::string>& tasks = {});

/// The same for executions of two signals each (say torque and speed), monitored through 2-D
/// estimates (density2d.hpp) on a shared grid per task. The bandwidths are Scott's rule per axis
/// (options.density.bandwidth must be the normal reference rule, which is Scott's in 2-D);
/// options.grid.grid_size is the points per axis (kAutoGridSize:
/// kDefaultGrid2DSize); a fixed grid range and the CDF metrics (wasserstein, ks) are refused.
/// TaskFigures::grid is the grid's x axis and grid_y its y axis. An execution is degenerate when
/// either signal is. Estimates are made one at a time, so memory does not grow with the log.
PipelineResult MonitorExecutions2D(const std::vector<PairedSamples>& executions,
                                   const PipelineOptions& options,
                                   const std::vector<std::string>& labels = {},
                                   const std::vector<std::string>& tasks = {});

/// Why the pipeline has no density estimate of an execution (fewer than 2 samples, or all of
/// them equal), or "" when it has one: what DegeneratePolicy applies to.
std::string WhyNoDensity(const Eigen::VectorXd& samples);

/// Per monitored execution: the index in r.increments of the increment it ends, or -1 for an
/// execution that ends none (each task's first).
std::vector<long> IncrementOfEachExecution(const PipelineResult& r);

/// Online monitoring keeps, between two logs, per task its grid, reference and last estimate and
/// its drift, and the threshold and the CUSUM as they stand.
struct OnlineTaskState {
  std::string name;
  DensityEstimate reference;  ///< on the task's grid, fixed by its nominal executions
  DensityEstimate last;       ///< its last execution's estimate, for the next increment
  Drift drift;
  double narrowest_bandwidth_in_steps = 0;  ///< of its nominal executions
  long executions = 0;                      ///< monitored so far
};

struct OnlineState {
  std::vector<OnlineTaskState> tasks;
  std::optional<double> threshold;
  double cusum = 0.0;
  bool alarm = false;
  long executions = 0;  ///< monitored so far, of every task
};

/// The pipeline on the first log of a monitor that goes on with later ones: MonitorExecutions
/// under GridPolicy::kCommissioning (a look-ahead grid is refused), keeping what the next log
/// needs, so that monitoring a log in pieces gives the figures of monitoring it whole. Returns the
/// figures of this log and fills `state`.
PipelineResult StartOnlineMonitoring(const std::vector<Eigen::VectorXd>& executions,
                                     const PipelineOptions& options,
                                     const std::vector<std::string>& labels,
                                     const std::vector<std::string>& tasks, OnlineState& state);

/// The executions that follow those `state` has seen (no skip, no nominal phase: the state's
/// references, drifts and threshold), monitored as if they had been in the first log; updates
/// `state`. A task the state does not know is an InputError.
PipelineResult ContinueOnlineMonitoring(const std::vector<Eigen::VectorXd>& executions,
                                        const PipelineOptions& options,
                                        const std::vector<std::string>& labels,
                                        const std::vector<std::string>& tasks, OnlineState& state);

}  // namespace repmon::monitor
