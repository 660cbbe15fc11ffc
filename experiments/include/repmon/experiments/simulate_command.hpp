#pragma once
// `repmon simulate CONFIG.json --out DIR`: executions only, as CSV (long format) and JSON.

#include <string>

namespace repmon::experiments {

struct SimulateCommandArgs {
  std::string config;
  std::string out;
  int threads = 0;  ///< 0: all cores
};

/// Returns 0, or 1 when some execution failed (the others are written). Bad input: InputError.
int RunSimulateCommand(const SimulateCommandArgs& args);

}  // namespace repmon::experiments
