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

namespace {

/// The components every reference vector has and that vary among them (InputError: none).
std::vector<Eigen::Index> UsedComponents(const std::vector<Eigen::VectorXd>& reference) {
  if (reference.size() < 2) throw InputError("Mahalanobis: expected at least 2 reference vectors");
  const Eigen::Index size = reference.front().size();
  for (const Eigen::VectorXd& v : reference) {
    if (v.size() != size) throw InputError("Mahalanobis: reference vectors of different sizes");
  }
  std::vector<Eigen::Index> used;
  for (Eigen::Index c = 0; c < size; ++c) {
    bool everywhere = true, varies = false;
    for (const Eigen::VectorXd& v : reference) {
      everywhere = everywhere && std::isfinite(v(c));
      varies = varies || v(c) != reference.front()(c);
    }
    if (everywhere && varies) used.push_back(c);
  }
  if (used.empty()) {
    throw InputError("Mahalanobis: no component that every reference vector has and that varies");
  }
  return used;
}

}  // namespace

MahalanobisDistance::MahalanobisDistance(const std::vector<Eigen::VectorXd>& reference)
    : used_(UsedComponents(reference)) {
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

Eigen::MatrixXd LeavePairOutMahalanobis(const std::vector<Eigen::VectorXd>& vectors) {
  const std::vector<Eigen::Index> used = UsedComponents(vectors);
  const auto n = static_cast<Eigen::Index>(vectors.size());
  const auto d = static_cast<Eigen::Index>(used.size());
  if (n < d + 4) {
    throw InputError("Mahalanobis: leaving pairs out needs at least " + std::to_string(d + 4) +
                     " vectors for " + std::to_string(d) + " components, got " + std::to_string(n));
  }
  Eigen::MatrixXd y(n, d);
  for (Eigen::Index r = 0; r < n; ++r) y.row(r) = vectors[static_cast<std::size_t>(r)](used);
  y = y.rowwise() - y.colwise().mean();
  // g = Y A^-1 Y' for the scatter A = Y'Y, solved on the correlation scale for conditioning.
  const Eigen::MatrixXd scatter = y.transpose() * y;
  const Eigen::VectorXd inverse_sd = scatter.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = y * inverse_sd.asDiagonal();
  const Eigen::MatrixXd g = scaled * (scaled.transpose() * scaled).ldlt().solve(scaled.transpose());
  // Leaving out i shrinks the scatter by c1 u u' with u = y_i; leaving out k next shrinks it by
  // c2 z z' with z = y_k + y_i / (n - 1) (k's offset from the mean without i). Every vector
  // involved is a combination of y_i and y_k, so Sherman-Morrison needs only g's 2 x 2 block.
  const auto nn = static_cast<double>(n);
  const double c1 = nn / (nn - 1.0), c2 = (nn - 1.0) / (nn - 2.0);
  const Eigen::Vector2d u(1.0, 0.0), z(1.0 / (nn - 1.0), 1.0), delta(1.0, -1.0);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = i + 1; k < n; ++k) {
      Eigen::Matrix2d h;
      h << g(i, i), g(i, k), g(i, k), g(k, k);
      const double without_i = 1.0 - c1 * u.dot(h * u);
      auto form_b = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.dot(h * b) + c1 * a.dot(h * u) * u.dot(h * b) / without_i;
      };
      const double without_both = 1.0 - c2 * form_b(z, z);
      if (!(without_i > 1e-10 && without_both > 1e-10)) {
        throw InputError("Mahalanobis: the covariance is singular without vectors " +
                         std::to_string(i) + " and " + std::to_string(k));
      }
      const double form = form_b(delta, delta) + c2 * std::pow(form_b(delta, z), 2) / without_both;
      out(i, k) = out(k, i) = std::sqrt(std::max((nn - 3.0) * form, 0.0));
    }
  }
  return out;
}

}  // namespace repmon::monitor
