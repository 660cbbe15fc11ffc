#pragma once
// `repmon run CONFIG.json [--out DIR] [--threads N]`: one of the paper's studies from its config.

#include <string>

namespace repmon::experiments {

struct RunCommandArgs {
  std::string config;
  std::string out;  ///< default: results/<config name without .json>
  int threads = 0;  ///< 0: all cores
};

/// Runs the study the config names and writes its folder; bad input throws InputError.
int RunStudyCommand(const RunCommandArgs& args);

}  // namespace repmon::experiments
