#pragma once
// How a monitor's alarms match what is known to be faulty: one stream's executions in order,
// each with its alarm flag and its label (faulty or healthy), scored as a maintenance engineer
// reads them (docs/monitoring.md, "Scoring against labels").

#include <optional>
#include <string>
#include <vector>

namespace repmon::monitor {

struct StreamScore {
  long executions = 0, healthy = 0, faulty = 0;
  /// Alarms on healthy executions: every alarmed row counts (run the monitor with
  /// --reset-after-alarm for a false-alarm rate; without it an alarm persists while the CUSUM
  /// stays above h).
  long false_alarms = 0;
  std::optional<long> first_fault;  ///< 0-based index of the first faulty execution
  std::optional<long> first_alarm;  ///< of the first alarmed execution
  /// Executions from the first faulty one to the first alarm at or after it (0: on it).
  std::optional<long> delay;
  /// An alarm on the first faulty execution or up to `within` after it.
  bool detected_within = false;
  /// An alarm on or before the first faulty execution (labels that lag, as maintenance records
  /// do, make an early alarm a detection).
  bool alarmed_by_first_fault = false;

  /// False alarms per 1,000 healthy executions (NaN without healthy executions).
  double FalseAlarmsPerThousand() const;
};

/// Scores one stream: alarm[k] and faulty[k] of its k-th execution, of equal length; a delay
/// counts as a detection when it is at most `within` (>= 0).
StreamScore ScoreStream(const std::vector<bool>& alarm, const std::vector<bool>& faulty,
                        long within);

}  // namespace repmon::monitor
