#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::experiments {

namespace {

/// "A<separator>B", the whole text two numbers as from_chars reads them; nullopt otherwise.
std::optional<std::pair<double, double>> TwoNumbers(const std::string& text, char separator) {
  const auto at = text.find(separator);
  if (at == std::string::npos) return std::nullopt;
  std::pair<double, double> numbers{0.0, 0.0};
  const char* begin = text.data();
  const auto [p1, e1] = std::from_chars(begin, begin + at, numbers.first);
  const auto [p2, e2] = std::from_chars(begin + at + 1, begin + text.size(), numbers.second);
  if (e1 != std::errc() || e2 != std::errc() || p1 != begin + at || p2 != begin + text.size()) {
    return std::nullopt;
  }
  return numbers;
}

}  // namespace

std::pair<double, double> ParseRange(const std::string& text) {
  const auto range = TwoNumbers(text, ':');
  if (!range || !(range->first < range->second)) {
    throw InputError("expected LO:HI with LO < HI, found '" + text + "'");
  }
  return *range;
}

monitor::Bandwidth2D ParseBandwidthPair(const std::string& text) {
  const auto h = TwoNumbers(text, ',');
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!h || !positive(h->first) || !positive(h->second)) {
    throw InputError("expected two positive bandwidths HX,HY, found '" + EchoText(text) + "'");
  }
  return {h->first, h->second};
}

std::optional<std::pair<std::string, std::string>> TwoColumns(const std::string& columns,
                                                              const std::string& flag) {
  const auto comma = columns.find(',');
  if (comma == std::string::npos) return std::nullopt;
  std::pair<std::string, std::string> names{columns.substr(0, comma), columns.substr(comma + 1)};
  if (names.first.empty() || names.second.empty() || names.second.find(',') != std::string::npos) {
    throw InputError("expected one column or two, a,b; found '" + EchoText(columns) + "'",
                     ErrorPlace::Parameter(flag));
  }
  return names;
}

void CheckTwoColumnFlags(const monitor::BandwidthSpec& bandwidth,
                         const std::optional<long>& grid_size) {
  if (grid_size == monitor::kAutoGridSize) {
    throw InputError("auto is for one column; give the points per axis",
                     ErrorPlace::Parameter("--grid-size"));
  }
  if (bandwidth.rule != monitor::BandwidthRule::kNormal) {
    throw InputError("two columns take the normal reference rule (Scott's, per axis)",
                     ErrorPlace::Parameter("--bandwidth"));
  }
}

namespace {

/// The flags that mean nothing for the other dimension are refused, naming the flag.
void CheckFlagsOfDimension(const DensityCommandArgs& args, bool two_columns) {
  if (!two_columns) {
    if (args.bandwidths) {
      throw InputError("two bandwidths need two columns (--column a,b); use --bandwidth",
                       ErrorPlace::Parameter("--bandwidths"));
    }
    return;
  }
  if (args.range) {
    throw InputError("a range is for one column; a 2-D grid covers the data",
                     ErrorPlace::Parameter("--range"));
  }
  CheckTwoColumnFlags(args.bandwidth, args.grid_size);
}

/// `--column a,b`: the 2-D estimate of the pairs, written as x,y,density (x outer).
int RunDensity2D(const DensityCommandArgs& args, const std::string& x_column,
                 const std::string& y_column) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  const CsvTable table = ReadInputCsv(args.input, {x_column, y_column}, args.delimiter);
  const auto [x, y] = ReadValuePairs(table, x_column, y_column, args.missing);
  monitor::Density2DOptions options;
  options.method = args.method;
  monitor::DensityEstimate2D estimate;
  try {
    options.bandwidth = args.bandwidths ? *args.bandwidths : monitor::ScottBandwidth2D(x, y);
    const monitor::Grid2D grid = monitor::CoveringGrid2D(
        x, y, *options.bandwidth, args.grid_size.value_or(monitor::kDefaultGrid2DSize));
    estimate = monitor::EstimateDensity2D(x, y, grid, options);
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));
  }
  const monitor::Grid2D& grid = estimate.grid;
  std::string out = "x,y,density\n";
  for (Eigen::Index i = 0; i < grid.x.size; ++i) {
    const std::string xi = FormatNumber(grid.x.Point(i)) + ',';
    for (Eigen::Index j = 0; j < grid.y.size; ++j) {
      out.append(xi).append(FormatNumber(grid.y.Point(j))).append(",");
      out.append(FormatNumber(estimate.density(i, j))).append("\n");
    }
  }
  WriteTextAtomically(args.output, out);
  auto axis = [](const monitor::Grid& g) {
    return nlohmann::ordered_json{{"size", g.size}, {"lower", g.lower}, {"upper", g.upper}};
  };
  nlohmann::ordered_json summary;
  summary["command"] = "density";
  summary["input"] = args.input;
  summary["columns"] = {x_column, y_column};
  summary["samples"] = estimate.sample_count;
  summary["bandwidths"] = {estimate.bandwidth.x, estimate.bandwidth.y};
  summary["bandwidth_rule"] = args.bandwidths ? "fixed" : "normal reference (Scott), per axis";
  summary["delimiter"] = ToString(table.delimiter);
  summary["method"] = monitor::ToString(options.method);
  summary["grid"] = {{"x", axis(grid.x)}, {"y", axis(grid.y)}};
  ReportRun(args.summary, summary,
            "density: bandwidths " + FormatNumber(estimate.bandwidth.x) + ", " +
                FormatNumber(estimate.bandwidth.y) + ", " + std::to_string(estimate.sample_count) +
                " pairs, " + monitor::ToString(options.method));
  return 0;
}

}  // namespace

int RunDensityCommand(const DensityCommandArgs& args) {
  const auto columns = TwoColumns(args.column, "--column");
  CheckFlagsOfDimension(args, columns.has_value());
  if (columns) return RunDensity2D(args, columns->first, columns->second);
  CheckOutputFiles(args.output, args.summary, {args.input});
  const CsvTable table = ReadInputCsv(args.input, {args.column}, args.delimiter);
  const Eigen::VectorXd samples = ReadValues(table, args.column, args.missing);
  monitor::DensityOptions density_options;
  density_options.bandwidth = args.bandwidth;
  density_options.method = args.method;
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = args.grid_size.value_or(monitor::kDefaultGridSize);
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
