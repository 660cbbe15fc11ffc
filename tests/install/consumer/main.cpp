// Uses the installed monitor library: the Hellinger distance of a sample set to itself is 0 and
// to a shifted copy is positive.
#include <repmon/monitor/distance.hpp>
#include <repmon/monitor/shared_grid.hpp>

#include <iostream>

int main() {
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(200, -1.0, 1.0);
  Eigen::VectorXd b = a.array() + 0.5;
  auto estimates = repmon::monitor::EstimateOnSharedGrid({a, a, b});
  const double same = repmon::monitor::Hellinger(estimates[0], estimates[1]);
  const double shifted = repmon::monitor::Hellinger(estimates[0], estimates[2]);
  std::cout << "H(a,a)=" << same << " H(a,b)=" << shifted << "\n";
  return same == 0.0 && shifted > 0.1 ? 0 : 1;
}
