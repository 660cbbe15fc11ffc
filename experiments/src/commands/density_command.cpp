#include <charconv>
#include <sstream>
#include <stdexcept>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

std::pair<double, double> ParseRange(const std::string& text) {
  const auto colon = text.find(':');
  auto fail = [&]() { return InputError("expected LO:HI with LO < HI, found '" + text + "'"); };
  if (colon == std::string::npos) throw fail();
  double lo = 0.0;
  double hi = 0.0;
  const char* begin = text.data();
  auto [p1, e1] = std::from_chars(begin, begin + colon, lo);
  auto [p2, e2] = std::from_chars(begin + colon + 1, begin + text.size(), hi);
  if (e1 != std::errc() || e2 != std::errc() || p1 != begin + colon || p2 != begin + text.size() ||
      !(lo < hi)) {
    throw fail();
  }
  return {lo, hi};
}

int RunDensityCommand(const DensityCommandArgs& args) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  const CsvTable table = ReadInputCsv(args.input, {args.column}, args.delimiter);
  const Eigen::VectorXd samples = ReadValues(table, args.column, args.missing);
  monitor::DensityOptions density_options;
  density_options.bandwidth = args.bandwidth;
  density_options.method = args.method;
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = args.grid_size;
  grid_options.range = args.range;
  std::vector<monitor::DensityEstimate> estimates;
  try {
    estimates =
        monitor::EstimateOnSharedGrid(std::span(&samples, 1), density_options, grid_options);
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));
  }
  const auto& estimate = estimates.front();
  WarnIfGridTooCoarse(estimate.bandwidth / estimate.grid.Step(), estimate.grid);
  std::ostringstream out;
  out << "x,density\n";
  for (Eigen::Index i = 0; i < estimate.grid.size; ++i) {
    out << FormatNumber(estimate.grid.Point(i)) << ',' << FormatNumber(estimate.density(i)) << '\n';
  }
  WriteTextAtomically(args.output, out.str());
  nlohmann::ordered_json summary;
  summary["command"] = "density";
  summary["input"] = args.input;
  summary["column"] = table.header[table.ColumnOrFirstNumeric(args.column)];
  summary["samples"] = estimate.sample_count;
  summary["bandwidth"] = estimate.bandwidth;
  summary["bandwidth_rule"] = args.bandwidth.ToString();
  summary["delimiter"] = ToString(table.delimiter);
  summary["method"] = monitor::ToString(density_options.method);
  summary["grid"] = {
      {"size", estimate.grid.size}, {"lower", estimate.grid.lower}, {"upper", estimate.grid.upper}};
  ReportRun(args.summary, summary,
            "density: bandwidth " + FormatNumber(estimate.bandwidth) + ", " +
                std::to_string(estimate.sample_count) + " samples, " +
                monitor::ToString(density_options.method));
  return 0;
}

}  // namespace repmon::experiments
