#pragma once
// Reading the log `repmon monitor` takes, long or wide, into one vector of samples per execution
// with the execution's label, task and first table row.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/execution_rows.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

/// A log's monitored values (weighted when asked) by execution, missing values left out when
/// --missing skip allows it.
struct MonitoredLog {
  Eigen::VectorXd data;                 ///< the kept values, execution after execution
  Eigen::VectorXd second;               ///< two value columns: the second one's, like data
  ExecutionRows executions;             ///< first_row and row_count index `data`
  std::vector<std::size_t> first_rows;  ///< each execution's first row in the table
  std::vector<std::string> tasks;       ///< each execution's task (--task-column), or empty
  long missing_values = 0;              ///< rows (long layout) or cells (wide) left out as missing
};

/// The columns to read: for the long layout the value, group, speed, task and --keep ones,
/// for the wide layout every column (empty). Refuses a --keep column named like an output one.
std::vector<std::string> ColumnsToRead(const MonitorCommandArgs& args);

/// Refuses flags that do not go with the layout, or a task column that is another role's.
void CheckLayoutFlags(const MonitorCommandArgs& args);

/// An execution a block of a long log may go on with: its label and its task.
struct ContinuedExecution {
  std::string label, task;
};

/// The log in `table`, as args.layout says. A long log read in blocks gives the execution the
/// previous block ended in as `continued`: when its first execution goes on with it, each of
/// its rows must have that task (the row that differs is named, as in a log read whole).
MonitoredLog ReadMonitoredLog(const CsvTable& table, const MonitorCommandArgs& args,
                              const std::optional<monitor::SechTanhWeighting>& weighting,
                              const ContinuedExecution* continued = nullptr);

}  // namespace repmon::experiments
