#include "repmon/monitor/sample_distance.hpp"

#include <algorithm>
#include <cmath>

#include "repmon/error.hpp"

namespace repmon::monitor {

Eigen::VectorXd SortedSample(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  if (samples.size() == 0) throw InputError("sample distance: an empty sample");
  if (!samples.allFinite()) throw InputError("sample distance: samples must be finite");
  Eigen::VectorXd sorted = samples;
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

SampleDistances DistancesOfSorted(const Eigen::Ref<const Eigen::VectorXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b) {
  const Eigen::Index n = a.size(), m = b.size();
  if (n == 0 || m == 0) throw InputError("sample distance: an empty sample");
  // Walk the union of both samples' values in order; between two consecutive values both
  // empirical distribution functions are constant, so each integral is a sum of rectangles.
  double fa = 0.0, fb = 0.0;  // F_a and F_b just after the current value
  double previous = std::min(a(0), b(0));
  double absolute = 0.0, squared = 0.0, largest = 0.0;
  Eigen::Index i = 0, j = 0;
  while (i < n || j < m) {
    const double x = j == m || (i < n && a(i) <= b(j)) ? a(i) : b(j);
    const double difference = fa - fb;
    absolute += std::abs(difference) * (x - previous);
    squared += difference * difference * (x - previous);
    while (i < n && a(i) == x) ++i;  // ties jump together
    while (j < m && b(j) == x) ++j;
    fa = static_cast<double>(i) / static_cast<double>(n);
    fb = static_cast<double>(j) / static_cast<double>(m);
    largest = std::max(largest, std::abs(fa - fb));
    previous = x;
  }
  return {absolute, largest, std::sqrt(2.0 * squared)};
}

SampleDistances SampleDistancesOf(const Eigen::Ref<const Eigen::VectorXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b) {
  return DistancesOfSorted(SortedSample(a), SortedSample(b));
}

}  // namespace repmon::monitor
