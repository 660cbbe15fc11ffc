#include "repmon/monitor/distance.hpp"

#include "repmon/error.hpp"

#include "distance_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace repmon::monitor {
namespace {

double Clamped(double value) {
  return value > 0.0 ? value : 0.0;
}

// F_p - F_q at every grid point, the CDFs by the cumulative trapezoid rule from `start`, their
// difference at the grid's lower end (the overflow cells below it).
Eigen::VectorXd CdfDifference(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& p,
                              const Eigen::Ref<const Eigen::VectorXd>& q, double start = 0.0) {
  const double half_step = 0.5 * grid.Step();
  Eigen::VectorXd difference(grid.size);
  double cumulative = start;
  difference(0) = start;
  for (Eigen::Index i = 1; i < grid.size; ++i) {
    cumulative += half_step * ((p(i - 1) - q(i - 1)) + (p(i) - q(i)));
    difference(i) = cumulative;
  }
  return difference;
}

// term(p_i, q_i) at every grid point; one loop per metric, so that the compiler can vectorise
// each (a switch inside the loop kept the Hellinger integrand's square roots scalar).
template <class Term>
Eigen::VectorXd Pointwise(const Eigen::Ref<const Eigen::VectorXd>& p,
                          const Eigen::Ref<const Eigen::VectorXd>& q, Term term) {
  Eigen::VectorXd integrand(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) integrand(i) = term(p(i), q(i));
  return integrand;
}

// Where q vanishes but p does not, KL is infinite; the smallest normal double stands in for zero
// so that the result stays finite (and large) instead.
constexpr double kFloor = std::numeric_limits<double>::min();

}  // namespace

Metric ParseMetric(std::string_view text) {
  if (text == "hellinger") return Metric::kHellinger;
  if (text == "kl") return Metric::kKullbackLeibler;
  if (text == "js") return Metric::kJensenShannon;
  if (text == "tv") return Metric::kTotalVariation;
  if (text == "bhattacharyya") return Metric::kBhattacharyya;
  if (text == "wasserstein") return Metric::kWasserstein;
  if (text == "ks") return Metric::kKolmogorovSmirnov;
  throw InputError("expected hellinger, kl, js, tv, bhattacharyya, wasserstein or ks, found '" +
                       std::string(text) + "'",
                   ErrorPlace::Parameter("metric"));
}

std::string ToString(Metric metric) {
  switch (metric) {
    case Metric::kHellinger:
      return "hellinger";
    case Metric::kKullbackLeibler:
      return "kl";
    case Metric::kJensenShannon:
      return "js";
    case Metric::kTotalVariation:
      return "tv";
    case Metric::kBhattacharyya:
      return "bhattacharyya";
    case Metric::kWasserstein:
      return "wasserstein";
    case Metric::kKolmogorovSmirnov:
      return "ks";
  }
  return "hellinger";
}

namespace detail {

bool IsOverlapMetric(Metric metric) {
  return metric != Metric::kWasserstein && metric != Metric::kKolmogorovSmirnov;
}

Eigen::VectorXd OverlapIntegrand(Metric metric, const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  switch (metric) {
    case Metric::kHellinger:
      return HellingerIntegrand(HellingerRoots(p), HellingerRoots(q));
    case Metric::kKullbackLeibler:
      return Pointwise(p, q, [](double pi, double qi) {
        const double pc = Clamped(pi);
        return pc > 0.0 ? pc * (std::log(pc) - std::log(std::max(qi, kFloor))) : 0.0;
      });
    case Metric::kJensenShannon:
      return Pointwise(p, q, [](double pi, double qi) {
        const double pc = Clamped(pi);
        const double qc = Clamped(qi);
        const double mi = 0.5 * (pc + qc);
        double term = 0.0;
        if (pc > 0.0) term += pc * std::log(pc / mi);
        if (qc > 0.0) term += qc * std::log(qc / mi);
        return 0.5 * term;
      });
    case Metric::kTotalVariation:
      return Pointwise(p, q, [](double pi, double qi) { return std::abs(pi - qi); });
    default:  // Bhattacharyya
      return Pointwise(p, q,
                       [](double pi, double qi) { return std::sqrt(Clamped(pi) * Clamped(qi)); });
  }
}

Eigen::VectorXd HellingerRoots(const Eigen::Ref<const Eigen::VectorXd>& p) {
  Eigen::VectorXd roots(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) roots(i) = std::sqrt(Clamped(p(i)));
  return roots;
}

Eigen::VectorXd HellingerIntegrand(const Eigen::Ref<const Eigen::VectorXd>& root_p,
                                   const Eigen::Ref<const Eigen::VectorXd>& root_q) {
  return Pointwise(root_p, root_q, [](double a, double b) {
    const double d = a - b;
    return d * d;
  });
}

void CheckSameGrid(const DensityEstimate& p, const DensityEstimate& q) {
  if (p.grid != q.grid) throw InputError("distance: the two estimates are on different grids");
}

double OverlapDistance(Metric metric, double integral, bool identical) {
  switch (metric) {
    case Metric::kHellinger:
      return std::sqrt(std::clamp(0.5 * integral, 0.0, 1.0));
    case Metric::kKullbackLeibler:
      return Clamped(integral);
    case Metric::kJensenShannon:
      return std::clamp(integral, 0.0, std::log(2.0));
    case Metric::kTotalVariation:
      return std::clamp(0.5 * integral, 0.0, 1.0);
    default:  // Bhattacharyya
      return identical || integral >= 1.0 ? 0.0 : -std::log(integral);
  }
}

}  // namespace detail

double Distance(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& q, Metric metric) {
  if (p.size() != grid.size || q.size() != grid.size) {
    throw InputError("distance: expected two densities of " + std::to_string(grid.size) +
                     " points, got " + std::to_string(p.size()) + " and " +
                     std::to_string(q.size()));
  }
  if (metric == Metric::kWasserstein) {
    return Integrate(grid, CdfDifference(grid, p, q).cwiseAbs());
  }
  if (metric == Metric::kKolmogorovSmirnov) {
    return std::min(1.0, CdfDifference(grid, p, q).cwiseAbs().maxCoeff());
  }
  const double integral = Integrate(grid, detail::OverlapIntegrand(metric, p, q));
  return detail::OverlapDistance(metric, integral, p == q);
}

namespace {

// The overlap metric's integrand on two cells of masses a and b: each integrand is homogeneous
// of degree one, so a cell counts as a point mass does.
double CellTerm(Metric metric, double a, double b) {
  Eigen::Vector2d p(a, 0.0), q(b, 0.0);
  return detail::OverlapIntegrand(metric, p, q)(0);
}

// With overflow cells: the overlap integrals add the cells' terms; the CDFs start at the
// difference of the mass below the grid (the cells' mass sits at the grid's ends, so Wasserstein-1
// sees that it is beyond them, not how far).
double DistanceWithCells(const DensityEstimate& p, const DensityEstimate& q, Metric metric) {
  const Grid& grid = p.grid;
  if (metric == Metric::kWasserstein) {
    return Integrate(grid, CdfDifference(grid, p.density, q.density, p.below - q.below).cwiseAbs());
  }
  if (metric == Metric::kKolmogorovSmirnov) {
    const Eigen::VectorXd d = CdfDifference(grid, p.density, q.density, p.below - q.below);
    return std::min(1.0, std::max(d.cwiseAbs().maxCoeff(), std::abs(p.above - q.above)));
  }
  const double integral = Integrate(grid, detail::OverlapIntegrand(metric, p.density, q.density)) +
                          CellTerm(metric, p.below, q.below) + CellTerm(metric, p.above, q.above);
  const bool identical = p.density == q.density && p.below == q.below && p.above == q.above;
  return detail::OverlapDistance(metric, integral, identical);
}

}  // namespace

double Distance(const DensityEstimate& p, const DensityEstimate& q, Metric metric) {
  detail::CheckSameGrid(p, q);
  if (p.below == 0.0 && p.above == 0.0 && q.below == 0.0 && q.above == 0.0) {
    return Distance(p.grid, p.density, q.density, metric);
  }
  return DistanceWithCells(p, q, metric);
}

}  // namespace repmon::monitor
