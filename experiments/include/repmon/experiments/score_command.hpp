#pragma once
// `repmon score`: a monitor's output table scored against labels (docs/monitoring.md, "Scoring
// against labels"): per stream and for the fleet, false alarms per 1,000 healthy executions,
// detection delays, and how well the CUSUM and the raw statistic separate faulty executions
// from healthy ones.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"
#include "repmon/monitor/score.hpp"

namespace repmon::experiments {

/// What makes an execution faulty: its label cell equal to one of `values` (as --where
/// compares), or, with `comparison`, the label as a number against `bound`.
struct FaultRule {
  std::string column;
  std::vector<std::string> values;
  std::string comparison;  ///< ">=", ">", "<=", "<" or empty (equality with `values`)
  double bound = 0.0;

  bool IsFaulty(std::string_view cell) const;
  std::string Text() const;  ///< as --fault-if would give it
};

/// "COL>=X", "COL>X", "COL<=X", "COL<X" or "COL=V1,V2" (InputError naming --fault-if).
FaultRule ParseFaultRule(const std::string& text);

struct ScoreCommandArgs {
  std::string input;  ///< the output of `repmon monitor`, with the label carried by --keep
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::string stream_column;  ///< empty: one stream
  std::string label_column;   ///< with fault_values
  std::vector<std::string> fault_values;
  std::string fault_if;  ///< instead of label_column and fault_values
  long within = 10;      ///< executions after the first faulty one an alarm still detects it
  std::string statistic_column;  ///< default: increment, or distance_to_reference without it
  std::string output;            ///< per-stream table; default stdout
  std::string summary;
  /// Each execution as it was scored (stream, position in it, faulty, alarm, CUSUM): what
  /// scripts/plot_score.py draws; empty: not written.
  std::string executions;
};

/// What a score reads: one entry per execution, in log order.
struct ScoreInput {
  std::vector<std::string> streams;  ///< each execution's stream; empty: one stream
  std::vector<bool> alarm, faulty;
  Eigen::VectorXd cusum;
  Eigen::VectorXd statistic;  ///< NaN where an execution has none (the first increment)
};

struct ScoreReport {
  std::vector<std::string> streams;  ///< in order of first appearance
  std::vector<monitor::StreamScore> scores;
  /// The fleet's totals and the ROC areas ({"cusum", "statistic_auc"}, null without both
  /// classes), as the summary of `repmon score` has them.
  nlohmann::ordered_json fleet, auc;
};

/// The scoring of `repmon score` and `repmon.score` (InputError for ragged input).
ScoreReport ScoreExecutions(const ScoreInput& input, long within);

/// One stream's score as its row of the per-stream table has it (null where a figure is absent).
nlohmann::ordered_json StreamScoreJson(const monitor::StreamScore& score);

int RunScoreCommand(const ScoreCommandArgs& args);

}  // namespace repmon::experiments
