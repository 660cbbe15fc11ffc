#include "repmon/monitor/grid.hpp"

#include "repmon/error.hpp"

#include <cmath>
#include <stdexcept>

namespace repmon::monitor {

Eigen::VectorXd Grid::Points() const {
  return Eigen::VectorXd::LinSpaced(size, lower, upper);
}

bool Grid::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!std::isfinite(lower) || !std::isfinite(upper)) return fail("grid bounds must be finite");
  if (!(lower < upper)) return fail("grid lower bound must be below its upper bound");
  if (size < kMinGridSize) return fail("grid needs at least 3 points, got " + std::to_string(size));
  if (size > kMaxGridSize) {
    return fail("grid has " + std::to_string(size) + " points, more than the " +
                std::to_string(kMaxGridSize) + " allowed");
  }
  return true;
}

Grid CoveringGrid(double data_min, double data_max, double padding, Eigen::Index size) {
  if (!std::isfinite(data_min) || !std::isfinite(data_max) || data_min > data_max) {
    throw InputError("CoveringGrid: data range must be finite and ordered");
  }
  if (!(padding >= 0.0)) throw InputError("CoveringGrid: padding must be >= 0");
  double lower = data_min - padding;
  double upper = data_max + padding;
  if (!(lower < upper)) {  // constant data and no padding: open a unit window around it
    lower -= 0.5;
    upper += 0.5;
  }
  Grid grid{lower, upper, size};
  std::string why;
  if (!grid.IsValid(&why)) throw InputError("CoveringGrid: " + why);
  return grid;
}

double Integrate(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (values.size() != grid.size) {
    throw InputError("Integrate: expected " + std::to_string(grid.size) + " values, got " +
                     std::to_string(values.size()));
  }
  const double interior = values.sum() - 0.5 * (values(0) + values(values.size() - 1));
  return interior * grid.Step();
}

Eigen::VectorXd TrapezoidWeights(const Grid& grid) {
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(grid.size, grid.Step());
  // (head/tail rather than weights(0): GCC 12 sees a null dereference in the fresh vector.)
  weights.head(1) *= 0.5;
  weights.tail(1) *= 0.5;
  return weights;
}

}  // namespace repmon::monitor
