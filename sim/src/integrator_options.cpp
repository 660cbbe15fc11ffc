#include "repmon/sim/integrator_options.hpp"

#include <cmath>

namespace repmon::sim {

bool IntegratorOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(relative_tolerance >= 0 && std::isfinite(relative_tolerance))) {
    return fail("integrator relative_tolerance must be >= 0 and finite");
  }
  if (!(angle_tolerance > 0 && speed_tolerance > 0 && std::isfinite(angle_tolerance) &&
        std::isfinite(speed_tolerance))) {
    return fail("integrator angle_tolerance and speed_tolerance must be > 0 and finite");
  }
  if (steps_per_sample < 1 || steps_per_sample > kMaxStepsPerSample) {
    return fail("integrator steps_per_sample must be 1-" + std::to_string(kMaxStepsPerSample));
  }
  if (max_steps <= 0) return fail("integrator max_steps must be > 0");
  if (max_order < 1 || max_order > (method == IntegrationMethod::kBdf ? 5 : 12)) {
    return fail("integrator max_order must be 1-12 for Adams, 1-5 for BDF");
  }
  return true;
}

}  // namespace repmon::sim
