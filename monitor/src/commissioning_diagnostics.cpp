#include "repmon/monitor/commissioning_diagnostics.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "repmon/error.hpp"

namespace repmon::monitor {

CommissioningDiagnostics DiagnoseCommissioning(const Eigen::Ref<const Eigen::VectorXd>& values) {
  const Eigen::Index n = values.size();
  if (n < kMinDiagnosedValues || !values.allFinite()) {
    throw InputError("diagnostics: need at least " + std::to_string(kMinDiagnosedValues) +
                     " finite commissioning values, got " + std::to_string(n));
  }
  CommissioningDiagnostics d;
  d.values = n;
  const Eigen::ArrayXd centred = values.array() - values.mean();
  const double total = centred.square().sum();
  d.lag1_autocorrelation = total > 0.0 ? (centred.head(n - 1) * centred.tail(n - 1)).sum() / total
                                       : std::numeric_limits<double>::quiet_NaN();
  // Mann-Kendall: S = sum over pairs i < j of sign(x_j - x_i) (Kendall 1975, tie-corrected
  // variance). O(n^2): commissionings are short.
  double s = 0.0;
  for (Eigen::Index j = 1; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      s += static_cast<double>((values(j) > values(i)) - (values(j) < values(i)));
    }
  }
  std::map<double, long> ties;
  for (Eigen::Index i = 0; i < n; ++i) ++ties[values(i)];
  const auto nd = static_cast<double>(n);
  double variance = nd * (nd - 1.0) * (2.0 * nd + 5.0);
  double tied_pairs = 0.0;
  for (const auto& [value, count] : ties) {
    const auto t = static_cast<double>(count);
    variance -= t * (t - 1.0) * (2.0 * t + 5.0);
    tied_pairs += 0.5 * t * (t - 1.0);
  }
  variance /= 18.0;
  const double pairs = 0.5 * nd * (nd - 1.0);
  d.trend_tau = s / std::sqrt(pairs * (pairs - tied_pairs));
  if (variance > 0.0) {
    const double z = (s - (s > 0.0 ? 1.0 : s < 0.0 ? -1.0 : 0.0)) / std::sqrt(variance);
    d.trend_p_value = std::erfc(std::abs(z) / std::sqrt(2.0));
  }
  return d;
}

std::string CommissioningDiagnostics::Warning(const std::string& what) const {
  if (!Trends()) return {};
  std::ostringstream out;
  out << std::setprecision(3) << what << " trends over the commissioning (Kendall's tau "
      << trend_tau << ", Mann-Kendall p = " << trend_p_value
      << "): it has no in-control run length, so no threshold can promise one";
  return out.str();
}

}  // namespace repmon::monitor
