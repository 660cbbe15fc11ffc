// What the data commands share around their work: reading the input CSV, and saying the run's
// parameters (a summary file, or one line on stderr).

#include <cmath>
#include <iostream>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

CsvTable ReadInputCsv(const std::string& path, std::vector<std::string> columns,
                      CsvDelimiter delimiter) {
  for (const std::string& name : columns) {
    if (name.empty()) columns.clear();
  }
  CsvTable table = ReadCsv(path, CsvReadOptions{std::move(columns), delimiter});
  if (delimiter == CsvDelimiter::kAuto && table.delimiter != CsvDelimiter::kComma) {
    std::cerr << "repmon: note: " << path << ": cells separated by '" << ToString(table.delimiter)
              << "' (detected; --delimiter sets it)" << std::endl;
  }
  return table;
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

std::string ThresholdNote(const std::optional<double>& threshold, const std::optional<double>& arl,
                          monitor::ArlMethod method) {
  if (!threshold) return ", no threshold (no alarms)";
  std::string note = ", threshold " + FormatNumber(*threshold);
  if (arl)
    note += " designed for ARL " + FormatNumber(*arl) + " (" + monitor::ToString(method) + ")";
  return note;
}

void WarnIfGridTooCoarse(double narrowest_bandwidth_in_steps, const monitor::Grid& grid) {
  if (narrowest_bandwidth_in_steps >= monitor::kMinStepsPerBandwidth) return;
  std::cerr << "repmon: warning: the narrowest bandwidth spans "
            << FormatNumber(std::round(narrowest_bandwidth_in_steps * 100.0) / 100.0)
            << " grid steps (" << grid.size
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
