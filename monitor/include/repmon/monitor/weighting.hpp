#pragma once
// Weighting of the monitored data before its density is estimated (the paper's Eqs. 10, 21).
// Named "weighting" throughout: the paper's w also stands for the wear level.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace repmon::monitor {

/// w(v) = amplitude * sech(beta v) * tanh(alpha v). Odd in v; alpha, beta in s/rad.
struct SechTanhWeighting {
  double alpha = 1.45e-2;  ///< the paper's fitted value
  double beta = 4.55e-2;   ///< the paper's fitted value
  double amplitude = 1.0;

  double operator()(double speed) const;
  Eigen::VectorXd operator()(const Eigen::Ref<const Eigen::VectorXd>& speeds) const;
  /// The speed > 0 where the weighting peaks (found numerically), and the two speeds where it
  /// falls to half its peak.
  double PeakSpeed() const;
  std::pair<double, double> HalfMaximumBand() const;
  bool IsValid(std::string* why) const;
};

/// Parses "sech-tanh" (the paper's alpha, beta) or "sech-tanh:ALPHA,BETA".
SechTanhWeighting ParseSechTanh(std::string_view text);

/// The weighted data y_i * weighting_i (Hadamard product, Eq. 10); sizes must match.
Eigen::VectorXd ApplyWeighting(const Eigen::Ref<const Eigen::VectorXd>& samples,
                               const Eigen::Ref<const Eigen::VectorXd>& weighting);

}  // namespace repmon::monitor
