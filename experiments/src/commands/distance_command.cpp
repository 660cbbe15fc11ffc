#include <iostream>
#include <nlohmann/json.hpp>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

int RunDistanceCommand(const DistanceCommandArgs& args) {
  CheckOutputFile(args.output, {args.input, args.reference});
  const Eigen::VectorXd input = ReadValues(ReadInputCsv(args.input, {args.column}, args.delimiter),
                                           args.column, args.missing);
  const Eigen::VectorXd reference = ReadValues(
      ReadInputCsv(args.reference, {args.column}, args.delimiter), args.column, args.missing);
  monitor::DensityOptions density_options;
  density_options.bandwidth = args.bandwidth;
  const monitor::Metric metric = args.metric;
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = args.grid_size;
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
  if (args.format == DistanceFormat::kJson) {
    WriteTextAtomically(args.output, result.dump() + "\n");
    return 0;
  }
  std::string header, row;  // one CSV row with the same keys, in the same order
  for (const auto& [key, value] : result.items()) {
    if (!header.empty()) {
      header += ',';
      row += ',';
    }
    header += key;
    row += CsvCell(value);
  }
  WriteTextAtomically(args.output, header + "\n" + row + "\n");
  return 0;
}

}  // namespace repmon::experiments
