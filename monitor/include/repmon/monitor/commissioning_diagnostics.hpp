#pragma once
// Checks of the commissioning statistics that an in-control ARL presumes: no trend (a
// statistic that drifts, say with temperature, has no in-control run length at all) and the
// serial dependence the design has to model.

#include <Eigen/Core>
#include <string>

namespace repmon::monitor {

/// The smallest commissioning the diagnostics judge: below it they are not computed.
inline constexpr long kMinDiagnosedValues = 8;
/// A trend is flagged when the Mann-Kendall test rejects "no trend" at this level.
inline constexpr double kTrendSignificance = 0.01;

struct CommissioningDiagnostics {
  long values = 0;
  /// sum (x_j - mean)(x_(j+1) - mean) / sum (x_j - mean)^2; NaN without spread.
  double lag1_autocorrelation = 0.0;
  /// Kendall's tau of the values against their index, and the Mann-Kendall test's two-sided
  /// p-value for it (normal approximation with the tie correction and a continuity correction).
  double trend_tau = 0.0;
  double trend_p_value = 1.0;
  bool Trends() const { return trend_p_value < kTrendSignificance; }
  /// One line for stderr when the statistic trends; empty otherwise.
  std::string Warning(const std::string& what) const;
};

/// The diagnostics of `values` in commissioning order (InputError for fewer than
/// kMinDiagnosedValues or non-finite values).
CommissioningDiagnostics DiagnoseCommissioning(const Eigen::Ref<const Eigen::VectorXd>& values);

}  // namespace repmon::monitor
