#include "repmon/sim/wear_profile.hpp"

#include <cmath>

namespace repmon::sim {

double WearProfile::operator()(double j) const {
  const double d = j - midpoint;
  const double xi = 1.0 + d * std::pow(1.0 + std::pow(std::abs(d), sharpness), -1.0 / sharpness);
  return initial + (final - initial) / 2.0 * xi;
}

bool WearProfile::IsValid(std::string* why) const {
  if (!(std::isfinite(initial) && std::isfinite(final) && std::isfinite(midpoint) &&
        sharpness > 0.0 && std::isfinite(sharpness))) {
    if (why != nullptr) *why = "the wear profile needs finite w0, wf, jm and b > 0";
    return false;
  }
  return true;
}

}  // namespace repmon::sim
