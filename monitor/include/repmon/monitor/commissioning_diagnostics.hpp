#pragma once
// Checks of the commissioning statistics that an in-control ARL presumes: no trend (a
// statistic that drifts, say with temperature, has no in-control run length at all), for a level
// statistic a trend bounded tightly enough for the promised run length, and the serial dependence
// the design has to model.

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
  /// Sen's (1968) slope per value, the median of the pairwise slopes (x_j - x_i) / (j - i), and
  /// its distribution-free interval at 1 - kTrendSignificance from the Mann-Kendall variance
  /// (Gilbert 1987, section 16.5): the slopes of ranks (N - C) / 2 and (N + C) / 2 + 1 among the
  /// N sorted, C = z * sqrt(Var S), the ranks rounded as R's trend::sens.slope and SciPy's
  /// theilslopes round them.
  double trend_slope = 0.0;
  double trend_slope_low = 0.0;
  double trend_slope_high = 0.0;

  bool Trends() const { return trend_p_value < kTrendSignificance; }
  /// For a level statistic (a distance to a fixed reference: a slow change of conditions, which
  /// a consecutive distance differences out, moves it at first order), whether the commissioning
  /// rules out a trend that matters within `horizon` values: at the slope interval's upper end
  /// the mean rises by less than `slack` (the CUSUM drift's margin over the commissioning mean,
  /// kappa sd) over the horizon. A short commissioning cannot: its interval is too wide.
  bool RulesOutTrendOver(double horizon, double slack) const {
    return trend_slope_high * horizon < slack;
  }
  /// One line for stderr when the statistic trends; empty otherwise.
  std::string Warning(const std::string& what) const;
};

/// The diagnostics of `values` in commissioning order (InputError for fewer than
/// kMinDiagnosedValues or non-finite values).
CommissioningDiagnostics DiagnoseCommissioning(const Eigen::Ref<const Eigen::VectorXd>& values);

}  // namespace repmon::monitor
