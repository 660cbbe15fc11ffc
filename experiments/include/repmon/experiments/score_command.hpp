#pragma once
// `repmon score`: a monitor's output table scored against labels (docs/monitoring.md, "Scoring
// against labels"): per stream and for the fleet, false alarms per 1,000 healthy executions,
// detection delays, and how well the CUSUM and the raw statistic separate faulty executions
// from healthy ones.

#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"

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
};

int RunScoreCommand(const ScoreCommandArgs& args);

}  // namespace repmon::experiments
