#pragma once
// The alarms study's outcomes: a monitor's traces turned into false alarms, detection delays and
// the joint it names, at the designed thresholds or at thresholds calibrated on the in-control
// sequences. Private to experiments/src/studies.

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "alarms_monitors.hpp"
#include "repmon/sim/temperature_profile.hpp"

namespace repmon::experiments::studies::alarms {

/// A sequence's draws: when in the day it starts, and its fault runs (shape-major, then size).
struct SequencePlan {
  long sequence = 0;
  sim::TemperatureProfile temperature;
  std::vector<FaultRun> runs;
};

/// One monitor's traces, per sequence and joint.
struct MonitorTraces {
  MonitorSpec spec;
  std::vector<std::array<JointTrace, kJoints>> sequences;
};

/// In-control alarms of one monitor on one joint: over the monitored executions of every
/// sequence, and over those still in the warm-up (started before three of its time constants).
struct InControlTally {
  long steps = 0, alarms = 0;
  long warmup_steps = 0, warmup_alarms = 0;
  std::vector<std::pair<long, long>> at;  ///< (sequence, execution) of each alarm
};

/// A fault run as one monitor saw it: per joint, the delay from the onset to the first alarm at
/// or after it (none within the horizon: empty).
struct RunOutcome {
  long sequence = 0;
  FaultRun run;
  std::array<std::optional<long>, kJoints> delay;
};

/// A monitor at one ARL target with each joint's designed thresholds multiplied by its scale.
struct Evaluation {
  std::array<double, kJoints> scale = {1.0, 1.0};
  std::array<InControlTally, kJoints> in_control;
  std::vector<RunOutcome> runs;
};

/// The first execution of a sequence no longer counted as in the warm-up.
long WarmupEnd(const AlarmsConfig& c);

Evaluation Evaluate(const AlarmsConfig& c, const MonitorTraces& m,
                    const std::vector<SequencePlan>& plans, std::size_t arl_index,
                    std::array<double, kJoints> scale);

/// Per joint, the smallest scale of the designed thresholds at which the in-control sequences
/// give at most one false alarm per ARL target's worth of monitored executions: what the design
/// should have given, calibrated in sample (as the detection studies set Pf on their H0 data).
std::array<double, kJoints> CalibratedScales(const AlarmsConfig& c, const MonitorTraces& m,
                                             std::size_t arl_index);

/// The delays of a group of runs (an undetected run counts as longer than any).
struct DelaySummary {
  long runs = 0, detected = 0;
  double q25 = 0.0, median = 0.0, q75 = 0.0;  ///< NaN where the quantile is an undetected run
  double mean_detected = 0.0;                 ///< NaN when none was detected
};
DelaySummary SummariseDelays(const std::vector<std::optional<long>>& delays);

/// The delays on the worn joint of the runs of `shape` (and of fault size `size_index`, unless
/// it is empty).
std::vector<std::optional<long>> WornJointDelays(const Evaluation& e, FaultShape shape,
                                                 std::optional<std::size_t> size_index);

/// Which joint a run's monitors name: the one that alarms first after the onset (0: joint 1,
/// 1: joint 2), 2 when both alarm at the same execution, 3 when neither alarms.
int NamedJoint(const std::array<std::optional<long>, kJoints>& delay);

/// Per true joint (row), how often each of NamedJoint's answers came (columns).
using Confusion = std::array<std::array<long, 4>, kJoints>;
Confusion ConfusionOf(const Evaluation& e);

/// Both joints' tallies added.
InControlTally Pooled(const std::array<InControlTally, kJoints>& joints);

}  // namespace repmon::experiments::studies::alarms
