#include <iostream>
#include <nlohmann/json.hpp>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

namespace {

void WriteResult(const DistanceCommandArgs& args, const nlohmann::ordered_json& result) {
  if (args.format == DistanceFormat::kJson) {
    WriteTextAtomically(args.output, result.dump() + "\n");
    return;
  }
  std::string header, row;  // one CSV row with the same keys, in the same order
  for (const auto& [key, value] : result.items()) {
    if (!header.empty()) {
      header += ',';
      row += ',';
    }
    header += key;
    row += CsvCell(value.is_array() ? nlohmann::json(value.dump()) : nlohmann::json(value));
  }
  WriteTextAtomically(args.output, header + "\n" + row + "\n");
}

/// `--column a,b`: between the 2-D estimates of the pairs on one grid covering both files.
int RunDistance2D(const DistanceCommandArgs& args, const std::string& x_column,
                  const std::string& y_column) {
  CheckTwoColumnFlags(args.bandwidth, args.grid_size);
  if (const std::string why = monitor::WhyNot2DMetric(args.metric); !why.empty()) {
    throw InputError(why, ErrorPlace::Parameter("--metric"));
  }
  auto read = [&](const std::string& path) {
    const auto [x, y] = ReadValuePairs(ReadInputCsv(path, {x_column, y_column}, args.delimiter),
                                       x_column, y_column, args.missing);
    return monitor::PairedSamples{x, y};
  };
  const std::vector<monitor::PairedSamples> sets = {read(args.input), read(args.reference)};
  std::vector<monitor::DensityEstimate2D> estimates;
  try {
    estimates = monitor::EstimateOnSharedGrid2D(
        sets, {}, args.grid_size.value_or(monitor::kDefaultGrid2DSize));
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input + " / " + args.reference));
  }
  const monitor::Grid2D& grid = estimates[0].grid;
  nlohmann::ordered_json result;
  result["metric"] = monitor::ToString(args.metric);
  result["value"] = monitor::Distance2D(estimates[0], estimates[1], args.metric);
  result["columns"] = {x_column, y_column};
  result["bandwidths_input"] = {estimates[0].bandwidth.x, estimates[0].bandwidth.y};
  result["bandwidths_reference"] = {estimates[1].bandwidth.x, estimates[1].bandwidth.y};
  result["grid_size"] = {grid.x.size, grid.y.size};
  result["grid_lower"] = {grid.x.lower, grid.y.lower};
  result["grid_upper"] = {grid.x.upper, grid.y.upper};
  result["samples_input"] = estimates[0].sample_count;
  result["samples_reference"] = estimates[1].sample_count;
  WriteResult(args, result);
  return 0;
}

}  // namespace

int RunDistanceCommand(const DistanceCommandArgs& args) {
  CheckOutputFile(args.output, {args.input, args.reference});
  if (const auto columns = TwoColumns(args.column, "--column")) {
    return RunDistance2D(args, columns->first, columns->second);
  }
  const Eigen::VectorXd input = ReadValues(ReadInputCsv(args.input, {args.column}, args.delimiter),
                                           args.column, args.missing);
  const Eigen::VectorXd reference = ReadValues(
      ReadInputCsv(args.reference, {args.column}, args.delimiter), args.column, args.missing);
  monitor::DensityOptions density_options;
  density_options.bandwidth = args.bandwidth;
  const monitor::Metric metric = args.metric;
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = args.grid_size.value_or(monitor::kDefaultGridSize);
  std::vector<monitor::DensityEstimate> estimates;
  try {
    const std::vector<Eigen::VectorXd> sample_sets = {input, reference};
    estimates = monitor::EstimateOnSharedGrid(sample_sets, density_options, grid_options);
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input + " / " + args.reference));
  }
  WarnIfGridTooCoarse(monitor::NarrowestBandwidthInSteps(estimates), estimates[0].grid);
  nlohmann::ordered_json result;
  result["metric"] = monitor::ToString(metric);
  result["value"] = monitor::Distance(estimates[0], estimates[1], metric);
  result["bandwidth_input"] = estimates[0].bandwidth;
  result["bandwidth_reference"] = estimates[1].bandwidth;
  result["grid_size"] = estimates[0].grid.size;
  result["grid_lower"] = estimates[0].grid.lower;
  result["grid_upper"] = estimates[0].grid.upper;
  result["samples_input"] = estimates[0].sample_count;
  result["samples_reference"] = estimates[1].sample_count;
  WriteResult(args, result);
  return 0;
}

}  // namespace repmon::experiments
