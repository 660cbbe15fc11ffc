#pragma once
// `repmon simulate CONFIG.json --out DIR`: executions only, as CSV (long format) or NumPy files,
// and JSON.

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/simulate_output.hpp"
#include "repmon/sim/execution.hpp"

namespace repmon::experiments {

/// The most rows (all executions' recorded samples) `repmon simulate` plans unless told
/// otherwise. With `--format npy` every execution's recorded series stay in memory until the
/// end, about 130 bytes a row; the CSV releases each execution's once its rows are formatted
/// (docs/limits.md).
inline constexpr double kDefaultMaxSimulateRows = 2e7;
/// The most `--max-rows` may raise it to (for npy, about 130 GB of rows in memory).
inline constexpr double kMaxSimulateRows = 1e9;

struct SimulateCommandArgs {
  std::string config;
  std::string out;
  int threads = 0;  ///< 0: all cores
  double max_rows = kDefaultMaxSimulateRows;
  std::vector<SimulateColumn> columns = AllSimulateColumns();
  SimulateFormat format = SimulateFormat::kCsv;
  bool quiet = false;  ///< no progress lines on stderr
};

/// Returns 0, or 1 when some execution failed (the others are written). Bad input: InputError.
int RunSimulateCommand(const SimulateCommandArgs& args);

/// InputError naming `source` when the executions would record more than `max_rows` rows
/// (docs/limits.md), before anything runs.
void CheckPlannedRows(const SimulateConfig& config, const std::string& source, double max_rows);

/// Work to do with execution j once it is simulated: follow-ups appended here run on any thread
/// while other executions are still simulated (ParallelForWithFollowUps). `e` stays in place;
/// they may change it (ExecutionsCsv releases its recorded series once they are written).
using ExecutionFollowUps =
    std::function<void(long j, sim::Execution& e, std::vector<FollowUp>& follow_ups)>;

/// Every execution of `config` on `threads` threads (the same numbers for any count); call
/// CheckPlannedRows first. Executions of one task run sim::BatchWidth at a time
/// (sim::SimulateBatch). Polls InterruptFlag() between batches and within executions (Interrupted);
/// `on_done(finished)` after each batch, with the executions finished so far; `follow_ups` for
/// each execution as it is done, run before further batches once `max_waiting` of them wait;
/// `samples_done`, when given, counts the controller samples advanced (sim::RunControl).
std::vector<sim::Execution> SimulateExecutions(
    const SimulateConfig& config, int threads, const std::function<void(long)>& on_done = {},
    const ExecutionFollowUps& follow_ups = {},
    std::size_t max_waiting = std::numeric_limits<std::size_t>::max(),
    std::atomic<std::int64_t>* samples_done = nullptr);

/// The controller samples all of `config`'s executions take (for a progress line's total).
double PlannedControllerSamples(const SimulateConfig& config);

/// An execution's metadata as executions.json lists it.
nlohmann::ordered_json ExecutionJson(long index, const sim::Execution& e);

}  // namespace repmon::experiments
