#pragma once
// Special functions the monitor's statistics share. Private to monitor/src.

namespace repmon::monitor {

/// The regularised lower incomplete gamma function P(a, x) (a > 0; 0 for x <= 0).
double RegularisedGammaP(double a, double x);

}  // namespace repmon::monitor
