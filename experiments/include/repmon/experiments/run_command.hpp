#pragma once
// `repmon run CONFIG.json [--out DIR] [--threads N] [--case K | --list-cases]`: one of the paper's
// studies from its config, or a sweep of one (a config with a "sweep" section, see sweep.hpp).

#include <string>

namespace repmon::experiments {

struct RunCommandArgs {
  std::string config;
  std::string out;          ///< default: results/<config name without .json>
  int threads = 0;          ///< 0: all cores
  long case_index = -1;     ///< sweeps: run only this case (-1: all)
  bool list_cases = false;  ///< sweeps: print the plan and stop
  bool figures = true;      ///< draw the PNG figures (scripts/, matplotlib)
};

/// Runs the study or sweep the config names and writes its folder; bad input throws InputError,
/// SIGINT/SIGTERM throw Interrupted (a sweep returns 128 + the signal instead, its finished
/// cases kept for resuming). Returns 0, or 3 when cases of a sweep failed.
int RunStudyCommand(const RunCommandArgs& args);

}  // namespace repmon::experiments
