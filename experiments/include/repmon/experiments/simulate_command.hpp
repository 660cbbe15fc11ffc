#pragma once
// `repmon simulate CONFIG.json --out DIR`: executions only, as CSV (long format) and JSON.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/experiments/sim_config.hpp"
#include "repmon/sim/execution.hpp"

namespace repmon::experiments {

struct SimulateCommandArgs {
  std::string config;
  std::string out;
  int threads = 0;  ///< 0: all cores
};

/// Returns 0, or 1 when some execution failed (the others are written). Bad input: InputError.
int RunSimulateCommand(const SimulateCommandArgs& args);

/// InputError naming `source` when the executions would record more rows than the documented
/// limit (docs/limits.md), before anything runs.
void CheckPlannedRows(const SimulateConfig& config, const std::string& source);

/// Every execution of `config` on `threads` threads (the same numbers for any count), after
/// CheckPlannedRows. Polls InterruptFlag() between executions (Interrupted); `on_done(finished)`
/// as ParallelFor calls it.
std::vector<sim::Execution> SimulateExecutions(const SimulateConfig& config, int threads,
                                               const std::string& source,
                                               const std::function<void(long)>& on_done = {});

/// An execution's metadata as executions.json lists it.
nlohmann::ordered_json ExecutionJson(long index, const sim::Execution& e);

}  // namespace repmon::experiments
