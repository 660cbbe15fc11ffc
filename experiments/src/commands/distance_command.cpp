#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

int RunDistanceCommand(const DistanceCommandArgs& args) {
  const Eigen::VectorXd input = ReadNumericColumn(ReadCsv(args.input), args.column);
  const Eigen::VectorXd reference = ReadNumericColumn(ReadCsv(args.reference), args.column);
  monitor::DensityOptions density_options;
  monitor::Metric metric = monitor::Metric::kHellinger;
  try {
    density_options.bandwidth = monitor::ParseBandwidth(args.bandwidth);
    metric = monitor::ParseMetric(args.metric);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--") + e.what());
  }
  if (args.grid_size < 3) throw InputError("--grid-size: expected at least 3 points");
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = args.grid_size;
  std::vector<monitor::DensityEstimate> estimates;
  try {
    estimates = monitor::EstimateOnSharedGrid({input, reference}, density_options, grid_options);
  } catch (const std::invalid_argument& e) {
    throw InputError(args.input + " / " + args.reference + ": " + e.what());
  }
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
  std::cout << result.dump() << std::endl;
  return 0;
}

}  // namespace repmon::experiments
