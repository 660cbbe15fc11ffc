#pragma once
// `repmon monitor` through a log a block of rows at a time (monitor_blocks.cpp).

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/row_filter.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

/// Whether the log goes through in blocks: a long log of one value column, on commissioning
/// grids, each stream designed on its own (with a task column, after a first pass that finds
/// where each stream's tasks are commissioned). Two value columns, a wide log, a look-ahead grid
/// and a pooled design read the log whole.
bool MonitorsInBlocks(const MonitorCommandArgs& args);

/// The monitor command on a log read in blocks of args.block_rows rows: the same output as
/// the log read whole, in memory that follows the block and the streams' commissioning.
int RunMonitorInBlocks(const MonitorCommandArgs& args,
                       const std::optional<monitor::SechTanhWeighting>& weighting,
                       const nlohmann::ordered_json& settings,
                       const std::vector<RowFilter>& filters);

}  // namespace repmon::experiments
