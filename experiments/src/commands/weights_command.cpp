#include "repmon/experiments/weights_command.hpp"

#include <nlohmann/json.hpp>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/execution_rows.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/experiments/output_dir.hpp"

namespace repmon::experiments {
namespace {

// Whether each row's class is the faulty one: the column holds 0/1, or `fault_class` and one
// other value.
std::vector<bool> FaultyRows(const CsvTable& table, const WeightsCommandArgs& args) {
  const std::vector<std::string> cells = table.TextColumn(table.ColumnIndex(args.class_column));
  std::vector<bool> faulty(cells.size());
  std::string healthy;  // the one other value, with --fault-class
  for (std::size_t r = 0; r < cells.size(); ++r) {
    const std::string& cell = cells[r];
    if (args.fault_class.empty()) {
      if (cell != "0" && cell != "1") {
        throw InputError("class column '" + args.class_column + "': expected 0 or 1, found '" +
                             cell + "' (name the faulty class with --fault-class)",
                         table.PlaceOf(r));
      }
      faulty[r] = cell == "1";
      continue;
    }
    faulty[r] = cell == args.fault_class;
    if (faulty[r]) continue;
    if (healthy.empty()) healthy = cell;
    if (cell != healthy) {
      throw InputError("class column '" + args.class_column + "' has a third value '" + cell +
                           "' besides '" + args.fault_class + "' and '" + healthy + "'",
                       table.PlaceOf(r));
    }
  }
  return faulty;
}

LabelledRuns ReadLabelledRuns(const WeightsCommandArgs& args) {
  const CsvTable table = ReadInputCsv(
      args.input, {args.value_column, args.speed_column, args.group_column, args.class_column},
      args.delimiter);
  const Eigen::VectorXd value = table.NumericColumn(table.ColumnIndex(args.value_column));
  const Eigen::VectorXd speed = table.NumericColumn(table.ColumnIndex(args.speed_column));
  const std::vector<bool> faulty = FaultyRows(table, args);
  const std::size_t group_column = table.ColumnIndex(args.group_column);
  const ExecutionRows executions = GroupRows(
      table.RowCount(), [&](std::size_t row) { return table.Cell(row, group_column); },
      [&](std::size_t row) { return table.PlaceOf(row); });
  LabelledRuns runs;
  runs.labels = executions.labels;
  runs.value = executions.Split(value);
  runs.speed = executions.Split(speed);
  for (std::size_t r = 0; r < runs.labels.size(); ++r) {
    const auto first = static_cast<std::size_t>(executions.first_row[r]);
    runs.faulty.push_back(faulty[first]);
    for (std::size_t row = first; row < first + static_cast<std::size_t>(executions.row_count[r]);
         ++row) {
      if (faulty[row] != faulty[first]) {
        throw InputError("execution '" + runs.labels[r] + "' changes class in column '" +
                             args.class_column + "'",
                         table.PlaceOf(row));
      }
    }
  }
  return runs;
}

std::string Cell(double value) {
  return std::isfinite(value) ? FormatNumber(value) : "";
}

std::string WeightsTable(const WeightsFit& f) {
  std::string out =
      "bin_center,samples,mean_difference,total_variance,weight,scaled_weight,fitted_weight,"
      "samples_fault_free,samples_faulty,mean_fault_free,mean_faulty,variance_fault_free,"
      "variance_faulty\n";
  const bool binned = f.statistics == WeightStatistics::kBinned;
  for (Eigen::Index b = 0; b < f.bin_center.size(); ++b) {
    const double difference =
        binned ? f.binned.mean[1](b) - f.binned.mean[0](b) : f.envelope.mean_difference(b);
    const double total =
        binned ? f.binned.variance[1](b) + f.binned.variance[0](b) : f.envelope.total_variance(b);
    out += Cell(f.bin_center(b)) + ',' + std::to_string(f.samples(b)) + ',' + Cell(difference) +
           ',' + Cell(total) + ',' + Cell(f.weight(b)) + ',' + Cell(f.scaled(b)) + ',' +
           Cell(f.fit.weighting(f.bin_center(b)));
    if (binned) {
      out += ',' + std::to_string(f.binned.count[0](b)) + ',' +
             std::to_string(f.binned.count[1](b)) + ',' + Cell(f.binned.mean[0](b)) + ',' +
             Cell(f.binned.mean[1](b)) + ',' + Cell(f.binned.variance[0](b)) + ',' +
             Cell(f.binned.variance[1](b));
    } else {
      out += ",,,,,,";
    }
    out += '\n';
  }
  return out;
}

nlohmann::ordered_json Skipped(const WeightsFit& f, const WeightsFitOptions& o) {
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  const std::string minimum = std::to_string(o.bins.min_samples_per_bin);
  for (Eigen::Index b = 0; b < f.bin_center.size(); ++b) {
    if (std::isfinite(f.weight(b))) continue;
    std::string reason;
    if (f.statistics == WeightStatistics::kBinned) {
      reason = std::to_string(f.binned.count[0](b)) + " fault-free and " +
               std::to_string(f.binned.count[1](b)) + " faulty samples; each class needs " +
               minimum;
    } else {
      reason = std::to_string(f.samples(b)) + " synchronised samples; the bin needs " + minimum;
    }
    skipped.push_back({{"bin_center", f.bin_center(b)}, {"reason", reason}});
  }
  return skipped;
}

nlohmann::ordered_json FitJson(const WeightsFit& f, const WeightsCommandArgs& args,
                               const WeightsFitOptions& o) {
  nlohmann::ordered_json j = {{"weighting", "sech-tanh"}};
  j.update(SechTanhFitJson(f.fit));
  j["statistics"] = StatisticsName(f.statistics);
  j["criterion"] = CriterionName(o.criterion);
  j["runs"] = {{"fault_free", f.runs[0]}, {"faulty", f.runs[1]}};
  j["bins"] = {{"count", o.bins.bins},
               {"speed_range", {o.bins.speed_min, o.bins.speed_max}},
               {"min_samples_per_bin", o.bins.min_samples_per_bin}};
  j["skipped_bins"] = Skipped(f, o);
  j["input"] = args.input;
  j["value_column"] = args.value_column;
  j["speed_column"] = args.speed_column;
  return j;
}

}  // namespace

int RunWeightsCommand(const WeightsCommandArgs& args) {
  WeightsFitOptions options = args.options;
  options.bins.speed_min = args.speed_range.first;
  options.bins.speed_max = args.speed_range.second;
  const LabelledRuns runs = ReadLabelledRuns(args);
  const WeightsFit fit = FitWeights(runs, options, args.input);
  StagedOutputDir out(args.output_dir);
  WriteTextAtomically(out / "weights.csv", WeightsTable(fit));
  WriteTextAtomically(out / "fit.json", FitJson(fit, args, options).dump(2) + "\n");
  if (args.draw_figures && fit.fit.converged) args.draw_figures(out.path(), FigureKind::kWeights);
  out.Commit();
  if (!fit.fit.converged) {
    throw SolverError("the sech-tanh fit did not converge (" + fit.fit.termination + ": " +
                      fit.fit.message + "); the per-bin weights are in " + args.output_dir +
                      "/weights.csv");
  }
  return 0;
}

monitor::SechTanhWeighting ReadFittedWeighting(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  const ErrorPlace place = ErrorPlace::File(path);
  if (!j.is_object() || j.value("weighting", "") != "sech-tanh") {
    throw InputError(
        "expected a fit.json written by `repmon weights` (\"weighting\": "
        "\"sech-tanh\")",
        place);
  }
  if (!j.value("converged", false)) {
    throw InputError("the fit in it did not converge; its weighting is not used", place);
  }
  monitor::SechTanhWeighting w;
  for (auto [key, target] :
       {std::pair{"alpha", &w.alpha}, {"beta", &w.beta}, {"amplitude", &w.amplitude}}) {
    if (!j.contains(key) || !j[key].is_number()) {
      throw InputError(std::string("\"") + key + "\" must be a number", place);
    }
    *target = j[key].get<double>();
  }
  std::string why;
  if (!w.IsValid(&why)) throw InputError(why, place);
  return w;
}

}  // namespace repmon::experiments
