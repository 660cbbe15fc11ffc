#pragma once
// `repmon run CONFIG.json [--out DIR] [--threads N] [--case K | --list-cases]`: one of the paper's
// studies from its config, or a sweep of one (a config with a "sweep" section, see sweep.hpp).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "repmon/experiments/study.hpp"

namespace repmon::experiments {

/// Which figures a results folder gets: a study's (scripts/plot_study.py) or a sweep's
/// (scripts/plot_sweep.py).
enum class FigureKind { kStudy, kSweep, kWeights };

/// Draws the figures of a finished results folder before it is moved into place. The library
/// never draws them itself (it runs no other program); the `repmon` program passes one that
/// runs the plotting scripts. A failure to draw must not throw: the results are complete.
using FigureHook = std::function<void(const std::filesystem::path& folder, FigureKind kind)>;

struct RunCommandArgs {
  std::string config;
  std::string out;                 ///< default: results/<config name without .json>
  int threads = 0;                 ///< 0: all cores
  std::optional<long> case_index;  ///< sweeps: run only this case
  bool list_cases = false;         ///< sweeps: print the plan and stop
  bool quiet = false;              ///< no progress lines on stderr
  /// What a study (each sweep case) may keep of its executions [bytes] (StudyEnvironment).
  double memory_limit_bytes = kDefaultStudyMemoryBytes;
  FigureHook draw_figures;  ///< empty: tables only
};

/// Exit code of a sweep that finished with failed cases (their messages are in cases.csv).
inline constexpr int kCasesFailedExit = 3;

/// Runs the study or sweep the config names and writes its folder; bad input throws InputError,
/// a failed execution SolverError, SIGINT/SIGTERM Interrupted (a sweep returns 128 + the signal
/// instead, its finished cases kept for resuming). Returns 0, or kCasesFailedExit.
int RunStudyCommand(const RunCommandArgs& args);

/// The same for a config already parsed; `config_path` names it in messages and outputs, and its
/// folder is where relative task paths start (the file need not exist).
int RunConfig(const RunCommandArgs& args, const nlohmann::json& json,
              const std::filesystem::path& config_path);

}  // namespace repmon::experiments
