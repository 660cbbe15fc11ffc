#pragma once
// Running one of the paper's studies from its typed config (study_config.hpp): where it writes,
// on how many threads, and what it gives back.

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/experiments/study_config.hpp"

namespace repmon::experiments {

/// What a study may plan to keep of its executions (density estimates, synchronised runs) unless
/// told otherwise (`repmon run --memory-limit`) [bytes].
inline constexpr double kDefaultStudyMemoryBytes = 8.0 * (1ull << 30);
/// The most `--memory-limit` may raise it to [bytes].
inline constexpr double kMaxStudyMemoryBytes = 1024.0 * (1ull << 30);

struct StudyEnvironment {
  /// Refused before anything runs when a study would keep more than this [bytes].
  double memory_limit_bytes = kDefaultStudyMemoryBytes;
  std::filesystem::path out;  ///< folder to write the study's tables into
  int threads = 1;
  std::string name;    ///< study id, for progress lines and messages
  bool quiet = false;  ///< no progress lines (a sweep reports per case instead)
  /// Polled between executions; when it reads true the study throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
  /// Counts every simulated execution (pilots included), when given.
  std::atomic<long>* executions = nullptr;
};

/// One scalar result of a study that a sweep tabulates (a column of cases.csv). NaN: not
/// defined for this case (written as "nan", and as null in JSON).
struct KeyFigure {
  std::string name;
  double value = 0.0;
};
using KeyFigures = std::vector<KeyFigure>;

/// What a study gives back besides its tables: its summary (results only, the summary.json), its
/// key figures, and wall-clock costs of its own (null when it has none), which go into
/// timings.json beside the run's time: they vary from run to run, so the summary cannot hold them.
struct StudyOutcome {
  nlohmann::ordered_json summary;
  KeyFigures figures;
  nlohmann::ordered_json timings;
};

/// Runs the study `config` describes, writing its tables into env.out. A failed execution
/// throws SolverError naming it; SIGINT/SIGTERM (env.stop) throw Interrupted.
StudyOutcome RunStudy(const StudyConfig& config, const StudyEnvironment& env);

}  // namespace repmon::experiments
