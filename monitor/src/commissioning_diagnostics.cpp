#include "repmon/monitor/commissioning_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/monitor/detection.hpp"

namespace repmon::monitor {

namespace {

/// Mann-Kendall: S = sum over pairs i < j of sign(x_j - x_i) and its variance with the tie
/// correction (Kendall 1975), and the pairs tied in value. O(n^2): commissionings are short.
struct MannKendall {
  double s = 0.0, variance = 0.0, tied_pairs = 0.0;
};

MannKendall MannKendallOf(const Eigen::Ref<const Eigen::VectorXd>& values) {
  const Eigen::Index n = values.size();
  MannKendall out;
  for (Eigen::Index j = 1; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      out.s += static_cast<double>((values(j) > values(i)) - (values(j) < values(i)));
    }
  }
  std::map<double, long> ties;
  for (Eigen::Index i = 0; i < n; ++i) ++ties[values(i)];
  const auto nd = static_cast<double>(n);
  out.variance = nd * (nd - 1.0) * (2.0 * nd + 5.0);
  for (const auto& [value, count] : ties) {
    const auto t = static_cast<double>(count);
    out.variance -= t * (t - 1.0) * (2.0 * t + 5.0);
    out.tied_pairs += 0.5 * t * (t - 1.0);
  }
  out.variance /= 18.0;
  return out;
}

/// Sorts y[from, to) ascending and returns its pairs i < j with y_j <= y_i (merge sort).
double CountNonRising(std::vector<double>& y, std::vector<double>& scratch, std::size_t from,
                      std::size_t to) {
  if (to - from < 2) return 0.0;
  const std::size_t middle = from + (to - from) / 2;
  double count = CountNonRising(y, scratch, from, middle) + CountNonRising(y, scratch, middle, to);
  std::size_t a = from, b = middle, k = from;
  while (a < middle || b < to) {
    // An element of the right half passes every left element not below it.
    if (b == to || (a < middle && y[a] < y[b])) {
      scratch[k++] = y[a++];
    } else {
      count += static_cast<double>(middle - a);
      scratch[k++] = y[b++];
    }
  }
  std::copy(scratch.begin() + static_cast<std::ptrdiff_t>(from),
            scratch.begin() + static_cast<std::ptrdiff_t>(to),
            y.begin() + static_cast<std::ptrdiff_t>(from));
  return count;
}

/// The n (n - 1) / 2 pairwise slopes (x_j - x_i) / (j - i) of a sequence, counted and ranked
/// without forming them; holds the two buffers every count sorts in.
class PairwiseSlopes {
 public:
  explicit PairwiseSlopes(const Eigen::Ref<const Eigen::VectorXd>& x)
      : x_(x),
        range_(x.maxCoeff() - x.minCoeff()),
        y_(static_cast<std::size_t>(x.size())),
        scratch_(y_.size()) {}

  /// The slopes at most b: the pairs with y_j <= y_i, y_k = x_k - b k.
  double AtMost(double b) {
    for (Eigen::Index k = 0; k < x_.size(); ++k) {
      y_[static_cast<std::size_t>(k)] = x_(k) - b * static_cast<double>(k);
    }
    return CountNonRising(y_, scratch_, 0, y_.size());
  }

  /// The slope of rank `rank` (1-based, ascending), by bisection on b (the count of slopes at
  /// most b rises with b): to within 2^-52 of the values' range in O(n log n) per step. Every
  /// slope lies in [-range, range].
  double OfRank(double rank) {
    if (range_ == 0.0) return 0.0;
    double low = -range_, high = range_;
    while (high - low > range_ * std::numeric_limits<double>::epsilon()) {
      const double middle = low + 0.5 * (high - low);
      if (middle <= low || middle >= high) break;
      (AtMost(middle) >= rank ? high : low) = middle;
    }
    return high;
  }

  /// The median slope: between the two middle ones when their count is even.
  double Median(double slopes) {
    const double middle = 0.5 * (slopes + 1.0);
    const double below = OfRank(std::floor(middle));
    if (middle == std::floor(middle)) return below;
    return 0.5 * (below + OfRank(std::ceil(middle)));
  }

  /// The slope of rank `rank` rounded to the nearest integer (half to even) within 1 .. slopes.
  double OfRoundedRank(double rank, double slopes) {
    return OfRank(std::clamp(std::nearbyint(rank), 1.0, slopes));
  }

 private:
  Eigen::Ref<const Eigen::VectorXd> x_;
  double range_;
  std::vector<double> y_, scratch_;
};

}  // namespace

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
  const MannKendall mk = MannKendallOf(values);
  const auto nd = static_cast<double>(n);
  const double pairs = 0.5 * nd * (nd - 1.0);
  d.trend_tau = mk.s / std::sqrt(pairs * (pairs - mk.tied_pairs));
  if (mk.variance > 0.0) {
    const double z = (mk.s - (mk.s > 0.0 ? 1.0 : mk.s < 0.0 ? -1.0 : 0.0)) / std::sqrt(mk.variance);
    d.trend_p_value = std::erfc(std::abs(z) / std::sqrt(2.0));
  }
  PairwiseSlopes slopes(values);
  d.trend_slope = slopes.Median(pairs);
  const double c = NormalQuantile(1.0 - 0.5 * kTrendSignificance) * std::sqrt(mk.variance);
  d.trend_slope_low = slopes.OfRoundedRank(0.5 * (pairs - c), pairs);
  d.trend_slope_high = slopes.OfRoundedRank(0.5 * (pairs + c) + 1.0, pairs);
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
