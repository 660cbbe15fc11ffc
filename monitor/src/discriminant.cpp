#include "repmon/monitor/discriminant.hpp"

#include "repmon/error.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace repmon::monitor {
namespace {

void CheckPair(const ClassStatistics& a, const ClassStatistics& b) {
  if (a.mean.size() != b.mean.size() || a.variance.size() != a.mean.size() ||
      b.variance.size() != b.mean.size()) {
    throw InputError("discriminant: the two classes have different sample counts (" +
                     std::to_string(a.mean.size()) + " and " + std::to_string(b.mean.size()) + ")");
  }
}

}  // namespace

ClassStatistics ComputeClassStatistics(const Eigen::Ref<const Eigen::MatrixXd>& runs) {
  if (runs.rows() < 2) {
    throw InputError("discriminant: a class needs at least 2 runs, got " +
                     std::to_string(runs.rows()));
  }
  if (runs.cols() == 0) throw InputError("discriminant: runs have no samples");
  if (!runs.allFinite()) throw InputError("discriminant: runs must be finite");
  ClassStatistics stats;
  stats.run_count = runs.rows();
  stats.mean = runs.colwise().mean().transpose();
  stats.variance =
      (runs.rowwise() - stats.mean.transpose()).array().square().colwise().mean().transpose();
  return stats;
}

Eigen::VectorXd MeanDifferenceWeights(const ClassStatistics& fault_free,
                                      const ClassStatistics& faulty) {
  CheckPair(fault_free, faulty);
  const Eigen::VectorXd difference = faulty.mean - fault_free.mean;
  const double norm = difference.norm();
  if (!(norm > 0.0)) throw InputError("discriminant: the class means are identical");
  return difference / norm;
}

Eigen::VectorXd FisherWeights(const ClassStatistics& fault_free, const ClassStatistics& faulty,
                              double variance_floor) {
  CheckPair(fault_free, faulty);
  const Eigen::VectorXd total = (faulty.variance + fault_free.variance).cwiseMax(variance_floor);
  return (faulty.mean - fault_free.mean).cwiseQuotient(total);
}

bool WorstCaseOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(std::isfinite(speed_min) && std::isfinite(speed_max) && speed_min < speed_max)) {
    return fail("worst-case speed range must be finite with speed_min < speed_max");
  }
  if (bins < 1 || bins > kMaxWorstCaseBins) {
    return fail("worst-case estimate needs 1 to 100,000 speed bins (kMaxWorstCaseBins)");
  }
  if (min_samples_per_bin < 1) return fail("min_samples_per_bin must be >= 1");
  if (!(variance_floor > 0.0)) return fail("variance_floor must be > 0");
  return true;
}

WorstCaseEnvelope ComputeWorstCaseEnvelope(const ClassStatistics& fault_free,
                                           const ClassStatistics& faulty,
                                           const Eigen::Ref<const Eigen::VectorXd>& speed,
                                           const WorstCaseOptions& options) {
  CheckPair(fault_free, faulty);
  std::string why;
  if (!options.IsValid(&why)) throw InputError("discriminant: " + why);
  if (speed.size() != fault_free.mean.size()) {
    throw InputError("discriminant: expected " + std::to_string(fault_free.mean.size()) +
                     " speeds, got " + std::to_string(speed.size()));
  }
  const Eigen::Index bins = options.bins;
  const double width = (options.speed_max - options.speed_min) / static_cast<double>(bins);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  WorstCaseEnvelope envelope;
  envelope.bin_center.resize(bins);
  envelope.mean_difference = Eigen::VectorXd::Constant(bins, kNan);
  envelope.total_variance = Eigen::VectorXd::Constant(bins, kNan);
  envelope.weight = Eigen::VectorXd::Constant(bins, kNan);
  envelope.sample_count = Eigen::VectorXi::Zero(bins);
  for (Eigen::Index b = 0; b < bins; ++b) {
    envelope.bin_center(b) = options.speed_min + (static_cast<double>(b) + 0.5) * width;
  }
  for (Eigen::Index i = 0; i < speed.size(); ++i) {
    const double v = speed(i);
    if (!(v >= options.speed_min && v < options.speed_max)) continue;
    const auto b = std::min(bins - 1, static_cast<Eigen::Index>((v - options.speed_min) / width));
    const double difference = faulty.mean(i) - fault_free.mean(i);
    const double total = faulty.variance(i) + fault_free.variance(i);
    if (envelope.sample_count(b) == 0 ||
        std::abs(difference) < std::abs(envelope.mean_difference(b))) {
      envelope.mean_difference(b) = difference;
    }
    if (envelope.sample_count(b) == 0 || total > envelope.total_variance(b)) {
      envelope.total_variance(b) = total;
    }
    ++envelope.sample_count(b);
  }
  for (Eigen::Index b = 0; b < bins; ++b) {
    if (envelope.sample_count(b) < options.min_samples_per_bin) {
      envelope.mean_difference(b) = kNan;
      envelope.total_variance(b) = kNan;
      continue;
    }
    envelope.weight(b) =
        envelope.mean_difference(b) / std::max(envelope.total_variance(b), options.variance_floor);
  }
  return envelope;
}

}  // namespace repmon::monitor
