#include "repmon/monitor/rank_correlation.hpp"

#include "repmon/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace repmon::monitor {

Eigen::VectorXd AverageRanks(const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (!values.allFinite()) throw InputError("ranks: values must be finite");
  const Eigen::Index n = values.size();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return values(a) < values(b); });
  Eigen::VectorXd ranks(n);
  for (Eigen::Index first = 0; first < n;) {
    Eigen::Index last = first;  // the run of ties order[first .. last]
    while (last + 1 < n && values(order[static_cast<std::size_t>(last + 1)]) ==
                               values(order[static_cast<std::size_t>(first)])) {
      ++last;
    }
    const double rank = 0.5 * static_cast<double>(first + last) + 1.0;
    for (Eigen::Index k = first; k <= last; ++k) ranks(order[static_cast<std::size_t>(k)]) = rank;
    first = last + 1;
  }
  return ranks;
}

double SpearmanCorrelation(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (x.size() != y.size()) {
    throw InputError("Spearman correlation: " + std::to_string(x.size()) + " x values but " +
                     std::to_string(y.size()) + " y values");
  }
  if (x.size() < 2) throw InputError("Spearman correlation: need at least 2 pairs");
  const Eigen::VectorXd rx = AverageRanks(x);
  const Eigen::VectorXd ry = AverageRanks(y);
  // Both rank vectors have mean (n + 1) / 2.
  const double mean = 0.5 * static_cast<double>(x.size() + 1);
  const Eigen::ArrayXd dx = rx.array() - mean;
  const Eigen::ArrayXd dy = ry.array() - mean;
  const double sxx = (dx * dx).sum();
  const double syy = (dy * dy).sum();
  if (!(sxx > 0.0 && syy > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (dx * dy).sum() / std::sqrt(sxx * syy);
}

}  // namespace repmon::monitor
