#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "monitor_blocks.hpp"
#include "monitor_detail.hpp"
#include "monitor_log.hpp"
#include "monitor_state.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/row_filter.hpp"
#include "repmon/experiments/weights_command.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/pooled_design.hpp"
#include "repmon/monitor/shared_grid.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

namespace monitor_detail {

/// The output's header line, with its line break.
std::string MonitorHeader(const std::vector<std::string>& keep_names, bool with_notes,
                          const std::optional<LeadColumn>& lead) {
  std::string out = lead ? CsvCell(lead->name) + ',' : std::string();
  out += "execution,distance_to_reference,increment,cusum,alarm";
  for (const std::string& name : keep_names) out += ',' + CsvCell(name);
  out += with_notes ? ",note\n" : "\n";
  return out;
}

/// The output: one row per execution after the skipped ones, then the --keep columns (each
/// execution's first value, `kept[j]`); with --on-degenerate skip, a note column says why a row
/// has no figures. An execution that ends no increment (each task's first) carries the CUSUM as
/// it stands (0 before any increment, or where a --state left it).
std::string MonitorTable(const std::vector<std::string>& labels, const monitor::PipelineResult& r,
                         const std::vector<std::string>& keep_names,
                         const std::vector<std::vector<std::string>>& kept, bool with_notes,
                         const std::optional<LeadColumn>& lead) {
  std::vector<std::string> figures(labels.size(), ",,,");  // left out: no figures
  std::vector<std::string> notes(labels.size());
  for (const auto& [position, why] : r.left_out) notes[position] = CsvCell("left out: " + why);
  const std::vector<long> increment_of = monitor::IncrementOfEachExecution(r);
  // The CUSUM and alarm as they stand.
  std::string carried = FormatNumber(r.cusum_before) + ',' + (r.alarm_before ? "1" : "0");
  for (std::size_t m = 0; m < r.monitored.size(); ++m) {
    std::string& cells = figures[r.monitored[m]];
    cells = FormatNumber(r.distance_to_reference(static_cast<Eigen::Index>(m))) + ',';
    if (increment_of[m] < 0) {
      cells += ',' + carried;
      continue;
    }
    const Eigen::Index k = increment_of[m];
    carried = FormatNumber(r.cusum.statistic(k)) + ',' + (r.cusum.alarm(k) ? "1" : "0");
    cells += FormatNumber(r.increments(k)) + ',' + carried;
  }
  const std::string lead_cell = lead ? CsvCell(lead->value) + ',' : std::string();
  std::string out = MonitorHeader(keep_names, with_notes, lead);
  for (std::size_t j = 0; j < labels.size(); ++j) {
    out += lead_cell + CsvCell(labels[j]) + ',' + figures[j];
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

monitor::PipelineOptions PipelineOptionsOf(const MonitorCommandArgs& args) {
  monitor::CusumOptions cusum_options;
  cusum_options.threshold = args.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("--threshold"));
  monitor::PipelineOptions options;
  options.density.bandwidth = args.bandwidth;
  const bool two = TwoColumns(args.value_column, "--value-column").has_value();
  options.grid.grid_size =
      args.grid_size.value_or(two ? monitor::kDefaultGrid2DSize : monitor::kDefaultGridSize);
  options.grid_policy = args.grid_policy;
  options.metric = args.metric;
  options.skip = args.skip;
  options.nominal = args.nominal;
  options.reference = args.reference;
  options.on_degenerate = args.on_degenerate;
  options.kappa = args.kappa;
  options.threshold = args.threshold;
  options.arl = args.arl;
  options.arl_method = args.arl_method;
  options.arl_guarantee = args.arl_guarantee;
  options.arl_tolerance = args.arl_tolerance;
  options.bootstrap_replicates = args.bootstrap_replicates;
  options.simulation.paths = args.design_paths;
  // One design at a time shows its progress; a fleet's streams design theirs side by side.
  if (args.stream_column.empty())
    options.simulation.control.progress = LazyProgress("monitor", args.quiet);
  options.design_neighbours = args.design_neighbours;
  options.reset_after_alarm = args.reset_after_alarm;
  // Pooled, each stream is measured first and the design comes after (RunStreams).
  options.defer_threshold = args.design == StreamDesign::kPooled && !args.stream_column.empty();
  return options;
}

std::vector<std::string> TaskNames(const monitor::PipelineResult& r) {
  std::vector<std::string> names;
  for (const monitor::TaskFigures& task : r.tasks) names.push_back(task.name);
  return names;
}

nlohmann::ordered_json DriftJson(const monitor::Drift& drift) {
  return {{"value", drift.Value()},
          {"mean", drift.mean},
          {"standard_deviation", drift.standard_deviation},
          {"kappa", drift.kappa}};
}

/// The value columns as a list (none for a wide log).
nlohmann::ordered_json ValueColumns(const MonitorCommandArgs& args) {
  if (args.value_column.empty()) return nlohmann::ordered_json::array();
  if (const auto two = TwoColumns(args.value_column, "--value-column")) {
    return nlohmann::ordered_json::array({two->first, two->second});
  }
  return nlohmann::ordered_json::array({args.value_column});
}

/// The task's grid; of a 2-D estimate, its x axis (and "grid_y" the y axis).
nlohmann::ordered_json GridJson(const monitor::Grid& grid) {
  return {{"size", grid.size}, {"lower", grid.lower}, {"upper", grid.upper}};
}

void AddGrids(nlohmann::ordered_json& out, const monitor::TaskFigures& task) {
  out["grid"] = GridJson(task.grid);
  if (task.grid_y) out["grid_y"] = GridJson(*task.grid_y);
}

/// Without a task column, the one task's grid and drift at the top; with one, a list of tasks.
void AddTasks(nlohmann::ordered_json& s, const MonitorCommandArgs& args,
              const monitor::PipelineResult& r) {
  if (args.task_column.empty()) {
    const monitor::TaskFigures& task = r.tasks.front();
    AddGrids(s, task);
    s["narrowest_bandwidth_in_steps"] = task.narrowest_bandwidth_in_steps;
    s["drift"] = DriftJson(task.drift);
    return;
  }
  s["task_column"] = args.task_column;
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  for (const monitor::TaskFigures& task : r.tasks) {
    nlohmann::ordered_json entry = {{"task", task.name}, {"executions", task.executions}};
    AddGrids(entry, task);
    entry["narrowest_bandwidth_in_steps"] = task.narrowest_bandwidth_in_steps;
    entry["drift"] = DriftJson(task.drift);
    tasks.push_back(entry);
  }
  s["tasks"] = tasks;
}

/// The drifts, for the note on stderr: "drift NU = MU + K x sd SD", or one "TASK NU" per task.
std::string DriftNote(const MonitorCommandArgs& args, const monitor::PipelineResult& r) {
  if (args.task_column.empty()) {
    const monitor::Drift& drift = r.tasks.front().drift;
    return "drift " + FormatNumber(drift.Value()) + " = " + FormatNumber(drift.mean) + " + " +
           FormatNumber(drift.kappa) + " x sd " + FormatNumber(drift.standard_deviation);
  }
  std::ostringstream note;
  note << r.tasks.size() << " tasks, drifts";
  for (const monitor::TaskFigures& task : r.tasks) {
    note << ' ' << task.name << ' ' << FormatNumber(task.drift.Value());
  }
  return note.str();
}

/// The run's parameters, for --summary (or, shorter, the note on stderr).
nlohmann::ordered_json MonitorSummary(const MonitorCommandArgs& args, CsvDelimiter delimiter,
                                      std::size_t rows, const MonitoredLog& log,
                                      const std::vector<std::string>& labels,
                                      const monitor::PipelineResult& r) {
  nlohmann::ordered_json s;
  s["command"] = "monitor";
  s["input"] = args.input;
  s["delimiter"] = ToString(delimiter);
  s["layout"] = ToString(args.layout);
  s["value_columns"] = ValueColumns(args);
  s["where"] = args.where;
  s["rows"] = rows;  // those --where kept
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
  s["grid_policy"] = monitor::ToString(args.grid_policy);
  if (!args.weighting_file.empty()) {
    s["weighting"] = {{"file", args.weighting_file}};
  } else if (args.weighting) {
    s["weighting"] = {{"alpha", args.weighting->alpha}, {"beta", args.weighting->beta}};
  } else {
    s["weighting"] = nullptr;
  }
  AddTasks(s, args, r);
  AddThreshold(s, r.threshold, args.arl, args.arl_method);
  if (r.design) AddThresholdReport(s, *r.design, TaskNames(r));
  s["reset_after_alarm"] = args.reset_after_alarm;
  s["alarms"] = r.cusum.alarm_count;
  // The CUSUM runs over the increments; increment k ends at monitored execution
  // r.increment_end[k].
  s["first_alarm"] =
      r.cusum.first_alarm
          ? nlohmann::ordered_json(
                labels
                    [r.monitored[r.increment_end[static_cast<std::size_t>(*r.cusum.first_alarm)]]])
          : nlohmann::ordered_json(nullptr);
  s["on_degenerate"] = monitor::ToString(args.on_degenerate);
  nlohmann::ordered_json left_out = nlohmann::ordered_json::array();
  for (const auto& [position, why] : r.left_out) {
    left_out.push_back({{"execution", labels[position]}, {"why", why}});
  }
  s["left_out"] = left_out;
  return s;
}

}  // namespace monitor_detail

using namespace monitor_detail;

nlohmann::ordered_json PooledDesignJson(const monitor::PooledDesign& design,
                                        std::ostream& warnings) {
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  std::vector<std::string> task_names;
  for (const monitor::PooledTask& task : design.tasks) {
    task_names.push_back(task.name);
    nlohmann::ordered_json entry = {{"task", task.name},
                                    {"streams", task.streams},
                                    {"increments", task.increments},
                                    {"drift", DriftJson(task.drift)}};
    entry["level_test"] = nullptr;
    if (task.level) {
      entry["level_test"] = {{"test", "kruskal-wallis"},
                             {"streams", task.level->streams},
                             {"statistic", task.level->statistic},
                             {"p_value", task.level->p_value}};
      if (task.level->Differ()) {
        warnings << "repmon: warning: the streams' nominal increments"
                 << (task.name.empty() ? "" : " of task '" + task.name + "'")
                 << " differ in level (Kruskal-Wallis p = " << FormatNumber(task.level->p_value)
                 << "): a pooled drift and threshold fit none of them well; "
                    "--design per-stream\n";
      }
    }
    tasks.push_back(std::move(entry));
  }
  nlohmann::ordered_json out = {{"tasks", tasks}};
  out["threshold"] = design.threshold ? nlohmann::ordered_json(*design.threshold) : nullptr;
  if (design.report) {
    AddThresholdReport(out, *design.report, task_names);
    WarnIfCommissioningTrends(*design.report, task_names, warnings);
  }
  return out;
}

ShortStreamPolicy ParseShortStreamPolicy(const std::string& text) {
  if (text == "error") return ShortStreamPolicy::kError;
  if (text == "skip") return ShortStreamPolicy::kSkip;
  throw InputError("expected error or skip, found '" + EchoText(text) + "'");
}

std::string ToString(ShortStreamPolicy policy) {
  return policy == ShortStreamPolicy::kSkip ? "skip" : "error";
}

StreamDesign ParseStreamDesign(const std::string& text) {
  if (text == "per-stream") return StreamDesign::kPerStream;
  if (text == "pooled") return StreamDesign::kPooled;
  throw InputError("expected per-stream or pooled, found '" + EchoText(text) + "'");
}

std::string ToString(StreamDesign design) {
  return design == StreamDesign::kPooled ? "pooled" : "per-stream";
}

LogLayout ParseLogLayout(const std::string& text) {
  if (text == "long") return LogLayout::kLong;
  if (text == "wide") return LogLayout::kWide;
  throw InputError("expected long or wide, found '" + text + "'");
}

std::string ToString(LogLayout layout) {
  return layout == LogLayout::kWide ? "wide" : "long";
}

namespace monitor_detail {

/// The files the command reads and writes: none may be another, and the state (read, then
/// replaced) is neither the log nor an output.
void CheckFiles(const MonitorCommandArgs& args) {
  std::vector<std::filesystem::path> inputs = {args.input};
  if (!args.state.empty()) {
    CheckOutputFile(args.state, inputs);
    inputs.emplace_back(args.state);
  }
  CheckOutputFiles(args.output, args.summary, inputs);
}

/// Two value columns make a 2-D estimate per execution: offline, without a weighting (the speed
/// can be the second column itself), with the flags a 2-D estimate takes.
void CheckTwoValueColumnFlags(const MonitorCommandArgs& args) {
  if (!TwoColumns(args.value_column, "--value-column")) return;
  auto refuse = [](const std::string& flag, const std::string& why) {
    throw InputError(why, ErrorPlace::Parameter(flag));
  };
  if (args.weighting || !args.weighting_file.empty()) {
    refuse(args.weighting ? "--weighting" : "--weighting-file",
           "two value columns take no weighting; give the speed as the second column instead");
  }
  if (!args.speed_column.empty()) {
    refuse("--speed-column", "two value columns take no weighting, so no speed column");
  }
  if (!args.state.empty()) {
    refuse("--state", "online monitoring keeps 1-D estimates; monitor two columns offline");
  }
  if (const std::string why = monitor::WhyNot2DMetric(args.metric); !why.empty()) {
    refuse("--metric", monitor::ToString(args.metric) + " " + why);
  }
  CheckTwoColumnFlags(args.bandwidth, args.grid_size);
}

/// --design pooled: a fleet's, offline, without the guarantee (its bootstrap is per stream);
/// --grid-policy look-ahead: offline.
void CheckOfflineOnlyFlags(const MonitorCommandArgs& args) {
  if (args.grid_policy == monitor::GridPolicy::kLookAhead && !args.state.empty()) {
    throw InputError(
        "an online monitor (--state) cannot look ahead: its grids come from its "
        "commissioning",
        ErrorPlace::Parameter("--grid-policy"));
  }
  if (args.design != StreamDesign::kPooled) return;
  if (!args.state.empty()) {
    throw InputError("a pooled design is offline: each stream of an online fleet designs its own",
                     ErrorPlace::Parameter("--design"));
  }
  if (args.stream_column.empty()) {
    throw InputError("pools the streams of a fleet: needs --stream-column",
                     ErrorPlace::Parameter("--design"));
  }
  if (args.arl_guarantee) {
    throw InputError(
        "the guarantee's bootstrap is not built for --design pooled: pool without it, or "
        "design each stream on its own",
        ErrorPlace::Parameter("--arl-guarantee"));
  }
}

/// The weighting as applied (given, or read from a fit), after the checks of the flags that need
/// no file.
std::optional<monitor::SechTanhWeighting> CheckedWeighting(const MonitorCommandArgs& args) {
  CheckLayoutFlags(args);
  CheckTwoValueColumnFlags(args);
  CheckOfflineOnlyFlags(args);
  if ((args.weighting || !args.weighting_file.empty()) && args.speed_column.empty()) {
    throw InputError("needs --speed-column",
                     ErrorPlace::Parameter(args.weighting ? "--weighting" : "--weighting-file"));
  }
  if (args.nominal < monitor::kMinNominalExecutions) {
    throw InputError("expected at least " + std::to_string(monitor::kMinNominalExecutions) +
                         " executions (their increments set the drift)",
                     ErrorPlace::Parameter("--nominal"));
  }
  return args.weighting_file.empty() ? args.weighting
                                     : std::optional(ReadFittedWeighting(args.weighting_file));
}

/// On commissioning grids (the default, and always online) the grids are fixed by the nominal
/// executions: say when samples fell beyond them (their mass is in the overflow cells, which the
/// distances count, but how far beyond is lost).
void WarnIfOutsideTheGrids(long samples_outside, std::ostream& out) {
  if (samples_outside == 0) return;
  out << "repmon: warning: " << samples_outside
      << " samples fell beyond the grids the nominal executions fixed; the distances count "
         "them as beyond, not how far (a new commissioning widens the grids)"
      << std::endl;
}

/// Why a log (or a stream) of `executions` cannot be commissioned, or "" when it can.
std::string WhyTooShort(const MonitorCommandArgs& args, std::size_t executions) {
  if (executions >= static_cast<std::size_t>(args.skip + args.nominal)) return "";
  return "column '" + args.group_column + "' has " + std::to_string(executions) +
         " executions, fewer than --skip " + std::to_string(args.skip) + " plus --nominal " +
         std::to_string(args.nominal);
}

void CheckEnoughExecutions(const MonitorCommandArgs& args, std::size_t executions) {
  if (const std::string why = WhyTooShort(args, executions); !why.empty()) {
    throw InputError(why + (args.stream_column.empty()
                                ? ""
                                : " (--on-short-stream skip leaves such streams out)"));
  }
}

/// What the pipeline gave, and the state to keep when --state is given.
struct MonitorRun {
  monitor::PipelineResult result;
  long skipped = 0;        ///< leading executions of this log left out (none when going on)
  bool continued = false;  ///< went on from an existing state
  std::optional<monitor::OnlineState> state;
};

/// The pipeline on the log: offline, the first log of a state (--state given, `previous`
/// empty), or a log that goes on from `previous`.
MonitorRun RunPipeline(const MonitorCommandArgs& args, MonitoredLog& log,
                       std::optional<monitor::OnlineState> previous) {
  const std::vector<Eigen::VectorXd> executions = log.executions.Split(log.data);
  log.data = Eigen::VectorXd();  // split by execution: the log's copy is no longer needed
  const std::vector<std::string>& labels = log.executions.labels;
  const monitor::PipelineOptions options = PipelineOptionsOf(args);
  MonitorRun run;
  if (TwoColumns(args.value_column, "--value-column")) {
    CheckEnoughExecutions(args, labels.size());
    const std::vector<Eigen::VectorXd> seconds = log.executions.Split(log.second);
    log.second = Eigen::VectorXd();
    std::vector<monitor::PairedSamples> pairs;
    for (std::size_t j = 0; j < executions.size(); ++j)
      pairs.push_back({executions[j], seconds[j]});
    run.skipped = args.skip;
    run.result = monitor::MonitorExecutions2D(pairs, options, labels, log.tasks);
    return run;
  }
  if (previous) {
    run.state = std::move(previous);
    run.continued = true;
    run.result =
        monitor::ContinueOnlineMonitoring(executions, options, labels, log.tasks, *run.state);
    return run;
  }
  CheckEnoughExecutions(args, labels.size());
  run.skipped = args.skip;
  if (args.state.empty()) {
    run.result = monitor::MonitorExecutions(executions, options, labels, log.tasks);
  } else {
    run.state.emplace();
    run.result = monitor::StartOnlineMonitoring(executions, options, labels, log.tasks, *run.state);
  }
  return run;
}

/// --state: the file, whether this log went on from it, and where the monitor stands now.
void AddStateSummary(nlohmann::ordered_json& summary, const MonitorCommandArgs& args,
                     const monitor::OnlineState* state, bool continued, long samples_outside_grid) {
  if (!state) {
    summary["state"] = nullptr;
    return;
  }
  summary["state"] = {{"file", args.state},
                      {"continued", continued},
                      {"executions_so_far", state->executions},
                      {"cusum", state->cusum},
                      {"samples_outside_grid", samples_outside_grid}};
}

}  // namespace monitor_detail

namespace monitor_detail {

/// A stream too short to commission, left out (--on-short-stream skip): no rows, a note.
StreamOutput ShortStreamLeftOut(const MonitorCommandArgs& args, const std::string& stream,
                                std::size_t executions, const std::string& why) {
  StreamOutput out;
  out.table = MonitorHeader(args.keep, args.on_degenerate == monitor::DegeneratePolicy::kSkip,
                            LeadColumn{args.stream_column, {}});
  out.warnings =
      "repmon: note: stream '" + stream + "': " + why + "; left out (--on-short-stream skip)\n";
  out.summary = {
      {"executions", executions}, {"monitored", 0}, {"alarms", 0}, {"short_stream", why}};
  out.note = "left out";
  return out;
}

/// A stream (or the whole log) read and measured, before its output is made; or, too short to
/// commission under --on-short-stream skip, left out.
struct MeasuredStream {
  MonitoredLog log;  ///< without its samples (RunPipeline frees them once split)
  MonitorRun run;
  std::vector<std::vector<std::string>> kept;  ///< KeptCells
  std::size_t rows = 0;                        ///< of its table
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::optional<StreamOutput> left_out;
};

MeasuredStream MeasureStream(const MonitorCommandArgs& args, const CsvTable& table,
                             const std::optional<monitor::SechTanhWeighting>& weighting,
                             std::optional<monitor::OnlineState> previous,
                             const std::optional<LeadColumn>& stream) {
  MeasuredStream measured;
  measured.log = ReadMonitoredLog(table, args, weighting);
  const std::size_t executions = measured.log.executions.labels.size();
  // A stream that goes on from a state has been commissioned; a new one must be here.
  if (stream && args.on_short_stream == ShortStreamPolicy::kSkip && !previous) {
    if (const std::string why = WhyTooShort(args, executions); !why.empty()) {
      measured.left_out = ShortStreamLeftOut(args, stream->value, executions, why);
      return measured;
    }
  }
  try {
    measured.run = RunPipeline(args, measured.log, std::move(previous));
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));  // (a state's errors name the state)
  }
  measured.kept = KeptCells(table, args.keep, measured.log.first_rows, measured.run.skipped);
  measured.rows = table.RowCount();
  measured.delimiter = table.delimiter;
  return measured;
}

/// The stderr lines about one stream's run, each naming the stream in a fleet.
std::string StreamWarnings(const monitor::PipelineResult& result,
                           const std::optional<LeadColumn>& stream, long samples_outside_grid) {
  const auto coarsest =
      std::min_element(result.tasks.begin(), result.tasks.end(), [](const auto& a, const auto& b) {
        return a.narrowest_bandwidth_in_steps < b.narrowest_bandwidth_in_steps;
      });
  std::ostringstream lines;
  WarnIfGridTooCoarse(coarsest->narrowest_bandwidth_in_steps, coarsest->grid, lines);
  if (result.design) WarnIfCommissioningTrends(*result.design, TaskNames(result), lines);
  WarnIfOutsideTheGrids(samples_outside_grid, lines);
  std::string text = lines.str();
  if (stream) {
    const std::string tag = "repmon: warning: ";
    for (std::size_t at = text.find(tag); at != std::string::npos;
         at = text.find(tag, at + tag.size())) {
      text.insert(at + tag.size(), "stream '" + stream->value + "': ");
    }
  }
  return text;
}

/// A measured stream's table, summary, warnings and note.
StreamOutput StreamOutputOf(const MonitorCommandArgs& args, const std::optional<LeadColumn>& stream,
                            const MeasuredStream& measured) {
  if (measured.left_out) return *measured.left_out;
  const MonitoredLog& log = measured.log;
  const MonitorRun& run = measured.run;
  const std::vector<std::string>& labels = log.executions.labels;
  const std::vector<std::string> monitored(labels.begin() + run.skipped, labels.end());
  StreamOutput out;
  out.warnings = StreamWarnings(run.result, stream, run.result.samples_outside_grid);
  out.table = MonitorTable(monitored, run.result, args.keep, measured.kept,
                           args.on_degenerate == monitor::DegeneratePolicy::kSkip, stream);
  out.summary = MonitorSummary(args, measured.delimiter, measured.rows, log, monitored, run.result);
  AddStateSummary(out.summary, args, run.state ? &*run.state : nullptr, run.continued,
                  run.result.samples_outside_grid);
  out.note =
      DriftNote(args, run.result) + ThresholdNote(run.result.threshold, args.arl, args.arl_method);
  return out;
}

std::vector<std::pair<std::string, std::vector<std::size_t>>> StreamRows(
    const CsvTable& table, const std::string& column) {
  const std::size_t c = table.ColumnIndex(column);
  std::vector<std::pair<std::string, std::vector<std::size_t>>> streams;
  std::map<std::string_view, std::size_t> index;
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    const std::string_view name = table.Cell(r, c);
    if (name.empty()) {
      throw InputError("column '" + column + "' is empty: each row names its stream",
                       table.PlaceOf(r));
    }
    const auto [at, is_new] = index.emplace(name, streams.size());
    if (is_new) streams.emplace_back(std::string(name), std::vector<std::size_t>());
    streams[at->second].second.push_back(r);
  }
  return streams;
}

/// The fleet's table (each stream's rows after the first's without its header), then its state,
/// its summary (per stream, and the totals) and its stderr lines, in the streams' order.
int WriteFleet(const MonitorCommandArgs& args, const FleetRun& fleet) {
  const std::vector<std::string>& names = fleet.names;
  const std::vector<StreamOutput>& outputs = fleet.outputs;
  const std::size_t header =
      MonitorHeader(args.keep, args.on_degenerate == monitor::DegeneratePolicy::kSkip,
                    LeadColumn{args.stream_column, {}})
          .size();
  std::string text = outputs.front().table;
  nlohmann::ordered_json per_stream = nlohmann::ordered_json::array();
  long executions = 0, alarms = 0, left_out = 0;
  for (std::size_t s = 0; s < outputs.size(); ++s) {
    std::cerr << outputs[s].warnings;
    if (s > 0) text.append(outputs[s].table, header);
    executions += outputs[s].summary["executions"].get<long>();
    alarms += outputs[s].summary["alarms"].get<long>();
    left_out += outputs[s].summary.contains("short_stream");
    per_stream.push_back({{"stream", names[s]}, {"summary", outputs[s].summary}});
  }
  std::cerr << fleet.warnings;
  if (left_out == static_cast<long>(outputs.size())) {
    throw InputError(
        "every stream has fewer executions than --skip plus --nominal; nothing to "
        "monitor",
        ErrorPlace::File(args.input));
  }
  WriteTextAtomically(args.output, text);
  if (fleet.write_state) fleet.write_state();
  nlohmann::ordered_json summary = {{"command", "monitor"},
                                    {"input", args.input},
                                    {"stream_column", args.stream_column},
                                    {"where", args.where},
                                    {"streams", outputs.size()},
                                    {"executions", executions},
                                    {"alarms", alarms},
                                    {"on_short_stream", ToString(args.on_short_stream)},
                                    {"streams_left_out", left_out},
                                    {"design", ToString(args.design)}};
  if (args.design == StreamDesign::kPooled) summary["pooled_design"] = fleet.pooled;
  summary["state"] = fleet.state_summary;
  summary["per_stream"] = per_stream;
  ReportRun(args.summary, summary,
            "monitor: " + std::to_string(outputs.size()) + " streams, " +
                std::to_string(executions) + " executions, " + std::to_string(alarms) + " alarms" +
                (args.design == StreamDesign::kPooled ? " (pooled design)" : ""));
  return 0;
}

/// --design pooled: the design over every commissioned stream applied to each; its summary
/// entry (null when every stream was left out).
nlohmann::ordered_json PoolTheStreams(const MonitorCommandArgs& args,
                                      const std::vector<std::string>& names,
                                      std::vector<MeasuredStream>& measured,
                                      std::ostream& warnings) {
  std::vector<const monitor::PipelineResult*> runs;
  std::vector<std::string> run_names;
  for (std::size_t s = 0; s < measured.size(); ++s) {
    if (measured[s].left_out) continue;
    runs.push_back(&measured[s].run.result);
    run_names.push_back(names[s]);
  }
  if (runs.empty()) return nullptr;
  const monitor::PipelineOptions options = PipelineOptionsOf(args);
  const monitor::PooledDesign design = monitor::DesignPooled(runs, run_names, options);
  for (MeasuredStream& stream : measured) {
    if (!stream.left_out) monitor::ApplyPooledDesign(design, options, stream.run.result);
  }
  return PooledDesignJson(design, warnings);
}

/// A fleet's state after this log: the streams it had, in their order (those this log did not
/// hold unchanged), then the new ones this log commissioned, in the log's order. `summary`
/// gets the file, the streams' count and the new and absent ones.
std::vector<StreamState> FleetStateAfter(const MonitorCommandArgs& args,
                                         std::vector<StreamState> before,
                                         const std::vector<std::string>& names,
                                         const std::vector<const monitor::OnlineState*>& after,
                                         nlohmann::ordered_json& summary) {
  std::map<std::string, std::size_t> in_log;
  for (std::size_t s = 0; s < names.size(); ++s) in_log.emplace(names[s], s);
  nlohmann::ordered_json absent = nlohmann::ordered_json::array();
  std::set<std::string> known;
  for (StreamState& stream : before) {
    known.insert(stream.name);
    const auto at = in_log.find(stream.name);
    if (at == in_log.end()) {
      absent.push_back(stream.name);
    } else {
      stream.state = *after[at->second];
    }
  }
  nlohmann::ordered_json added = nlohmann::ordered_json::array();
  for (std::size_t s = 0; s < names.size(); ++s) {
    if (known.count(names[s]) > 0 || !after[s]) continue;
    before.push_back({names[s], *after[s]});
    added.push_back(names[s]);
  }
  summary = {{"file", args.state},
             {"streams", before.size()},
             {"new_streams", added},
             {"absent_streams", absent}};
  return before;
}

/// Every stream monitored (in parallel, --threads), its rows prefixed by its name and
/// concatenated in the streams' order: the same bytes for any thread count. Per-stream, each is
/// monitored on its own; pooled, all are measured first, then the design pooled over them
/// gives each its drift, threshold and CUSUM. With --state, each goes on from its own state.
int RunStreams(const MonitorCommandArgs& args, const CsvTable& table,
               const std::optional<monitor::SechTanhWeighting>& weighting,
               const nlohmann::ordered_json& settings) {
  const auto streams = StreamRows(table, args.stream_column);
  std::vector<std::string> names;
  for (const auto& stream : streams) names.push_back(stream.first);
  std::vector<StreamState> before;
  if (!args.state.empty() && std::filesystem::exists(args.state)) {
    before = ReadFleetState(args.state, settings);
  }
  std::map<std::string, const monitor::OnlineState*> previous;
  for (const StreamState& stream : before) previous.emplace(stream.name, &stream.state);
  auto lead = [&](std::size_t s) { return LeadColumn{args.stream_column, names[s]}; };
  std::vector<MeasuredStream> measured(streams.size());
  const auto name_of = [&](std::size_t s) { return &names[s]; };
  ForEachStream(args, names.size(), name_of, [&](std::size_t s) {
    const auto at = previous.find(names[s]);
    measured[s] =
        MeasureStream(args, table.SelectRows(streams[s].second), weighting,
                      at == previous.end() ? std::nullopt : std::optional(*at->second), lead(s));
  });
  std::ostringstream fleet_warnings;
  const nlohmann::ordered_json pooled = args.design == StreamDesign::kPooled
                                            ? PoolTheStreams(args, names, measured, fleet_warnings)
                                            : nlohmann::ordered_json(nullptr);
  std::vector<StreamOutput> outputs(streams.size());
  ForEachStream(args, names.size(), name_of,
                [&](std::size_t s) { outputs[s] = StreamOutputOf(args, lead(s), measured[s]); });
  FleetRun fleet{names, outputs, fleet_warnings.str(), pooled, nullptr, {}};
  if (!args.state.empty()) {
    std::vector<const monitor::OnlineState*> states;
    for (const MeasuredStream& stream : measured)
      states.push_back(stream.left_out ? nullptr : &*stream.run.state);
    fleet.write_state =
        [&args, &settings,
         after = FleetStateAfter(args, std::move(before), names, states, fleet.state_summary)] {
          WriteFleetState(args.state, settings, after);
        };
  }
  return WriteFleet(args, fleet);
}

}  // namespace monitor_detail

int RunMonitorCommand(const MonitorCommandArgs& args) {
  CheckFiles(args);
  const std::optional<monitor::SechTanhWeighting> weighting = CheckedWeighting(args);
  const nlohmann::ordered_json settings = MonitorStateSettings(args, weighting);
  std::vector<RowFilter> filters;
  for (const std::string& where : args.where) filters.push_back(ParseRowFilter(where));
  if (MonitorsInBlocks(args)) return RunMonitorInBlocks(args, weighting, settings, filters);
  const CsvTable table =
      KeepMatchingRows(ReadInputCsv(args.input, ColumnsToRead(args), args.delimiter), filters);
  if (!args.stream_column.empty()) return RunStreams(args, table, weighting, settings);
  std::optional<monitor::OnlineState> previous;
  if (!args.state.empty() && std::filesystem::exists(args.state)) {
    previous = ReadMonitorState(args.state, settings);
  }
  const MeasuredStream measured =
      MeasureStream(args, table, weighting, std::move(previous), std::nullopt);
  const StreamOutput out = StreamOutputOf(args, std::nullopt, measured);
  std::cerr << out.warnings << std::flush;
  WriteTextAtomically(args.output, out.table);
  if (measured.run.state) WriteMonitorState(args.state, settings, *measured.run.state);
  ReportRun(args.summary, out.summary, "monitor: " + out.note);
  return 0;
}

}  // namespace repmon::experiments
