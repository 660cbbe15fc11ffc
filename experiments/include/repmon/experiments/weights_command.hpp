#pragma once
// `repmon weights`: discriminant weights and the sech-tanh fit from a user's labelled log.

#include <string>
#include <utility>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/run_command.hpp"
#include "repmon/experiments/weights_fit.hpp"

namespace repmon::experiments {

struct WeightsCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  std::string value_column;
  std::string speed_column;
  std::string group_column;
  std::string class_column;
  /// The class column's value of the faulty executions; empty: the column holds 0 (fault-free)
  /// and 1 (faulty).
  std::string fault_class;
  WeightsFitOptions options;  ///< its speed range comes from speed_range
  std::pair<double, double> speed_range{monitor::WorstCaseOptions{}.speed_min,
                                        monitor::WorstCaseOptions{}.speed_max};
  std::string output_dir;
  FigureHook draw_figures;  ///< empty: tables only
};

/// Writes OUTPUT_DIR/weights.csv and fit.json (whole or not at all). Bad input: InputError; a
/// fit that does not converge: both files are written, then SolverError with Ceres' message.
int RunWeightsCommand(const WeightsCommandArgs& args);

/// The fitted weighting in a fit.json written by `repmon weights`, for `monitor
/// --weighting-file`; InputError naming the file for anything else or an unconverged fit.
monitor::SechTanhWeighting ReadFittedWeighting(const std::string& path);

}  // namespace repmon::experiments
