#include "repmon/monitor/detection.hpp"

#include "distance_terms.hpp"
#include "repmon/error.hpp"
#include "special_functions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>

namespace repmon::monitor {

PairDistances ComputePairDistances(std::size_t class0_size, std::size_t class1_size,
                                   const std::function<double(std::size_t, std::size_t)>& distance,
                                   const std::atomic<bool>* stop) {
  if (class0_size < 2 || class1_size < 2) {
    throw InputError("detection: each class needs at least 2 executions, got " +
                     std::to_string(class0_size) + " and " + std::to_string(class1_size));
  }
  const auto check_stop = [stop] {
    if (stop != nullptr && stop->load()) throw Interrupted("detection: interrupted");
  };
  const std::size_t all = class0_size + class1_size;
  std::vector<double> h0;
  std::vector<double> h1;
  h0.reserve(class0_size * (class0_size - 1) / 2 + class1_size * (class1_size - 1) / 2);
  h1.reserve(class0_size * class1_size);
  // Same-class pairs of class 0, then of class 1, then the cross-class pairs: the order the
  // statistics have always been listed in.
  auto same = [&](std::size_t begin, std::size_t end) {
    for (std::size_t a = begin; a < end; ++a) {
      check_stop();
      for (std::size_t b = a + 1; b < end; ++b) h0.push_back(distance(a, b));
    }
  };
  same(0, class0_size);
  same(class0_size, all);
  for (std::size_t a = 0; a < class0_size; ++a) {
    check_stop();
    for (std::size_t b = class0_size; b < all; ++b) h1.push_back(distance(a, b));
  }
  PairDistances result;
  result.same_class = Eigen::Map<Eigen::VectorXd>(h0.data(), static_cast<Eigen::Index>(h0.size()));
  result.cross_class = Eigen::Map<Eigen::VectorXd>(h1.data(), static_cast<Eigen::Index>(h1.size()));
  return result;
}

namespace {

// Execution k of the two classes numbered class 0 first, as ComputePairDistances numbers them.
const DensityEstimate& EstimateOf(std::span<const DensityEstimate> class0,
                                  std::span<const DensityEstimate> class1, std::size_t k) {
  return k < class0.size() ? class0[k] : class1[k - class0.size()];
}

// Hellinger over all pairs with each estimate's square roots taken once, not once per pair: per
// point the same operations as Distance (HellingerIntegrand of the roots), so the same bits
// (Detection.HellingerPairsAreDistanceToTheBit).
PairDistances HellingerPairs(std::span<const DensityEstimate> class0,
                             std::span<const DensityEstimate> class1,
                             const std::atomic<bool>* stop) {
  const std::size_t all = class0.size() + class1.size();
  std::vector<Eigen::VectorXd> roots(all);
  for (std::size_t k = 0; k < all; ++k) {
    detail::CheckSameGrid(EstimateOf(class0, class1, k), EstimateOf(class0, class1, 0));
    roots[k] = detail::HellingerRoots(EstimateOf(class0, class1, k).density);
  }
  return ComputePairDistances(
      class0.size(), class1.size(),
      [&](std::size_t a, std::size_t b) {
        const DensityEstimate& p = EstimateOf(class0, class1, a);
        const DensityEstimate& q = EstimateOf(class0, class1, b);
        const Eigen::VectorXd integrand = detail::HellingerIntegrand(roots[a], roots[b]);
        return detail::OverlapDistance(Metric::kHellinger, Integrate(p.grid, integrand),
                                       p.density == q.density);
      },
      stop);
}

}  // namespace

PairDistances ComputePairDistances(std::span<const DensityEstimate> class0,
                                   std::span<const DensityEstimate> class1, Metric metric,
                                   const std::atomic<bool>* stop) {
  if (metric == Metric::kHellinger && class0.size() >= 2 && class1.size() >= 2) {
    return HellingerPairs(class0, class1, stop);
  }
  return ComputePairDistances(
      class0.size(), class1.size(),
      [&](std::size_t a, std::size_t b) {
        return Distance(EstimateOf(class0, class1, a), EstimateOf(class0, class1, b), metric);
      },
      stop);
}

bool DetectionOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(false_alarm_probability > 0.0 && false_alarm_probability < 1.0)) {
    return fail("the false alarm probability must lie in (0, 1)");
  }
  if (!(confidence_level > 0.0 && confidence_level < 1.0)) {
    return fail("the confidence level must lie in (0, 1)");
  }
  if (roc_points < 2) return fail("the ROC needs at least 2 points");
  return true;
}

double SortedQuantile(const std::vector<double>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = at - static_cast<double>(below);
  if (fraction == 0.0) return sorted[below];
  if (std::isinf(sorted[above])) return sorted[above];
  if (std::isinf(sorted[below])) return sorted[below];
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw InputError("NormalQuantile: p must lie in (0, 1)");
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  const double low = 0.02425;
  double x = 0.0;
  if (p < low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

std::pair<double, double> WilsonInterval(double successes, double trials, double confidence) {
  if (!(trials > 0.0) || successes < 0.0 || successes > trials) {
    throw InputError("WilsonInterval: need 0 <= successes <= trials, trials > 0");
  }
  const double z = NormalQuantile(0.5 + confidence / 2.0);
  const double p = successes / trials;
  const double z2n = z * z / trials;
  const double centre = (p + z2n / 2.0) / (1.0 + z2n);
  const double half = z * std::sqrt(p * (1.0 - p) / trials + z2n / (4.0 * trials)) / (1.0 + z2n);
  // The interval always contains p; the clamps only undo rounding at p = 0 and p = 1.
  return {std::clamp(centre - half, 0.0, p), std::clamp(centre + half, p, 1.0)};
}

namespace {

/// The x with P(a, x) = p, by bisection on [0, upper] (P rises in x).
double GammaPQuantile(double a, double p) {
  double lower = 0.0, upper = a + 10.0 * std::sqrt(a) + 50.0;
  while (RegularisedGammaP(a, upper) < p) upper *= 2.0;
  for (int i = 0; i < 200 && upper - lower > 1e-14 * upper; ++i) {
    const double mid = 0.5 * (lower + upper);
    (RegularisedGammaP(a, mid) < p ? lower : upper) = mid;
  }
  return 0.5 * (lower + upper);
}

}  // namespace

std::pair<double, double> PoissonMeanInterval(long count, double confidence) {
  if (count < 0 || !(confidence > 0.0 && confidence < 1.0)) {
    throw InputError("PoissonMeanInterval: need a count >= 0 and a confidence in (0, 1)");
  }
  const double tail = (1.0 - confidence) / 2.0;
  const auto k = static_cast<double>(count);
  // P(X >= k | m) = P(k, m) and P(X <= k | m) = 1 - P(k + 1, m) for a Poisson X of mean m.
  const double lower = count == 0 ? 0.0 : GammaPQuantile(k, tail);
  return {lower, GammaPQuantile(k + 1.0, 1.0 - tail)};
}

DetectionPerformance EvaluateDetection(const Eigen::Ref<const Eigen::VectorXd>& h0,
                                       const Eigen::Ref<const Eigen::VectorXd>& h1,
                                       const DetectionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("detection: " + why);
  if (h0.size() == 0 || h1.size() == 0) {
    throw InputError("detection: both H0 and H1 need at least one value");
  }
  if (!h0.allFinite() || !h1.allFinite()) {
    throw InputError("detection: H0 and H1 values must be finite");
  }
  std::vector<double> s0(h0.data(), h0.data() + h0.size());
  std::vector<double> s1(h1.data(), h1.data() + h1.size());
  std::sort(s0.begin(), s0.end());
  std::sort(s1.begin(), s1.end());
  const auto n0 = static_cast<double>(s0.size());
  const auto n1 = static_cast<double>(s1.size());
  // Fractions strictly above a threshold t.
  auto above = [](const std::vector<double>& sorted, double t) {
    return static_cast<double>(sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), t));
  };

  DetectionPerformance result;
  result.h0_count = h0.size();
  result.h1_count = h1.size();
  // Candidate thresholds are the H0 values themselves, ascending; the first one whose
  // exceedance fraction is <= Pf gives the most powerful test at that level.
  result.threshold = s0.back();
  for (double t : s0) {
    if (above(s0, t) / n0 <= options.false_alarm_probability) {
      result.threshold = t;
      break;
    }
  }
  result.false_alarm_probability = above(s0, result.threshold) / n0;
  const double detections = above(s1, result.threshold);
  result.detection_probability = detections / n1;
  std::tie(result.pd_lower, result.pd_upper) =
      WilsonInterval(detections, n1, options.confidence_level);

  // AUC by the Mann-Whitney count over the two sorted samples.
  double greater = 0.0;
  double ties = 0.0;
  for (double v : s1) {
    const auto lower = std::lower_bound(s0.begin(), s0.end(), v);
    const auto upper = std::upper_bound(lower, s0.end(), v);
    greater += static_cast<double>(lower - s0.begin());
    ties += static_cast<double>(upper - lower);
  }
  result.auc = (greater + 0.5 * ties) / (n0 * n1);

  // ROC at thresholds spread over the pooled range, from everything-alarms to nothing-alarms.
  const double lo = std::min(s0.front(), s1.front());
  const double hi = std::max(s0.back(), s1.back());
  const Eigen::Index m = options.roc_points;
  result.roc_pf.resize(m);
  result.roc_pd.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    // k = 0 is a threshold just below everything (Pf = Pd = 1); k = m-1 is the maximum (0, 0).
    const double t = k == 0 ? std::nextafter(lo, -INFINITY)
                            : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(m - 1);
    result.roc_pf(m - 1 - k) = above(s0, t) / n0;
    result.roc_pd(m - 1 - k) = above(s1, t) / n1;
  }
  return result;
}

}  // namespace repmon::monitor
