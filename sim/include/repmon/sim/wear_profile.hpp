#pragma once
// The wear profile over executions of the paper's Eq. 9.

#include <string>

namespace repmon::sim {

/// w_j = w0 + (wf - w0)/2 * xi(j), xi(j) = 1 + (j - jm) (1 + |j - jm|^b)^(-1/b).
/// The paper prints the exponent ambiguously; for b = 1 both readings agree. xi runs from 0
/// (j << jm) through 1 (j = jm) to 2 (j >> jm).
struct WearProfile {
  double initial = 0.0;     ///< w0
  double final = 50.0;      ///< wf
  double midpoint = 75.0;   ///< jm
  double sharpness = 1.0;   ///< b

  double operator()(double execution_index) const;
  bool IsValid(std::string* why) const;
};

}  // namespace repmon::sim
