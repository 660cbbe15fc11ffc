#include "repmon/monitor/speed_binned.hpp"

#include <cmath>
#include <limits>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void CheckInputs(const Eigen::Ref<const Eigen::VectorXd>& value,
                 const Eigen::Ref<const Eigen::VectorXd>& speed, Eigen::Index flags,
                 const WorstCaseOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("speed bins: " + why);
  if (speed.size() != value.size() || flags != value.size()) {
    throw InputError("speed bins: expected as many speeds and class flags as values (" +
                     std::to_string(value.size()) + ")");
  }
  if (!value.allFinite() || !speed.allFinite()) {
    throw InputError("speed bins: values and speeds must be finite");
  }
}

}  // namespace

BinnedClassStatistics ComputeBinnedClassStatistics(
    const Eigen::Ref<const Eigen::VectorXd>& value, const Eigen::Ref<const Eigen::VectorXd>& speed,
    const Eigen::Ref<const Eigen::Array<bool, Eigen::Dynamic, 1>>& faulty,
    const WorstCaseOptions& options, WeightCriterion criterion) {
  CheckInputs(value, speed, faulty.size(), options);
  const Eigen::Index bins = options.bins;
  const double width = (options.speed_max - options.speed_min) / static_cast<double>(bins);
  BinnedClassStatistics s;
  s.bin_center.resize(bins);
  for (Eigen::Index b = 0; b < bins; ++b) {
    s.bin_center(b) = options.speed_min + (static_cast<double>(b) + 0.5) * width;
  }
  // Two passes per class (mean, then squared deviations) for an accurate variance.
  Eigen::VectorXd sum[2] = {Eigen::VectorXd::Zero(bins), Eigen::VectorXd::Zero(bins)};
  Eigen::VectorXd squares[2] = {Eigen::VectorXd::Zero(bins), Eigen::VectorXd::Zero(bins)};
  for (auto& c : s.count) c = Eigen::VectorXi::Zero(bins);
  const auto bin_of = [&](Eigen::Index i) -> Eigen::Index {
    const double v = speed(i);
    if (!(v >= options.speed_min && v < options.speed_max)) return -1;
    return std::min(bins - 1, static_cast<Eigen::Index>((v - options.speed_min) / width));
  };
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const Eigen::Index b = bin_of(i);
    if (b < 0) continue;
    const int c = faulty(i) ? 1 : 0;
    sum[c](b) += value(i);
    ++s.count[c](b);
  }
  for (int c = 0; c < 2; ++c) s.mean[c] = sum[c].array() / s.count[c].cast<double>().array();
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const Eigen::Index b = bin_of(i);
    if (b < 0) continue;
    const int c = faulty(i) ? 1 : 0;
    squares[c](b) += (value(i) - s.mean[c](b)) * (value(i) - s.mean[c](b));
  }
  s.weight = Eigen::VectorXd::Constant(bins, kNan);
  for (int c = 0; c < 2; ++c) {
    s.variance[c] = squares[c].array() / s.count[c].cast<double>().array();
  }
  for (Eigen::Index b = 0; b < bins; ++b) {
    if (s.count[0](b) < options.min_samples_per_bin ||
        s.count[1](b) < options.min_samples_per_bin) {
      continue;
    }
    const double difference = s.mean[1](b) - s.mean[0](b);
    s.weight(b) =
        criterion == WeightCriterion::kMeanDifference
            ? difference
            : difference / std::max(s.variance[0](b) + s.variance[1](b), options.variance_floor);
  }
  return s;
}

}  // namespace repmon::monitor
