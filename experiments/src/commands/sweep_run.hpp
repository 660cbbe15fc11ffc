#pragma once
// `repmon run` on a config with a "sweep" section (see repmon/experiments/sweep.hpp): private to
// run_command.cpp.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "repmon/experiments/run_command.hpp"

namespace repmon::experiments {

/// Exit code of a sweep that finished with failed cases (their messages are in cases.csv).
constexpr int kCasesFailedExit = 3;

int RunSweepCommand(const RunCommandArgs& args, const nlohmann::json& config,
                    const std::filesystem::path& config_path);

/// Renders the study's figures into `folder` (scripts/plot_study.py or plot_sweep.py); a missing
/// interpreter or a plotting failure leaves the results intact and says so.
void MakeFigures(const std::filesystem::path& folder, const std::string& script_name);

}  // namespace repmon::experiments
