#pragma once
// The alarms study's monitors: which detector, which statistic, what an execution keeps for them,
// and what each saw of one joint of one sequence (its CUSUM inputs and designed thresholds).
// Private to experiments/src/studies.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "repmon/experiments/study_config.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/sim/model.hpp"

namespace repmon::experiments::studies::alarms {

inline constexpr int kJoints = sim::kJoints;

/// The paper's detector on raw and weighted torque and the benchmark's best baselines: the
/// speed-binned mean torque (best over the temperature spread) and the total variation distance
/// of weighted torque (best over the fault size).
enum class Detector { kHellingerRaw, kHellingerWeighted, kTotalVariationWeighted, kSpeedBinned };
inline constexpr std::array<Detector, 4> kDetectors = {
    Detector::kHellingerRaw, Detector::kHellingerWeighted, Detector::kTotalVariationWeighted,
    Detector::kSpeedBinned};

/// What the CUSUM sums: each execution's distance to the one before (the paper's increments), or
/// to a reference made of the commissioning executions (a level, which a step changes for good).
enum class Statistic { kConsecutive, kReference };

struct MonitorSpec {
  Detector detector;
  Statistic statistic;

  std::string DetectorName() const;
  std::string StatisticName() const {
    return statistic == Statistic::kConsecutive ? "consecutive" : "reference";
  }
  std::string Name() const { return DetectorName() + "_" + StatisticName(); }
};

/// Every detector with each statistic, consecutive ones first.
std::vector<MonitorSpec> Monitors();

enum class FaultShape { kStep, kProfile };
inline constexpr std::array<FaultShape, 2> kShapes = {FaultShape::kStep, FaultShape::kProfile};
inline std::string NameOf(FaultShape shape) {
  return shape == FaultShape::kStep ? "step" : "profile";
}

/// A fault switched on at execution `onset` of its sequence on `joint` (1 or 2).
struct FaultRun {
  FaultShape shape = FaultShape::kStep;
  std::size_t size_index = 0;
  int joint = 1;
  long onset = 0;
};

/// What an execution keeps per joint for every detector: raw and weighted torque's estimates on
/// the pilot's grids and the raw torque's mean per speed bin.
struct JointFeatures {
  monitor::DensityEstimate raw, weighted;
  Eigen::VectorXd binned;
};
using ExecutionFeatures = std::array<JointFeatures, kJoints>;

/// A CUSUM restarted from 0 after each alarm, with the drift and threshold designed on a
/// sequence's commissioning for one in-control ARL.
struct DesignedCusum {
  double drift = 0.0;
  double threshold = 0.0;

  /// The executions at which it alarms on `values` (values(0) is execution `first`) with its
  /// threshold multiplied by `scale`.
  std::vector<long> Alarms(const Eigen::VectorXd& values, long first, double scale = 1.0) const;
};

/// What one monitor saw on one joint of one sequence.
struct JointTrace {
  /// The statistic of each fault-free execution (NaN where it has none: the first execution's
  /// consecutive statistic, the reference's own executions).
  Eigen::VectorXd statistic;
  std::vector<DesignedCusum> designs;  ///< per ARL target
  /// Per fault run of the sequence: the CUSUM's input from the end of the commissioning to the
  /// run's last execution (fault-free before its onset).
  std::vector<Eigen::VectorXd> runs;
};

/// The trace of `spec` on joint `joint` (0-based): `features` holds the sequence's fault-free
/// executions, then each run's `horizon` executions from its onset, in the order of `runs`.
/// InputError when a threshold cannot be designed or an execution has no statistic.
JointTrace TraceJoint(const AlarmsConfig& c, MonitorSpec spec,
                      const std::vector<ExecutionFeatures>& features, std::size_t joint,
                      const std::vector<FaultRun>& runs);

}  // namespace repmon::experiments::studies::alarms
