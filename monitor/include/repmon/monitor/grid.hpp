#pragma once
// A uniform evaluation grid shared by every density estimate that will be compared.

#include <Eigen/Core>
#include <string>

namespace repmon::monitor {

/// Grid points of a density estimate unless asked otherwise.
inline constexpr Eigen::Index kDefaultGridSize = 1024;
/// The fewest points a grid may have (quadrature needs three).
inline constexpr Eigen::Index kMinGridSize = 3;
/// The most points a grid may have (2^20: 8 MiB per estimate; its FFT twice that).
inline constexpr Eigen::Index kMaxGridSize = Eigen::Index{1} << 20;

/// `size` equally spaced points from `lower` to `upper`, both included.
struct Grid {
  double lower = 0.0;
  double upper = 1.0;
  Eigen::Index size = kDefaultGridSize;

  double Step() const { return (upper - lower) / static_cast<double>(size - 1); }
  double Point(Eigen::Index i) const { return lower + static_cast<double>(i) * Step(); }
  Eigen::VectorXd Points() const;
  /// Finite bounds with lower < upper and kMinGridSize to kMaxGridSize points.
  bool IsValid(std::string* why) const;
  /// The same points: equal ends and size.
  bool operator==(const Grid&) const = default;
};

/// Smallest grid that covers [data_min, data_max] widened by `padding` on each side.
/// Used to build one grid from every sample that will be compared, so that all estimates share it.
Grid CoveringGrid(double data_min, double data_max, double padding, Eigen::Index size);

/// Trapezoidal integral of `values` sampled on `grid`.
double Integrate(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& values);

/// The trapezoid rule's weight of each point: Integrate(grid, v) is their dot product with v
/// (up to round-off).
Eigen::VectorXd TrapezoidWeights(const Grid& grid);

}  // namespace repmon::monitor
