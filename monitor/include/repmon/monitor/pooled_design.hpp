#pragma once
// A fleet's drift and threshold designed from the nominal executions of all its streams together
// (`repmon monitor --design pooled`): the remedy when each stream has too few executions to be
// commissioned on its own, valid when the streams are alike. Each stream keeps its own grid,
// reference, increments and CUSUM; only the drift (per task) and the threshold are shared.
// docs/monitoring.md says when pooling is wrong, and LevelTest shows it.

#include <optional>
#include <string>
#include <vector>

#include "repmon/monitor/pipeline.hpp"

namespace repmon::monitor {

/// Kruskal and Wallis' (1952) rank test of "the streams' nominal increments come from one law"
/// against streams that differ in level: H = 12 / (N (N + 1)) sum R_s^2 / n_s - 3 (N + 1), divided
/// by 1 - sum (t^3 - t) / (N^3 - N) for ties, and its p-value from the chi-square law with
/// (streams - 1) degrees of freedom. Consecutive increments are 1-dependent, which the test
/// ignores, so its p-value is somewhat too small: a warning, not a proof.
struct LevelTest {
  long streams = 0;  ///< with at least one nominal increment of the task
  long values = 0;
  double statistic = 0.0;
  double p_value = 1.0;
  bool Differ() const { return p_value < kLevelSignificance; }
  /// The streams are said to differ when the test rejects at this level.
  static constexpr double kLevelSignificance = 0.01;
};

/// The test on `groups` (one vector of values per stream; at least two non-empty, and values
/// with some spread; otherwise nullopt).
std::optional<LevelTest> KruskalWallisTest(const std::vector<Eigen::VectorXd>& groups);

/// One task's pooled figures, the task named as in the streams' task column (empty: no tasks).
struct PooledTask {
  std::string name;
  Drift drift;          ///< mean + kappa sd of every stream's nominal increments of the task
  long increments = 0;  ///< how many went into it
  long streams = 0;     ///< how many streams have the task
  std::optional<LevelTest> level;
  std::optional<CommissioningDiagnostics> diagnostics;  ///< of the increments, stream after stream
};

struct PooledDesign {
  std::vector<PooledTask> tasks;  ///< in order of first appearance over the streams
  std::optional<double> threshold;
  /// With an arl: how the threshold was designed (its diagnostics are the tasks').
  std::optional<ThresholdReport> report;
};

/// The pooled design from each stream's run made with options.defer_threshold (their
/// commissioning and task names), `names` naming the streams in messages. The drift pools the
/// increments; the threshold is options.threshold when given, else designed for options.arl:
/// the i.i.d. methods on the pooled increments against the pooled drift (tasks equally likely),
/// the resampled one on in-control streams each drawn from one stream of the fleet (uniformly),
/// its executions resampled within that stream with the pooled drift. The guarantee's bootstrap
/// is not built for pools: InputError.
PooledDesign DesignPooled(const std::vector<const PipelineResult*>& streams,
                          const std::vector<std::string>& names, const PipelineOptions& options);

/// Applies the pooled drift and threshold to one stream's run: its tasks' drifts, its threshold
/// and its CUSUM (recomputed from its increments, as options say: reset after alarms or not).
void ApplyPooledDesign(const PooledDesign& design, const PipelineOptions& options,
                       PipelineResult& run);

}  // namespace repmon::monitor
