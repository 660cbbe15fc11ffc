#include "repmon/sim/temperature_profile.hpp"

#include <cmath>
#include <numbers>

namespace repmon::sim {

double TemperatureProfile::AtTime(double seconds) const {
  const double warmup = warmup_rise * -std::expm1(-seconds / warmup_time_constant);
  const double phase = 2.0 * std::numbers::pi * (start_time + seconds - peak_time) / daily_period;
  return ambient + warmup + daily_amplitude * std::cos(phase);
}

bool TemperatureProfile::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(std::isfinite(ambient) && std::isfinite(warmup_rise) && std::isfinite(daily_amplitude) &&
        std::isfinite(peak_time) && std::isfinite(start_time))) {
    return fail("the temperature profile needs finite temperatures and times");
  }
  if (!(warmup_time_constant > 0.0 && std::isfinite(warmup_time_constant))) {
    return fail("expected a positive warm-up time constant");
  }
  if (!(daily_period > 0.0 && std::isfinite(daily_period))) {
    return fail("expected a positive daily period");
  }
  if (!(cycle_time > 0.0 && std::isfinite(cycle_time))) {
    return fail("expected a positive cycle time");
  }
  return true;
}

}  // namespace repmon::sim
