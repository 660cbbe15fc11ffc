#pragma once
// The commands that run the monitoring method on a user's own CSV data.

#include <optional>
#include <string>

namespace repmon::experiments {

struct DensityCommandArgs {
  std::string input;
  std::string column;  ///< empty: the first numeric column
  std::string bandwidth = "normal";
  long grid_size = 1024;
  std::string range;  ///< "LO:HI"; empty: covering the data
  std::string method = "binned";
  std::string output;  ///< empty: standard output
};

struct DistanceCommandArgs {
  std::string input;
  std::string reference;
  std::string column;
  std::string metric = "hellinger";
  std::string bandwidth = "normal";
  long grid_size = 1024;
};

struct CusumCommandArgs {
  std::string input;
  std::string column;
  std::optional<double> drift;
  std::optional<long> nominal;
  double kappa = 3.0;
  std::optional<double> threshold;
  std::string output;
};

struct MonitorCommandArgs {
  std::string input;
  std::string value_column;
  std::string group_column;
  std::string speed_column;
  std::string weighting;  ///< "sech-tanh[:ALPHA,BETA]"; needs speed_column
  long nominal = 5;       ///< executions whose increments set the drift
  double kappa = 3.0;
  std::optional<double> threshold;
  std::string bandwidth = "normal";
  long grid_size = 1024;
  std::string metric = "hellinger";
  std::string output;
};

/// Each writes its result and returns 0; bad input throws InputError.
int RunDensityCommand(const DensityCommandArgs& args);
int RunDistanceCommand(const DistanceCommandArgs& args);
int RunCusumCommand(const CusumCommandArgs& args);
int RunMonitorCommand(const MonitorCommandArgs& args);

}  // namespace repmon::experiments
