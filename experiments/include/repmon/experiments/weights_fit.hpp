#pragma once
// Discriminant weights and the sech-tanh fit from labelled executions: what `repmon weights`
// computes from a user's log and the weights study from its simulated runs, through this one
// function so that the two cannot drift apart.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/monitor/discriminant.hpp"
#include "repmon/monitor/sech_tanh_fit.hpp"
#include "repmon/monitor/speed_binned.hpp"

namespace repmon::experiments {

/// Executions with a class each: the monitored signal and the speed, sample by sample.
struct LabelledRuns {
  std::vector<std::string> labels;
  std::vector<Eigen::VectorXd> value;
  std::vector<Eigen::VectorXd> speed;
  std::vector<bool> faulty;
};

/// The most speed bins `repmon weights` takes (the worst-case envelope's limit).
inline constexpr long kMaxSpeedBins = monitor::kMaxWorstCaseBins;

enum class WeightStatistics {
  kAuto,          ///< synchronised when every run has the same length, binned otherwise
  kSynchronised,  ///< per-sample class statistics (Eqs. 12-16), then the worst-case envelope
  kBinned,        ///< per-bin class statistics over pooled samples (speed_binned.hpp)
};

struct WeightsFitOptions {
  monitor::WorstCaseOptions bins;
  monitor::WeightCriterion criterion = monitor::WeightCriterion::kFisher;
  WeightStatistics statistics = WeightStatistics::kAuto;
  monitor::SechTanhFitOptions fit;
};

struct WeightsFit {
  WeightStatistics statistics = WeightStatistics::kSynchronised;  ///< what was used
  long runs[2] = {0, 0};                                          ///< fault-free, faulty
  // Synchronised only: the per-sample statistics and the speed they are binned by.
  monitor::ClassStatistics fault_free, faulty;
  Eigen::VectorXd mean_speed;
  monitor::WorstCaseEnvelope envelope;
  // Binned only.
  monitor::BinnedClassStatistics binned;
  // Both: the weight per bin, scaled to a largest magnitude of 1, and the fit to it.
  Eigen::VectorXd bin_center, weight, scaled;
  Eigen::VectorXi samples;  ///< samples per bin (both classes)
  monitor::SechTanhFitSummary fit;
};

/// InputError (prefixed with `source`) for a missing class, a run shorter than 2 samples, or no
/// bin with enough samples; the fit's own failure is reported in `fit.converged`.
WeightsFit FitWeights(const LabelledRuns& runs, const WeightsFitOptions& options,
                      const std::string& source);

/// The fit's parameters, standard errors, peak and half-maximum band, and Ceres' verdict, as
/// fit.json and the Python module report them.
nlohmann::ordered_json SechTanhFitJson(const monitor::SechTanhFitSummary& fit);

/// "fisher" / "mean-difference" and "auto" / "synchronised" / "binned", as flags name them; the
/// parsers throw InputError listing the names.
std::string CriterionName(monitor::WeightCriterion criterion);
std::string StatisticsName(WeightStatistics statistics);
monitor::WeightCriterion ParseCriterion(const std::string& text);
WeightStatistics ParseStatistics(const std::string& text);

}  // namespace repmon::experiments
