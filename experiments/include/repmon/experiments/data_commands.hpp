#pragma once
// The commands that run the monitoring method on a user's own CSV data. Their arguments are
// typed: the program parses flags into these (enumerations and bandwidth rules included), so
// that a bad flag is answered before any file is read.

#include <optional>
#include <string>

#include "repmon/experiments/csv.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

struct DensityCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::string column;  ///< empty: the first numeric column
  monitor::BandwidthSpec bandwidth;
  long grid_size = monitor::kDefaultGridSize;
  std::optional<std::pair<double, double>> range;  ///< empty: covering the data
  monitor::DensityMethod method = monitor::DensityMethod::kBinned;
  std::string output;  ///< empty: standard output
};

struct DistanceCommandArgs {
  std::string input;
  std::string reference;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;  ///< of both files
  std::string column;
  monitor::Metric metric = monitor::Metric::kHellinger;
  monitor::BandwidthSpec bandwidth;
  long grid_size = monitor::kDefaultGridSize;
};

struct CusumCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::string column;
  std::optional<double> drift;
  std::optional<long> nominal;
  double kappa = 3.0;
  std::optional<double> threshold;
  std::optional<double> arl;  ///< needs nominal: the threshold designed from its increments
  monitor::ArlMethod arl_method = monitor::ArlMethod::kGamma;
  std::string output;
};

struct MonitorCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::string value_column;
  std::string group_column;
  std::string speed_column;
  std::optional<monitor::SechTanhWeighting> weighting;  ///< needs speed_column
  std::string weighting_file;  ///< a fit.json of `repmon weights`; needs speed_column
  long nominal = 5;            ///< executions whose increments set the drift
  double kappa = 3.0;
  std::optional<double> threshold;
  std::optional<double> arl;  ///< design the threshold for this in-control run length instead
  monitor::ArlMethod arl_method = monitor::ArlMethod::kGamma;
  monitor::BandwidthSpec bandwidth;
  long grid_size = monitor::kDefaultGridSize;
  monitor::Metric metric = monitor::Metric::kHellinger;
  std::string output;
};

/// Reads a command's input CSV keeping only `columns` (all when empty; with an empty name among
/// them, all too: the first numeric column is to be found); says on stderr which delimiter
/// kAuto found when it is not ','.
CsvTable ReadInputCsv(const std::string& path, std::vector<std::string> columns,
                      CsvDelimiter delimiter);

/// "LO:HI" with LO < HI, as --range takes it; InputError otherwise.
std::pair<double, double> ParseRange(const std::string& text);

/// Each writes its result and returns 0; bad input throws InputError.
int RunDensityCommand(const DensityCommandArgs& args);
int RunDistanceCommand(const DistanceCommandArgs& args);
int RunCusumCommand(const CusumCommandArgs& args);
int RunMonitorCommand(const MonitorCommandArgs& args);

}  // namespace repmon::experiments
