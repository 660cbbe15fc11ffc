#include "repmon/experiments/score_command.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/row_filter.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/score.hpp"

namespace repmon::experiments {
namespace {

constexpr const char* kComparisons[] = {">=", "<=", ">", "<"};

// Executions by stream: each stream's entries in log order.
struct StreamRows {
  std::vector<std::string> streams;            // in order of first appearance
  std::vector<std::vector<std::size_t>> rows;  // per stream
};

StreamRows StreamsOf(const std::vector<std::string>& labels, std::size_t count) {
  StreamRows out;
  std::map<std::string, std::size_t, std::less<>> index;
  for (std::size_t r = 0; r < count; ++r) {
    const std::string name = labels.empty() ? "" : labels[r];
    auto [it, added] = index.try_emplace(name, out.streams.size());
    if (added) {
      out.streams.push_back(name);
      out.rows.emplace_back();
    }
    out.rows[it->second].push_back(r);
  }
  return out;
}

ErrorPlace CellPlace(const CsvTable& table, std::size_t row, const std::string& column) {
  ErrorPlace place = table.PlaceOf(row);
  place.parameter = "column '" + column + "'";
  return place;
}

bool ParseAlarm(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string_view cell = table.Cell(row, column);
  if (cell == "1" || cell == "true") return true;
  if (cell == "0" || cell == "false") return false;
  throw InputError("expected an alarm flag 0 or 1, found '" + EchoText(cell) + "'",
                   CellPlace(table, row, "alarm"));
}

// The execution-level area under the ROC of `values` (finite ones) separating faulty rows from
// healthy ones; null when either class has none.
nlohmann::ordered_json Auc(const Eigen::VectorXd& values, const std::vector<bool>& faulty) {
  std::vector<double> healthy_values, faulty_values;
  for (std::size_t r = 0; r < faulty.size(); ++r) {
    const double v = values(static_cast<Eigen::Index>(r));
    if (!std::isfinite(v)) continue;
    (faulty[r] ? faulty_values : healthy_values).push_back(v);
  }
  if (healthy_values.empty() || faulty_values.empty()) return nullptr;
  const Eigen::Map<const Eigen::VectorXd> h0(healthy_values.data(),
                                             static_cast<Eigen::Index>(healthy_values.size()));
  const Eigen::Map<const Eigen::VectorXd> h1(faulty_values.data(),
                                             static_cast<Eigen::Index>(faulty_values.size()));
  return monitor::EvaluateDetection(h0, h1).auc;
}

std::string StreamRow(const std::string& name, const monitor::StreamScore& s) {
  std::ostringstream row;
  auto optional = [](const std::optional<long>& v) { return v ? std::to_string(*v) : ""; };
  row << CsvCell(name) << ',' << s.executions << ',' << s.healthy << ',' << s.faulty << ','
      << s.false_alarms << ',' << (s.healthy > 0 ? FormatNumber(s.FalseAlarmsPerThousand()) : "")
      << ',' << optional(s.first_fault) << ',' << optional(s.first_alarm) << ','
      << optional(s.delay) << ',' << (s.detected_within ? 1 : 0) << ','
      << (s.alarmed_by_first_fault ? 1 : 0) << '\n';
  return row.str();
}

// The fleet's figures over its streams' scores.
nlohmann::ordered_json FleetSummary(const std::vector<monitor::StreamScore>& scores) {
  long healthy = 0, false_alarms = 0, faulty_streams = 0, detected = 0, early = 0;
  long healthy_streams_alarmed = 0;
  std::vector<double> delays;
  for (const monitor::StreamScore& s : scores) {
    healthy += s.healthy;
    false_alarms += s.false_alarms;
    if (s.first_fault) {
      ++faulty_streams;
      detected += s.detected_within ? 1 : 0;
      early += s.alarmed_by_first_fault ? 1 : 0;
      if (s.delay) delays.push_back(static_cast<double>(*s.delay));
    } else if (s.first_alarm) {
      ++healthy_streams_alarmed;
    }
  }
  std::sort(delays.begin(), delays.end());
  nlohmann::ordered_json delay = nullptr;
  if (!delays.empty()) {
    double sum = 0.0;
    for (const double d : delays) sum += d;
    delay = {{"detected_streams", delays.size()},
             {"mean", sum / static_cast<double>(delays.size())},
             {"q10", monitor::SortedQuantile(delays, 0.1)},
             {"median", monitor::SortedQuantile(delays, 0.5)},
             {"q90", monitor::SortedQuantile(delays, 0.9)}};
  }
  return {{"streams", scores.size()},
          {"healthy_executions", healthy},
          {"false_alarms", false_alarms},
          {"false_alarms_per_1000",
           healthy > 0 ? nlohmann::ordered_json(1000.0 * static_cast<double>(false_alarms) /
                                                static_cast<double>(healthy))
                       : nlohmann::ordered_json(nullptr)},
          {"faulty_streams", faulty_streams},
          {"detected_within", detected},
          {"alarmed_by_first_fault", early},
          {"healthy_streams_that_alarmed", healthy_streams_alarmed},
          {"delay", delay}};
}

}  // namespace

std::string FaultRule::Text() const {
  if (!comparison.empty()) return column + comparison + FormatNumber(bound);
  std::string text = column + "=";
  for (std::size_t k = 0; k < values.size(); ++k) text += (k == 0 ? "" : ",") + values[k];
  return text;
}

ScoreReport ScoreExecutions(const ScoreInput& input, long within) {
  const std::size_t n = input.alarm.size();
  if (input.faulty.size() != n || static_cast<std::size_t>(input.cusum.size()) != n ||
      static_cast<std::size_t>(input.statistic.size()) != n ||
      (!input.streams.empty() && input.streams.size() != n)) {
    throw InputError(
        "score: alarm, faulty, cusum, statistic and streams need one entry per "
        "execution (" +
        std::to_string(n) + ")");
  }
  const StreamRows streams = StreamsOf(input.streams, n);
  ScoreReport report;
  report.streams = streams.streams;
  for (const std::vector<std::size_t>& rows : streams.rows) {
    std::vector<bool> a, f;
    for (const std::size_t r : rows) {
      a.push_back(input.alarm[r]);
      f.push_back(input.faulty[r]);
    }
    report.scores.push_back(monitor::ScoreStream(a, f, within));
  }
  report.fleet = FleetSummary(report.scores);
  report.auc = {{"cusum", Auc(input.cusum, input.faulty)},
                {"statistic_auc", Auc(input.statistic, input.faulty)}};
  return report;
}

nlohmann::ordered_json StreamScoreJson(const monitor::StreamScore& s) {
  auto optional = [](const std::optional<long>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  return {
      {"executions", s.executions},
      {"healthy", s.healthy},
      {"faulty", s.faulty},
      {"false_alarms", s.false_alarms},
      {"false_alarms_per_1000", s.healthy > 0 ? nlohmann::ordered_json(s.FalseAlarmsPerThousand())
                                              : nlohmann::ordered_json(nullptr)},
      {"first_fault", optional(s.first_fault)},
      {"first_alarm", optional(s.first_alarm)},
      {"delay", optional(s.delay)},
      {"detected_within", s.detected_within},
      {"alarmed_by_first_fault", s.alarmed_by_first_fault}};
}

bool FaultRule::IsFaulty(std::string_view cell) const {
  if (comparison.empty()) return RowFilter{column, values}.Matches(cell);
  double value = 0.0;
  if (!ParseCellNumber(cell, value)) {
    throw InputError("expected a number to compare with " + comparison + " " + FormatNumber(bound) +
                     ", found '" + EchoText(cell) + "'");
  }
  if (comparison == ">=") return value >= bound;
  if (comparison == ">") return value > bound;
  if (comparison == "<=") return value <= bound;
  return value < bound;
}

FaultRule ParseFaultRule(const std::string& text) {
  for (const char* op : kComparisons) {
    const std::size_t at = text.find(op);
    if (at == std::string::npos) continue;
    FaultRule rule;
    rule.column = text.substr(0, at);
    rule.comparison = op;
    const std::string bound = text.substr(at + std::string(op).size());
    if (rule.column.empty() || !ParseCellNumber(bound, rule.bound) || !std::isfinite(rule.bound)) {
      throw InputError("expected COL" + rule.comparison + "NUMBER, found '" + EchoText(text) + "'",
                       ErrorPlace::Parameter("--fault-if"));
    }
    return rule;
  }
  try {
    const RowFilter filter = ParseRowFilter(text);
    return {filter.column, filter.values, "", 0.0};
  } catch (const InputError&) {
    throw InputError(
        "expected COL=V1[,V2...] or COL>=X (or >, <=, <), found '" + EchoText(text) + "'",
        ErrorPlace::Parameter("--fault-if"));
  }
}

FaultRule FaultRuleOf(const ScoreCommandArgs& args) {
  const bool by_values = !args.label_column.empty() || !args.fault_values.empty();
  if (by_values == !args.fault_if.empty()) {
    throw InputError(
        "score: say what is faulty with --label-column COL --fault-values V1,V2 or with "
        "--fault-if COL>=X (one of them)");
  }
  if (!by_values) return ParseFaultRule(args.fault_if);
  if (args.label_column.empty() || args.fault_values.empty()) {
    throw InputError(
        "--label-column and --fault-values go together",
        ErrorPlace::Parameter(args.label_column.empty() ? "--label-column" : "--fault-values"));
  }
  return {args.label_column, args.fault_values, "", 0.0};
}

/// The per-execution table of --executions: each execution's stream, its position in the
/// stream (0-based, as first_fault and first_alarm count), whether it is faulty, its alarm and
/// its CUSUM.
std::string ExecutionRows(const ScoreInput& input, const std::string& stream_column) {
  std::string text = (stream_column.empty() ? std::string("stream") : CsvCell(stream_column)) +
                     ",position,faulty,alarm,cusum\n";
  std::map<std::string, long> next_position;
  for (std::size_t r = 0; r < input.alarm.size(); ++r) {
    const std::string stream = input.streams.empty() ? "" : input.streams[r];
    const double cusum = input.cusum(static_cast<Eigen::Index>(r));
    text += CsvCell(stream) + ',' + std::to_string(next_position[stream]++) + ',' +
            (input.faulty[r] ? "1," : "0,") + (input.alarm[r] ? "1," : "0,") +
            (std::isnan(cusum) ? std::string() : FormatNumber(cusum)) + '\n';
  }
  return text;
}

int RunScoreCommand(const ScoreCommandArgs& args) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  if (!args.executions.empty()) {
    std::vector<std::filesystem::path> taken = {args.input};
    for (const std::string* other : {&args.output, &args.summary}) {
      if (!other->empty()) taken.emplace_back(*other);
    }
    CheckOutputFile(args.executions, taken);
  }
  if (args.within < 0) throw InputError("expected >= 0", ErrorPlace::Parameter("--within"));
  const FaultRule rule = FaultRuleOf(args);
  const CsvTable table = ReadInputCsv(args.input, {}, args.delimiter);
  if (table.RowCount() == 0) throw InputError("no executions", ErrorPlace::File(args.input));
  const std::string statistic =
      !args.statistic_column.empty()
          ? args.statistic_column
          : (std::find(table.header.begin(), table.header.end(), "increment") != table.header.end()
                 ? "increment"
                 : "distance_to_reference");
  const std::size_t alarm_column = table.ColumnIndex("alarm");
  const std::size_t label_column = table.ColumnIndex(rule.column);
  std::vector<bool> faulty(table.RowCount()), alarm(table.RowCount());
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    alarm[r] = ParseAlarm(table, r, alarm_column);
    try {
      faulty[r] = rule.IsFaulty(table.Cell(r, label_column));
    } catch (const InputError& e) {
      throw InputError(e.message(), CellPlace(table, r, rule.column));
    }
  }
  ScoreInput input;
  if (!args.stream_column.empty())
    input.streams = table.TextColumn(table.ColumnIndex(args.stream_column));
  input.alarm = std::move(alarm);
  input.faulty = std::move(faulty);
  // A left-out execution (monitor --on-degenerate skip) has no figures: NaN, not in the ROC.
  input.cusum = table.NumericColumn(table.ColumnIndex("cusum"), MissingCells::kNaN);
  input.statistic = table.NumericColumn(table.ColumnIndex(statistic), MissingCells::kNaN);
  const ScoreReport report = ScoreExecutions(input, args.within);
  std::string text =
      (args.stream_column.empty() ? std::string("stream") : CsvCell(args.stream_column)) +
      ",executions,healthy,faulty,false_alarms,false_alarms_per_1000,first_fault,first_alarm,"
      "delay,detected_within,alarmed_by_first_fault\n";
  for (std::size_t s = 0; s < report.streams.size(); ++s) {
    text += StreamRow(report.streams[s], report.scores[s]);
  }
  WriteTextAtomically(args.output, text);
  if (!args.executions.empty())
    WriteTextAtomically(args.executions, ExecutionRows(input, args.stream_column));
  nlohmann::ordered_json summary;
  summary["command"] = "score";
  summary["input"] = args.input;
  summary["fault_rule"] = rule.Text();
  summary["within"] = args.within;
  summary["fleet"] = report.fleet;
  summary["auc"] = {{"cusum", report.auc["cusum"]},
                    {"statistic", statistic},
                    {"statistic_auc", report.auc["statistic_auc"]}};
  const nlohmann::ordered_json& fleet = summary["fleet"];
  ReportRun(args.summary, summary,
            "score: " + std::to_string(fleet["faulty_streams"].get<long>()) + " faulty streams, " +
                std::to_string(fleet["detected_within"].get<long>()) + " detected within " +
                std::to_string(args.within) +
                "; false alarms per 1000 "
                "healthy executions " +
                CsvCell(fleet["false_alarms_per_1000"]));
  return 0;
}

}  // namespace repmon::experiments
