#pragma once
// A joint's temperature over a long run of executions: a warm-up from ambient towards a running
// temperature (first order, as a gearbox heats from its own losses) plus a daily sinusoid (the
// hall's air). The friction model reads one temperature per execution, so the profile is sampled
// at each execution's start.

#include <string>

namespace repmon::sim {

struct TemperatureProfile {
  double ambient = 25.0;                 ///< at the start, before the warm-up [deg C]
  double warmup_rise = 15.0;             ///< the warm-up's rise once settled [deg C]
  double warmup_time_constant = 3600.0;  ///< [s]
  double daily_amplitude = 3.0;          ///< half the daily swing [deg C]
  double daily_period = 86400.0;         ///< [s]
  double peak_time = 15.0 * 3600.0;      ///< time of day of the daily maximum [s]
  double start_time = 8.0 * 3600.0;      ///< time of day of the first execution [s]
  double cycle_time = 120.0;             ///< between two executions' starts [s]

  /// At `seconds` after the first execution's start:
  /// ambient + rise (1 - exp(-t / tau)) + amplitude cos(2 pi (start + t - peak) / period).
  double AtTime(double seconds) const;
  /// At the start of execution `index` (t = index * cycle_time).
  double operator()(double index) const { return AtTime(index * cycle_time); }
  bool IsValid(std::string* why) const;
};

}  // namespace repmon::sim
