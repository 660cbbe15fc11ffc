#pragma once
// The alarms study's monitors: which detector, which statistic, what an execution keeps for them,
// and what each saw of one joint of one sequence (its CUSUM inputs and designed thresholds).
// Private to experiments/src/studies.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/study_config.hpp"
#include "repmon/monitor/commissioning_diagnostics.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/sim/model.hpp"

namespace repmon::experiments::studies::alarms {

inline constexpr int kJoints = sim::kJoints;

/// The first execution a sequence's CUSUMs monitor: the one after its commissioning.
inline long FirstMonitored(const AlarmsConfig& c) {
  return c.commissioning_start + c.commissioning;
}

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
  /// Whether no commissioning changes the statistic (consecutive distances of densities; the
  /// speed bins' covariance and every reference come from it).
  bool IsCommissioningFree() const {
    return statistic == Statistic::kConsecutive && detector != Detector::kSpeedBinned;
  }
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

/// Per joint: the pilot's grids of raw and weighted torque and its speed bins.
struct JointSetup {
  monitor::Grid raw_grid, weighted_grid;
  monitor::SpeedBins bins;
};
using StudySetup = std::array<JointSetup, kJoints>;

/// The grids and `speed_bins` bins of a pilot execution, for every execution of a study.
StudySetup SetupFromPilot(const CommonConfig& common, long speed_bins, const sim::Execution& pilot);

/// What the monitors keep of execution `e`.
ExecutionFeatures Features(const sim::Execution& e, const CommonConfig& common,
                           const StudySetup& setup);

/// A monitor's statistic on one joint, commissioned on a run of executions: the consecutive
/// statistic compares an execution with the one before (speed bins under the covariance of all
/// commissioning executions); the reference statistic compares it with the first half's mean
/// density or mean bin vector (under the first half's covariance), so that the second half's
/// values are out of sample, as the monitored executions' are.
class StatisticModel {
 public:
  StatisticModel(MonitorSpec spec, const std::vector<const JointFeatures*>& commissioning);

  /// The statistic of execution `current`, `previous` being the execution before it.
  double operator()(const JointFeatures& previous, const JointFeatures& current) const;

  /// Where the commissioning values that set the drift and threshold start: the first
  /// increment, or the first execution of the second half.
  long NominalStart(long commissioning) const {
    return spec_.statistic == Statistic::kConsecutive ? 1 : commissioning / 2;
  }

 private:
  MonitorSpec spec_;
  monitor::DensityEstimate reference_;
  std::optional<monitor::MahalanobisDistance> mahalanobis_;
  Eigen::VectorXd mean_;
};

/// The statistic at executions from..to-1 of `series` (from >= 1).
Eigen::VectorXd StatisticsOf(const StatisticModel& model,
                             const std::vector<const JointFeatures*>& series, long from, long to);

/// The statistic between every two of the first n executions of `series` (entry (i, k): k after
/// i), the matrix a resampled design draws from. The speed bins' distance between two of them is
/// taken under the covariance of the others (LeavePairOutMahalanobis): under the commissioning's
/// own covariance, distances within it are shorter than those the monitored executions show.
Eigen::MatrixXd CommissioningDistances(const MonitorSpec& spec, const StatisticModel& model,
                                       const std::vector<const JointFeatures*>& series, long n);

/// A CUSUM restarted from 0 after each alarm, with the drift and threshold designed on a
/// sequence's commissioning for one in-control ARL.
struct DesignedCusum {
  double drift = 0.0;
  double threshold = 0.0;
  /// The commissioning's diagnostics withhold the threshold's promise (PromiseWithheld).
  bool promise_withheld = false;

  /// The executions at which it alarms on `values` (values(0) is execution `first`) with its
  /// threshold multiplied by `scale`.
  std::vector<long> Alarms(const Eigen::VectorXd& values, long first, double scale = 1.0) const;
};

/// How a commissioning's CUSUM is designed, in the alarms and the in-control studies alike.
struct CusumDesign {
  monitor::ArlMethod method = monitor::ArlMethod::kGamma;  ///< kResampled: by simulation
  /// A resampled consecutive design's neighbourhood: -1 chooses it (ChooseNeighbours), 0 draws
  /// from all executions.
  long neighbours = -1;
  /// A resampled consecutive design's guarantee, when not null and its coverage is positive.
  const StudyGuarantee* guarantee = nullptr;
  double kappa = 1.0;
  long arl_states = monitor::kDefaultChainStates;  ///< of the i.i.d. designs' Markov chain
  monitor::SimulationDesignOptions simulation;
};

/// The drift and threshold for ARL `target` from the commissioning statistics `nominal` and, for
/// a consecutive statistic designed by resampling, the distances between the commissioning's
/// executions (empty otherwise: a reference statistic is drawn independently from its values;
/// the other methods take the statistics as i.i.d.). `neighbours`, when given, gets the
/// neighbourhood a resampled consecutive design used (0 for a guaranteed one) and is left
/// alone by the others. InputError when the design refuses.
DesignedCusum DesignCommissionedCusum(const CusumDesign& design, const Eigen::VectorXd& nominal,
                                      const Eigen::MatrixXd& distances, double target,
                                      long* neighbours = nullptr);

/// The diagnostics of a commissioning statistic, or none below monitor::kMinDiagnosedValues
/// values (too few to judge).
std::optional<monitor::CommissioningDiagnostics> DiagnoseNominal(const Eigen::VectorXd& nominal);

/// Whether the diagnostics `d` of the commissioning statistic `nominal` withhold the promise of
/// ARL `target` made with drift `drift`: the statistic trends, or, for a reference statistic (a
/// level, which a slow change of conditions moves at first order), a trend that would lift it past
/// the drift's margin within the target's run length is not ruled out. Without diagnostics a
/// level's promise is withheld (nothing rules a trend out) and an increment's is kept.
bool PromiseWithheld(const MonitorSpec& spec,
                     const std::optional<monitor::CommissioningDiagnostics>& d,
                     const Eigen::VectorXd& nominal, double drift, double target);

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
/// InputError when a threshold cannot be designed or an execution has no statistic; its
/// simulated designs poll `stop` (Interrupted once it is set; null: never).
JointTrace TraceJoint(const AlarmsConfig& c, MonitorSpec spec,
                      const std::vector<ExecutionFeatures>& features, std::size_t joint,
                      const std::vector<FaultRun>& runs, const std::atomic<bool>* stop);

}  // namespace repmon::experiments::studies::alarms
