// What the data commands share around their work: reading the input CSV, and saying the run's
// parameters (a summary file, or one line on stderr).

#include <cmath>
#include <iostream>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/table_input.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

CsvTable ReadInputCsv(const std::string& path, std::vector<std::string> columns,
                      CsvDelimiter delimiter) {
  for (const std::string& name : columns) {
    if (name.empty()) columns.clear();
  }
  CsvTable table = ReadTable(path, CsvReadOptions{std::move(columns), delimiter});
  NoteDetectedDelimiter(path, delimiter, table.delimiter);
  return table;
}

void NoteDetectedDelimiter(const std::string& path, CsvDelimiter asked, CsvDelimiter found) {
  if (asked == CsvDelimiter::kAuto && found != CsvDelimiter::kComma) {
    std::cerr << "repmon: note: " << path << ": cells separated by '" << ToString(found)
              << "' (detected; --delimiter sets it)" << std::endl;
  }
}

Eigen::VectorXd ReadValues(const CsvTable& table, const std::string& column, MissingCells missing) {
  const Eigen::VectorXd all = table.NumericColumn(table.ColumnOrFirstNumeric(column), missing);
  std::vector<Eigen::Index> present;
  for (Eigen::Index i = 0; i < all.size(); ++i) {
    if (!std::isnan(all(i))) present.push_back(i);
  }
  if (present.empty()) throw InputError(table.source + ": every value is missing");
  return all(present);
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> ReadValuePairs(const CsvTable& table,
                                                           const std::string& x,
                                                           const std::string& y,
                                                           MissingCells missing) {
  const Eigen::VectorXd all_x = table.NumericColumn(table.ColumnIndex(x), missing);
  const Eigen::VectorXd all_y = table.NumericColumn(table.ColumnIndex(y), missing);
  std::vector<Eigen::Index> present;
  for (Eigen::Index i = 0; i < all_x.size(); ++i) {
    if (!std::isnan(all_x(i)) && !std::isnan(all_y(i))) present.push_back(i);
  }
  if (present.empty()) throw InputError(table.source + ": no row has both values");
  return {all_x(present), all_y(present)};
}

void CheckOutputFiles(const std::string& output, const std::string& summary,
                      const std::vector<std::filesystem::path>& inputs) {
  CheckOutputFile(output, inputs);
  std::vector<std::filesystem::path> taken = inputs;
  if (!output.empty()) taken.emplace_back(output);
  CheckOutputFile(summary, taken);
  if (!output.empty() && !summary.empty() &&
      std::filesystem::weakly_canonical(output) == std::filesystem::weakly_canonical(summary)) {
    throw InputError("is also the --output; name another file", ErrorPlace::Parameter("--summary"));
  }
}

void AddThreshold(nlohmann::ordered_json& summary, const std::optional<double>& threshold,
                  const std::optional<double>& arl, monitor::ArlMethod method) {
  summary["threshold"] = threshold ? nlohmann::ordered_json(*threshold) : nullptr;
  summary["threshold_design"] =
      arl ? nlohmann::ordered_json{{"arl", *arl}, {"method", monitor::ToString(method)}}
          : nlohmann::ordered_json(nullptr);
}

namespace {

nlohmann::ordered_json DiagnosticsJson(const std::optional<monitor::CommissioningDiagnostics>& d) {
  if (!d) return nullptr;  // too few nominal increments to judge
  return {{"increments", d->values},
          {"lag1_autocorrelation", std::isfinite(d->lag1_autocorrelation)
                                       ? nlohmann::ordered_json(d->lag1_autocorrelation)
                                       : nlohmann::ordered_json(nullptr)},
          {"trend_tau", d->trend_tau},
          {"trend_p_value", d->trend_p_value},
          {"trend_slope", d->trend_slope},
          {"trend_slope_interval", {d->trend_slope_low, d->trend_slope_high}},
          {"trends", d->Trends()}};
}

nlohmann::ordered_json SimulatedJson(const monitor::SimulatedDesign& d) {
  return {{"threshold", d.threshold},
          {"arl_at_threshold", d.average_run_length},
          {"standard_error", d.standard_error},
          {"threshold_interval", {d.threshold_low, d.threshold_high}},
          {"paths", d.paths},
          {"increments_simulated", d.steps}};
}

}  // namespace

void AddThresholdReport(nlohmann::ordered_json& summary, const monitor::ThresholdReport& report,
                        const std::vector<std::string>& task_names) {
  nlohmann::ordered_json& design = summary["threshold_design"];
  if (report.simulated) design["simulation"] = SimulatedJson(*report.simulated);
  if (report.guaranteed) {
    const monitor::GuaranteedDesign& g = *report.guaranteed;
    design["guarantee"] = {{"coverage", report.guarantee.coverage},
                           {"tolerance", report.guarantee.tolerance},
                           {"bootstrap_replicates", g.replicates},
                           {"bootstrap_paths", report.guarantee.bootstrap_paths},
                           {"unadjusted_threshold", g.unadjusted.threshold},
                           {"adjusted_threshold", g.threshold},
                           {"log_threshold_error_quantiles",
                            {{"q10", g.delta_q10}, {"q50", g.delta_q50}, {"q90", g.delta_q90}}},
                           {"log_threshold_shift", -g.delta_used},
                           // JSON writes an infinite CARL (the CUSUM never reaches h) as null.
                           {"bootstrap_carl_quantiles",
                            {{"q10", g.carl_q10}, {"q50", g.carl_q50}, {"q90", g.carl_q90}}},
                           {"bootstrap_share_reaching", g.share_reaching}};
  }
  nlohmann::ordered_json per_task = nlohmann::ordered_json::array();
  bool trends = false;
  for (std::size_t t = 0; t < report.diagnostics.size(); ++t) {
    nlohmann::ordered_json entry = DiagnosticsJson(report.diagnostics[t]);
    if (!entry.is_null()) entry["task"] = t < task_names.size() ? task_names[t] : "";
    per_task.push_back(std::move(entry));
    trends = trends || (report.diagnostics[t] && report.diagnostics[t]->Trends());
  }
  design["commissioning_diagnostics"] = std::move(per_task);
  if (!report.exchangeability.empty()) {
    nlohmann::ordered_json exchangeable = nlohmann::ordered_json::array();
    for (std::size_t t = 0; t < report.exchangeability.size(); ++t) {
      nlohmann::ordered_json entry = DiagnosticsJson(report.exchangeability[t]);
      if (!entry.is_null()) {
        entry.erase("increments");
        entry["task"] = t < task_names.size() ? task_names[t] : "";
      }
      exchangeable.push_back(std::move(entry));
    }
    // Distances of the nominal executions to the first, in order: a trend says they are not
    // exchangeable, which the resampled design assumes.
    design["distance_to_first_diagnostics"] = std::move(exchangeable);
  }
  // Per task, how far from an execution its resampled successor may lie (0: anywhere).
  if (!report.neighbours.empty()) design["neighbours"] = report.neighbours;
  // A statistic that trends has no in-control run length for the threshold to keep.
  design["in_control_arl_defined"] = !trends;
}

void WarnIfCommissioningTrends(const monitor::ThresholdReport& report,
                               const std::vector<std::string>& task_names, std::ostream& out) {
  auto of_task = [&](std::size_t t) {
    return t < task_names.size() && !task_names[t].empty() ? " of task '" + task_names[t] + "'"
                                                           : std::string();
  };
  for (std::size_t t = 0; t < report.diagnostics.size(); ++t) {
    if (!report.diagnostics[t] || !report.diagnostics[t]->Trends()) continue;
    out << "repmon: warning: " << report.diagnostics[t]->Warning("the increment" + of_task(t))
        << '\n';
  }
  for (std::size_t t = 0; t < report.exchangeability.size(); ++t) {
    const auto& d = report.exchangeability[t];
    if (!d || !d->Trends()) continue;
    const long neighbours = t < report.neighbours.size() ? report.neighbours[t] : 0;
    out << "repmon: warning: the nominal executions" << of_task(t)
        << " drift apart over the commissioning (their distance to the first trends, "
           "Mann-Kendall p = "
        << FormatNumber(d->trend_p_value) << "): they are not exchangeable; "
        << (neighbours > 0
                ? "the design resampled each successor within " + std::to_string(neighbours) +
                      (neighbours == 1 ? " execution" : " executions")
                : std::string("the design took them as exchangeable, so the "
                              "threshold may come out too large"))
        << "; commissioning on a stable stretch (--skip the warm-up) is safer\n";
  }
}

std::string ThresholdNote(const std::optional<double>& threshold, const std::optional<double>& arl,
                          monitor::ArlMethod method) {
  if (!threshold) return ", no threshold (no alarms)";
  std::string note = ", threshold " + FormatNumber(*threshold);
  if (arl)
    note += " designed for ARL " + FormatNumber(*arl) + " (" + monitor::ToString(method) + ")";
  return note;
}

void WarnIfGridTooCoarse(double narrowest_bandwidth_in_steps, const monitor::Grid& grid,
                         std::ostream& out) {
  if (narrowest_bandwidth_in_steps >= monitor::kMinStepsPerBandwidth) return;
  out << "repmon: warning: the narrowest bandwidth spans "
      << FormatNumber(std::round(narrowest_bandwidth_in_steps * 100.0) / 100.0) << " grid steps ("
      << grid.size
      << " points), so the results depend on the grid; --grid-size auto picks one fine "
         "enough"
      << std::endl;
}

void ReportRun(const std::string& summary_path, const nlohmann::ordered_json& summary,
               const std::string& note) {
  if (!summary_path.empty()) {
    WriteTextAtomically(summary_path, summary.dump(2) + "\n");
  } else {
    std::cerr << "repmon: " << note << " (--summary FILE.json keeps these)" << std::endl;
  }
}

}  // namespace repmon::experiments
