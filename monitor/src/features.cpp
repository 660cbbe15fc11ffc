#include "repmon/monitor/features.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "repmon/error.hpp"

namespace repmon::monitor {

SignalMoments ComputeMoments(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  if (samples.size() < 2) throw InputError("moments: expected at least 2 samples");
  if (!samples.allFinite()) throw InputError("moments: samples must be finite");
  const auto n = static_cast<double>(samples.size());
  SignalMoments m;
  m.mean = samples.mean();
  m.rms = std::sqrt(samples.squaredNorm() / n);
  const Eigen::ArrayXd centred = samples.array() - m.mean;
  const double m2 = centred.square().sum() / n;
  if (!(m2 > 0.0)) throw InputError("moments: the samples have no spread");
  m.standard_deviation = std::sqrt(m2);
  m.kurtosis = centred.square().square().sum() / n / (m2 * m2);
  return m;
}

bool SpeedBins::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(std::isfinite(speed_min) && std::isfinite(speed_max) && speed_min < speed_max)) {
    return fail("speed bins: expected finite speed_min < speed_max");
  }
  if (bins < 1 || bins > 10000) return fail("speed bins: expected 1 to 10,000 bins");
  if (min_samples < 1) return fail("speed bins: expected a minimum of at least 1 sample");
  return true;
}

Eigen::VectorXd SpeedBinnedMean(const Eigen::Ref<const Eigen::VectorXd>& value,
                                const Eigen::Ref<const Eigen::VectorXd>& speed,
                                const SpeedBins& bins) {
  std::string why;
  if (!bins.IsValid(&why)) throw InputError(why);
  if (value.size() != speed.size()) {
    throw InputError("speed-binned mean: expected as many speeds as values");
  }
  if (!value.allFinite() || !speed.allFinite()) {
    throw InputError("speed-binned mean: values and speeds must be finite");
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(bins.bins);
  Eigen::VectorXi count = Eigen::VectorXi::Zero(bins.bins);
  const double width = (bins.speed_max - bins.speed_min) / static_cast<double>(bins.bins);
  for (Eigen::Index k = 0; k < value.size(); ++k) {
    if (speed(k) < bins.speed_min || speed(k) > bins.speed_max) continue;
    const auto b =
        std::min(bins.bins - 1, static_cast<Eigen::Index>((speed(k) - bins.speed_min) / width));
    sum(b) += value(k);
    ++count(b);
  }
  Eigen::VectorXd mean(bins.bins);
  for (Eigen::Index b = 0; b < bins.bins; ++b) {
    mean(b) =
        count(b) >= bins.min_samples ? sum(b) / count(b) : std::numeric_limits<double>::quiet_NaN();
  }
  return mean;
}

MahalanobisDistance::MahalanobisDistance(const std::vector<Eigen::VectorXd>& reference) {
  if (reference.size() < 2) throw InputError("Mahalanobis: expected at least 2 reference vectors");
  const Eigen::Index size = reference.front().size();
  for (const Eigen::VectorXd& v : reference) {
    if (v.size() != size) throw InputError("Mahalanobis: reference vectors of different sizes");
  }
  // The components every reference vector has and that vary among them.
  for (Eigen::Index c = 0; c < size; ++c) {
    bool everywhere = true, varies = false;
    for (const Eigen::VectorXd& v : reference) {
      everywhere = everywhere && std::isfinite(v(c));
      varies = varies || v(c) != reference.front()(c);
    }
    if (everywhere && varies) used_.push_back(c);
  }
  if (used_.empty()) {
    throw InputError("Mahalanobis: no component that every reference vector has and that varies");
  }
  const auto d = static_cast<Eigen::Index>(used_.size());
  Eigen::MatrixXd x(static_cast<Eigen::Index>(reference.size()), d);
  for (std::size_t r = 0; r < reference.size(); ++r) {
    x.row(static_cast<Eigen::Index>(r)) = reference[r](used_).transpose();
  }
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd covariance =
      centred.transpose() * centred / static_cast<double>(x.rows() - 1);
  // On the correlation scale, so that the ridge treats components of any units alike.
  const Eigen::VectorXd inverse_sd = covariance.diagonal().cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd correlation = inverse_sd.asDiagonal() * covariance * inverse_sd.asDiagonal();
  correlation.diagonal().array() += 1e-9;
  inverse_ = inverse_sd.asDiagonal() * correlation.ldlt().solve(Eigen::MatrixXd::Identity(d, d)) *
             inverse_sd.asDiagonal();
}

double MahalanobisDistance::operator()(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  const Eigen::VectorXd difference = a(used_) - b(used_);
  if (!difference.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(std::max(difference.dot(inverse_ * difference), 0.0));
}

}  // namespace repmon::monitor
