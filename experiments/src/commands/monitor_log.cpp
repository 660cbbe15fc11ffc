#include "monitor_log.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "repmon/error.hpp"
#include "repmon/experiments/row_filter.hpp"

namespace repmon::experiments {

namespace {

// Each execution's task: the task column's cell on its first row, the same on all its rows.
std::vector<std::string> TasksOfLongLog(const CsvTable& table, const std::string& task_column,
                                        const std::vector<std::size_t>& kept,
                                        const ExecutionRows& executions,
                                        const ContinuedExecution* continued) {
  if (task_column.empty()) return {};
  const std::size_t column = table.ColumnIndex(task_column);
  std::vector<std::string> tasks;
  for (std::size_t j = 0; j < executions.labels.size(); ++j) {
    const auto first = static_cast<std::size_t>(executions.first_row[j]);
    const bool goes_on = j == 0 && continued && continued->label == executions.labels[j];
    const std::string_view task = goes_on ? continued->task : table.Cell(kept[first], column);
    for (std::size_t k = first; k < first + static_cast<std::size_t>(executions.row_count[j]);
         ++k) {
      if (table.Cell(kept[k], column) != task) {
        throw InputError("execution '" + executions.labels[j] + "' changes task from '" +
                             std::string(task) + "' to '" +
                             std::string(table.Cell(kept[k], column)) +
                             "'; each execution runs one task",
                         table.PlaceOf(kept[k]));
      }
    }
    tasks.emplace_back(task);
  }
  return tasks;
}

// A long log: one row per sample, the execution in the group column. With two value columns a
// row missing either value is missing.
MonitoredLog ReadLongLog(const CsvTable& table, const MonitorCommandArgs& args,
                         const std::optional<monitor::SechTanhWeighting>& weighting,
                         const ContinuedExecution* continued) {
  MonitoredLog log;
  const auto two = TwoColumns(args.value_column, "--value-column");
  Eigen::VectorXd data =
      table.NumericColumn(table.ColumnIndex(two ? two->first : args.value_column), args.missing);
  Eigen::VectorXd second;
  if (two) {
    second = table.NumericColumn(table.ColumnIndex(two->second), args.missing);
    data = (second.array().isNaN()).select(second, data);
  }
  if (!args.speed_column.empty()) {
    const Eigen::VectorXd speed =
        table.NumericColumn(table.ColumnIndex(args.speed_column), args.missing);
    for (Eigen::Index r = 0; r < data.size(); ++r) {
      if (std::isnan(speed(r))) data(r) = speed(r);  // a missing speed leaves its row out too
    }
    if (weighting) data = monitor::ApplyWeighting(data, (*weighting)(speed));
  }
  std::vector<std::size_t> kept;
  kept.reserve(table.RowCount());
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    if (!std::isnan(data(static_cast<Eigen::Index>(r)))) kept.push_back(r);
  }
  log.missing_values = static_cast<long>(table.RowCount() - kept.size());
  const std::size_t group_column = table.ColumnIndex(args.group_column);
  log.executions = GroupRows(
      kept.size(), [&](std::size_t k) { return table.Cell(kept[k], group_column); },
      [&](std::size_t k) { return table.PlaceOf(kept[k]); });
  log.data = data(kept);
  if (two) log.second = second(kept);
  for (const Eigen::Index first : log.executions.first_row) {
    log.first_rows.push_back(kept[static_cast<std::size_t>(first)]);
  }
  log.tasks = TasksOfLongLog(table, args.task_column, kept, log.executions, continued);
  return log;
}

/// A wide log: each row one execution, labelled by the id column (--group-column), its samples
/// in every other column but the task, --keep and --where ones. A missing cell (a shorter
/// execution's padding) is an error or left out, as --missing says; an id seen twice is refused.
MonitoredLog ReadWideLog(const CsvTable& table, const MonitorCommandArgs& args) {
  const std::size_t id_column = table.ColumnIndex(args.group_column);
  // No task column: an index past the last column, which no column matches.
  const std::size_t task_column =
      args.task_column.empty() ? table.header.size() : table.ColumnIndex(args.task_column);
  std::vector<Eigen::VectorXd> sample_columns;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const bool kept =
        std::find(args.keep.begin(), args.keep.end(), table.header[c]) != args.keep.end() ||
        table.header[c] == args.stream_column ||
        std::any_of(args.where.begin(), args.where.end(), [&](const std::string& where) {
          return ParseRowFilter(where).column == table.header[c];
        });
    if (c != id_column && c != task_column && !kept) {
      sample_columns.push_back(table.NumericColumn(c, args.missing));
    }
  }
  if (sample_columns.empty()) {
    throw InputError("a wide log needs sample columns besides the id, task and --keep ones",
                     ErrorPlace::File(table.source));
  }
  MonitoredLog log;
  std::vector<double> data;
  std::map<std::string_view, std::size_t> line_of_id;
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    const std::string_view id = table.Cell(r, id_column);
    if (const auto [at, is_new] = line_of_id.emplace(id, table.LineOf(r)); !is_new) {
      throw InputError("execution '" + std::string(id) + "' has a row already (line " +
                           std::to_string(at->second) + "); a wide log has one row per execution",
                       table.PlaceOf(r));
    }
    log.executions.labels.emplace_back(id);
    log.executions.first_row.push_back(static_cast<Eigen::Index>(data.size()));
    for (const Eigen::VectorXd& column : sample_columns) {
      const double value = column(static_cast<Eigen::Index>(r));
      if (std::isnan(value)) {
        ++log.missing_values;
      } else {
        data.push_back(value);
      }
    }
    log.executions.row_count.push_back(static_cast<Eigen::Index>(data.size()) -
                                       log.executions.first_row.back());
    log.first_rows.push_back(r);
    if (task_column < table.header.size()) log.tasks.emplace_back(table.Cell(r, task_column));
  }
  log.data = Eigen::Map<const Eigen::VectorXd>(data.data(), static_cast<Eigen::Index>(data.size()));
  return log;
}

}  // namespace

std::vector<std::string> ColumnsToRead(const MonitorCommandArgs& args) {
  std::vector<std::string> columns = {args.value_column};
  if (const auto two = TwoColumns(args.value_column, "--value-column")) {
    columns = {two->first, two->second};
  }
  columns.push_back(args.group_column);
  if (!args.speed_column.empty()) columns.push_back(args.speed_column);
  if (!args.task_column.empty()) columns.push_back(args.task_column);
  for (const std::string& name : args.keep) {
    if (name == "execution" || name == "distance_to_reference" || name == "increment" ||
        name == "cusum" || name == "alarm" || name == "note") {
      throw InputError("'" + name + "' is one of the output's own columns",
                       ErrorPlace::Parameter("--keep"));
    }
    columns.push_back(name);
  }
  for (const std::string& where : args.where) columns.push_back(ParseRowFilter(where).column);
  if (!args.stream_column.empty()) columns.push_back(args.stream_column);
  if (args.layout == LogLayout::kWide) return {};
  return columns;
}

void CheckLayoutFlags(const MonitorCommandArgs& args) {
  const auto two = TwoColumns(args.value_column, "--value-column");
  const bool is_value = two ? args.task_column == two->first || args.task_column == two->second
                            : args.task_column == args.value_column;
  if (!args.task_column.empty() && (args.task_column == args.group_column || is_value ||
                                    args.task_column == args.speed_column)) {
    throw InputError("'" + args.task_column + "' is already the value, group or speed column",
                     ErrorPlace::Parameter("--task-column"));
  }
  if (args.layout == LogLayout::kLong) {
    if (args.value_column.empty()) {
      throw InputError("the long layout needs --value-column",
                       ErrorPlace::Parameter("--value-column"));
    }
    return;
  }
  if (!args.value_column.empty()) {
    throw InputError(
        "a wide log's samples are every column but the id and --keep ones; leave "
        "out --value-column",
        ErrorPlace::Parameter("--value-column"));
  }
  if (!args.speed_column.empty()) {
    throw InputError("a wide log has no speed per sample, so no weighting",
                     ErrorPlace::Parameter("--speed-column"));
  }
}

MonitoredLog ReadMonitoredLog(const CsvTable& table, const MonitorCommandArgs& args,
                              const std::optional<monitor::SechTanhWeighting>& weighting,
                              const ContinuedExecution* continued) {
  return args.layout == LogLayout::kWide ? ReadWideLog(table, args)
                                         : ReadLongLog(table, args, weighting, continued);
}

}  // namespace repmon::experiments
