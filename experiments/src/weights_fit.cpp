#include "repmon/experiments/weights_fit.hpp"

#include <cmath>
#include <optional>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {
namespace {

bool AllSameLength(const LabelledRuns& runs) {
  for (const auto& v : runs.value) {
    if (v.size() != runs.value.front().size()) return false;
  }
  return true;
}

// The runs stacked in their order, one per row (they have one length).
Eigen::MatrixXd Stack(const std::vector<const Eigen::VectorXd*>& members) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(members.size()), members.front()->size());
  for (std::size_t r = 0; r < members.size(); ++r) {
    m.row(static_cast<Eigen::Index>(r)) = members[r]->transpose();
  }
  return m;
}

// The runs of one class (or all, with `of_class` empty), stacked.
Eigen::MatrixXd Stack(const std::vector<Eigen::VectorXd>& series, const std::vector<bool>& faulty,
                      std::optional<bool> of_class) {
  std::vector<const Eigen::VectorXd*> members;
  for (std::size_t r = 0; r < series.size(); ++r) {
    if (!of_class || faulty[r] == *of_class) members.push_back(&series[r]);
  }
  return Stack(members);
}

void Synchronised(const LabelledRuns& runs, const WeightsFitOptions& options, WeightsFit& f) {
  f.fault_free = monitor::ComputeClassStatistics(Stack(runs.value, runs.faulty, false));
  f.faulty = monitor::ComputeClassStatistics(Stack(runs.value, runs.faulty, true));
  f.mean_speed = Stack(runs.speed, runs.faulty, std::nullopt).colwise().mean().transpose();
  f.envelope =
      monitor::ComputeWorstCaseEnvelope(f.fault_free, f.faulty, f.mean_speed, options.bins);
  f.bin_center = f.envelope.bin_center;
  f.samples = f.envelope.sample_count;
  f.weight = options.criterion == monitor::WeightCriterion::kFisher ? f.envelope.weight
                                                                    : f.envelope.mean_difference;
}

void Binned(const LabelledRuns& runs, const WeightsFitOptions& options, WeightsFit& f) {
  Eigen::Index total = 0;
  for (const auto& v : runs.value) total += v.size();
  Eigen::VectorXd value(total), speed(total);
  Eigen::Array<bool, Eigen::Dynamic, 1> faulty(total);
  Eigen::Index at = 0;
  for (std::size_t r = 0; r < runs.value.size(); ++r) {
    const Eigen::Index n = runs.value[r].size();
    value.segment(at, n) = runs.value[r];
    speed.segment(at, n) = runs.speed[r];
    faulty.segment(at, n).setConstant(runs.faulty[r]);
    at += n;
  }
  f.binned =
      monitor::ComputeBinnedClassStatistics(value, speed, faulty, options.bins, options.criterion);
  f.bin_center = f.binned.bin_center;
  f.samples = f.binned.count[0] + f.binned.count[1];
  f.weight = f.binned.weight;
}

void CheckRuns(const LabelledRuns& runs, const std::string& source) {
  const std::size_t n = runs.value.size();
  if (runs.speed.size() != n || runs.faulty.size() != n || runs.labels.size() != n) {
    throw InternalError("FitWeights: labelled runs of unequal sizes");
  }
  long count[2] = {0, 0};
  for (std::size_t r = 0; r < n; ++r) {
    if (runs.value[r].size() != runs.speed[r].size() || runs.value[r].size() < 1) {
      throw InputError(source + ": execution '" + runs.labels[r] + "' has no samples");
    }
    ++count[runs.faulty[r] ? 1 : 0];
  }
  for (int c = 0; c < 2; ++c) {
    if (count[c] < 2) {
      throw InputError(source + ": the " + (c == 0 ? "fault-free" : "faulty") + " class has " +
                       std::to_string(count[c]) + " execution(s); each class needs at least 2");
    }
  }
}

}  // namespace

WeightsFit FitWeights(const LabelledRuns& runs, const WeightsFitOptions& options,
                      const std::string& source) {
  CheckRuns(runs, source);
  WeightsFit f;
  for (bool faulty : runs.faulty) ++f.runs[faulty ? 1 : 0];
  f.statistics = options.statistics;
  if (f.statistics == WeightStatistics::kAuto) {
    f.statistics =
        AllSameLength(runs) ? WeightStatistics::kSynchronised : WeightStatistics::kBinned;
  }
  if (f.statistics == WeightStatistics::kSynchronised && !AllSameLength(runs)) {
    throw InputError(source +
                     ": synchronised statistics need executions of one length; use binned");
  }
  if (f.statistics == WeightStatistics::kSynchronised) {
    Synchronised(runs, options, f);
  } else {
    Binned(runs, options, f);
  }
  // Fit to the weights scaled to a largest magnitude of 1.
  double largest = 0.0;
  for (double w : f.weight) {
    if (std::isfinite(w)) largest = std::max(largest, std::abs(w));
  }
  if (!(largest > 0.0)) {
    throw InputError(source + ": no speed bin in [" + FormatNumber(options.bins.speed_min) + ", " +
                     FormatNumber(options.bins.speed_max) + ") rad/s has " +
                     std::to_string(options.bins.min_samples_per_bin) +
                     " samples of each class and a nonzero weight");
  }
  f.scaled = f.weight / largest;
  f.fit = monitor::FitSechTanh(f.bin_center, f.scaled, options.fit);
  return f;
}

nlohmann::ordered_json SechTanhFitJson(const monitor::SechTanhFitSummary& fit) {
  const monitor::SechTanhWeighting& w = fit.weighting;
  const auto band = w.HalfMaximumBand();
  nlohmann::ordered_json j;
  j["alpha"] = w.alpha;
  j["beta"] = w.beta;
  j["amplitude"] = w.amplitude;
  j["alpha_stderr"] = fit.alpha_stderr;
  j["beta_stderr"] = fit.beta_stderr;
  j["amplitude_stderr"] = fit.amplitude_stderr;
  j["peak_speed"] = w.PeakSpeed();
  j["half_max_band"] = {band.first, band.second};
  j["converged"] = fit.converged;
  j["termination"] = fit.termination;
  j["message"] = fit.message;
  j["initial_cost"] = fit.initial_cost;
  j["cost"] = fit.final_cost;
  j["points"] = fit.point_count;
  j["iterations"] = fit.iterations;
  j["ceres_report"] = fit.ceres_brief_report;
  return j;
}

std::string CriterionName(monitor::WeightCriterion criterion) {
  return criterion == monitor::WeightCriterion::kFisher ? "fisher" : "mean-difference";
}

std::string StatisticsName(WeightStatistics statistics) {
  switch (statistics) {
    case WeightStatistics::kAuto:
      return "auto";
    case WeightStatistics::kSynchronised:
      return "synchronised";
    case WeightStatistics::kBinned:
      break;
  }
  return "binned";
}

monitor::WeightCriterion ParseCriterion(const std::string& text) {
  for (auto c : {monitor::WeightCriterion::kFisher, monitor::WeightCriterion::kMeanDifference}) {
    if (text == CriterionName(c)) return c;
  }
  throw InputError("expected fisher or mean-difference, found '" + text + "'");
}

WeightStatistics ParseStatistics(const std::string& text) {
  for (auto s :
       {WeightStatistics::kAuto, WeightStatistics::kSynchronised, WeightStatistics::kBinned}) {
    if (text == StatisticsName(s)) return s;
  }
  throw InputError("expected auto, synchronised or binned, found '" + text + "'");
}

}  // namespace repmon::experiments
