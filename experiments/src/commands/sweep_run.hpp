#pragma once
// `repmon run` on a config with a "sweep" section (see repmon/experiments/sweep.hpp): private to
// run_command.cpp.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "repmon/experiments/run_command.hpp"

namespace repmon::experiments {

int RunSweepCommand(const RunCommandArgs& args, const nlohmann::json& config,
                    const std::filesystem::path& config_path);

}  // namespace repmon::experiments
