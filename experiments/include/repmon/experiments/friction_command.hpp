#pragma once
// `repmon friction`: the friction model's curves over speed for grids of wear, temperature and
// load, as CSV, to inspect a calibration (the paper's Fig. 1).

#include <string>

namespace repmon::experiments {

struct FrictionCommandArgs {
  std::string config;  ///< optional `repmon simulate` config; its plant section is used
  int joint = 1;
  std::string output;  ///< empty: standard output
};

int RunFrictionCommand(const FrictionCommandArgs& args);

}  // namespace repmon::experiments
