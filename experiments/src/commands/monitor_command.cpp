#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/execution_rows.hpp"
#include "repmon/experiments/weights_command.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/shared_grid.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

namespace {

/// The output: one row per execution after the skipped ones, then the --keep columns (each
/// execution's first value, `kept[j]`); with --on-degenerate skip, a note column says why a row
/// has no figures.
std::string MonitorTable(const std::vector<std::string>& labels, const monitor::PipelineResult& r,
                         const std::vector<std::string>& keep_names,
                         const std::vector<std::vector<std::string>>& kept, bool with_notes) {
  std::vector<std::string> figures(labels.size(), ",,,");  // left out: no figures
  std::vector<std::string> notes(labels.size());
  for (const auto& [position, why] : r.left_out) notes[position] = CsvCell("left out: " + why);
  for (std::size_t m = 0; m < r.monitored.size(); ++m) {
    const auto k = static_cast<Eigen::Index>(m);
    std::string& cells = figures[r.monitored[m]];
    cells = FormatNumber(r.distance_to_reference(k)) + ',';
    if (m == 0) {
      cells += ",0,0";  // the first execution has no increment; its CUSUM is g_0 = 0
    } else {
      cells += FormatNumber(r.increments(k - 1)) + ',' + FormatNumber(r.cusum.statistic(k - 1)) +
               ',' + (r.cusum.alarm(k - 1) ? "1" : "0");
    }
  }
  std::string out = "execution,distance_to_reference,increment,cusum,alarm";
  for (const std::string& name : keep_names) out += ',' + CsvCell(name);
  out += with_notes ? ",note\n" : "\n";
  for (std::size_t j = 0; j < labels.size(); ++j) {
    out += CsvCell(labels[j]) + ',' + figures[j];
    for (const std::string& cell : kept[j]) out += ',' + CsvCell(cell);
    if (with_notes) out += ',' + notes[j];
    out += '\n';
  }
  return out;
}

/// The --keep columns' first value in each execution after the skipped ones.
std::vector<std::vector<std::string>> KeptCells(const CsvTable& table,
                                                const std::vector<std::string>& keep,
                                                const std::vector<std::size_t>& first_rows,
                                                long skip) {
  std::vector<std::vector<std::string>> kept;
  for (std::size_t j = static_cast<std::size_t>(skip); j < first_rows.size(); ++j) {
    std::vector<std::string> cells;
    for (const std::string& name : keep) {
      cells.emplace_back(table.Cell(first_rows[j], table.ColumnIndex(name)));
    }
    kept.push_back(std::move(cells));
  }
  return kept;
}

/// A log's monitored values (weighted when asked) by execution, missing values left out when
/// --missing skip allows it.
struct MonitoredLog {
  Eigen::VectorXd data;                 ///< the kept values, execution after execution
  ExecutionRows executions;             ///< first_row and row_count index `data`
  std::vector<std::size_t> first_rows;  ///< each execution's first row in the table
  long missing_values = 0;              ///< rows (long layout) or cells (wide) left out as missing
};

MonitoredLog ReadMonitoredLog(const CsvTable& table, const MonitorCommandArgs& args,
                              const std::optional<monitor::SechTanhWeighting>& weighting) {
  MonitoredLog log;
  Eigen::VectorXd data = table.NumericColumn(table.ColumnIndex(args.value_column), args.missing);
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
  for (const Eigen::Index first : log.executions.first_row) {
    log.first_rows.push_back(kept[static_cast<std::size_t>(first)]);
  }
  return log;
}

/// A wide log: each row one execution, labelled by the id column (--group-column), its samples
/// in every other column but the --keep ones. A missing cell (a shorter execution's padding) is
/// an error or left out, as --missing says; an id seen twice is refused.
MonitoredLog ReadWideLog(const CsvTable& table, const MonitorCommandArgs& args) {
  const std::size_t id_column = table.ColumnIndex(args.group_column);
  std::vector<Eigen::VectorXd> sample_columns;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const bool kept =
        std::find(args.keep.begin(), args.keep.end(), table.header[c]) != args.keep.end();
    if (c != id_column && !kept) sample_columns.push_back(table.NumericColumn(c, args.missing));
  }
  if (sample_columns.empty()) {
    throw InputError("a wide log needs sample columns besides the id and --keep ones",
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
  }
  log.data = Eigen::Map<const Eigen::VectorXd>(data.data(), static_cast<Eigen::Index>(data.size()));
  return log;
}

/// The long layout's value, group and speed columns and the --keep ones (which must not clash
/// with the output's own); empty (every column) for the wide layout.
std::vector<std::string> ColumnsToRead(const MonitorCommandArgs& args) {
  std::vector<std::string> columns = {args.value_column, args.group_column};
  if (!args.speed_column.empty()) columns.push_back(args.speed_column);
  for (const std::string& name : args.keep) {
    if (name == "execution" || name == "distance_to_reference" || name == "increment" ||
        name == "cusum" || name == "alarm" || name == "note") {
      throw InputError("'" + name + "' is one of the output's own columns",
                       ErrorPlace::Parameter("--keep"));
    }
    columns.push_back(name);
  }
  if (args.layout == LogLayout::kWide) return {};
  return columns;
}

/// The flags that go with one layout only.
void CheckLayoutFlags(const MonitorCommandArgs& args) {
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

monitor::PipelineOptions PipelineOptionsOf(const MonitorCommandArgs& args) {
  monitor::CusumOptions cusum_options;
  cusum_options.threshold = args.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("--threshold"));
  monitor::PipelineOptions options;
  options.density.bandwidth = args.bandwidth;
  options.grid.grid_size = args.grid_size;
  options.metric = args.metric;
  options.skip = args.skip;
  options.nominal = args.nominal;
  options.reference = args.reference;
  options.on_degenerate = args.on_degenerate;
  options.kappa = args.kappa;
  options.threshold = args.threshold;
  options.arl = args.arl;
  options.arl_method = args.arl_method;
  return options;
}

/// The run's parameters, for --summary (or, shorter, the note on stderr).
nlohmann::ordered_json MonitorSummary(const MonitorCommandArgs& args, const CsvTable& table,
                                      const MonitoredLog& log,
                                      const std::vector<std::string>& labels,
                                      const monitor::PipelineResult& r) {
  nlohmann::ordered_json s;
  s["command"] = "monitor";
  s["input"] = args.input;
  s["delimiter"] = ToString(table.delimiter);
  s["layout"] = ToString(args.layout);
  s["rows"] = table.RowCount();
  s["missing"] = ToString(args.missing);
  s[args.layout == LogLayout::kWide ? "cells_with_missing_values" : "rows_with_missing_values"] =
      log.missing_values;
  s["executions"] = log.executions.labels.size();
  s["skipped"] = args.skip;
  s["monitored"] = r.monitored.size();  // after the skipped, without the left-out ones
  s["reference"] = monitor::ToString(args.reference);
  s["nominal"] = args.nominal;
  s["metric"] = monitor::ToString(args.metric);
  s["bandwidth_rule"] = args.bandwidth.ToString();
  s["grid"] = {{"size", r.grid.size}, {"lower", r.grid.lower}, {"upper", r.grid.upper}};
  s["narrowest_bandwidth_in_steps"] = r.narrowest_bandwidth_in_steps;
  if (!args.weighting_file.empty()) {
    s["weighting"] = {{"file", args.weighting_file}};
  } else if (args.weighting) {
    s["weighting"] = {{"alpha", args.weighting->alpha}, {"beta", args.weighting->beta}};
  } else {
    s["weighting"] = nullptr;
  }
  s["drift"] = {{"value", r.drift.Value()},
                {"mean", r.drift.mean},
                {"standard_deviation", r.drift.standard_deviation},
                {"kappa", r.drift.kappa}};
  AddThreshold(s, r.threshold, args.arl, args.arl_method);
  s["alarms"] = r.cusum.alarm_count;
  // The CUSUM runs over the increments: increment k ends at monitored execution k + 1.
  s["first_alarm"] =
      r.cusum.first_alarm
          ? nlohmann::ordered_json(
                labels[r.monitored[static_cast<std::size_t>(*r.cusum.first_alarm + 1)]])
          : nlohmann::ordered_json(nullptr);
  s["on_degenerate"] = monitor::ToString(args.on_degenerate);
  nlohmann::ordered_json left_out = nlohmann::ordered_json::array();
  for (const auto& [position, why] : r.left_out) {
    left_out.push_back({{"execution", labels[position]}, {"why", why}});
  }
  s["left_out"] = left_out;
  return s;
}

}  // namespace

LogLayout ParseLogLayout(const std::string& text) {
  if (text == "long") return LogLayout::kLong;
  if (text == "wide") return LogLayout::kWide;
  throw InputError("expected long or wide, found '" + text + "'");
}

std::string ToString(LogLayout layout) {
  return layout == LogLayout::kWide ? "wide" : "long";
}

int RunMonitorCommand(const MonitorCommandArgs& args) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  CheckLayoutFlags(args);
  if ((args.weighting || !args.weighting_file.empty()) && args.speed_column.empty()) {
    throw InputError("needs --speed-column",
                     ErrorPlace::Parameter(args.weighting ? "--weighting" : "--weighting-file"));
  }
  const std::optional<monitor::SechTanhWeighting> weighting =
      args.weighting_file.empty() ? args.weighting
                                  : std::optional(ReadFittedWeighting(args.weighting_file));
  if (args.nominal < monitor::kMinNominalExecutions) {
    throw InputError("expected at least " + std::to_string(monitor::kMinNominalExecutions) +
                         " executions (their increments set the drift)",
                     ErrorPlace::Parameter("--nominal"));
  }
  const CsvTable table = ReadInputCsv(args.input, ColumnsToRead(args), args.delimiter);
  const MonitoredLog log = args.layout == LogLayout::kWide
                               ? ReadWideLog(table, args)
                               : ReadMonitoredLog(table, args, weighting);
  const ExecutionRows& executions = log.executions;
  const Eigen::VectorXd& data = log.data;
  const std::vector<std::string>& labels = executions.labels;
  if (labels.size() < static_cast<std::size_t>(args.skip + args.nominal)) {
    throw InputError("column '" + args.group_column + "' has " + std::to_string(labels.size()) +
                         " executions, fewer than --skip " + std::to_string(args.skip) +
                         " plus --nominal " + std::to_string(args.nominal),
                     ErrorPlace::File(args.input));
  }
  monitor::PipelineResult result;
  try {
    result = monitor::MonitorExecutions(executions.Split(data), PipelineOptionsOf(args), labels);
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));
  }
  WarnIfGridTooCoarse(result.narrowest_bandwidth_in_steps, result.grid);
  const std::vector<std::string> monitored(labels.begin() + args.skip, labels.end());
  WriteTextAtomically(args.output,
                      MonitorTable(monitored, result, args.keep,
                                   KeptCells(table, args.keep, log.first_rows, args.skip),
                                   args.on_degenerate == monitor::DegeneratePolicy::kSkip));
  const monitor::Drift& drift = result.drift;
  ReportRun(args.summary, MonitorSummary(args, table, log, monitored, result),
            "monitor: drift " + FormatNumber(drift.Value()) + " = " + FormatNumber(drift.mean) +
                " + " + FormatNumber(drift.kappa) + " x sd " +
                FormatNumber(drift.standard_deviation) +
                ThresholdNote(result.threshold, args.arl, args.arl_method));
  return 0;
}

}  // namespace repmon::experiments
