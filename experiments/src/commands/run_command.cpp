#include <chrono>
#include <cstdlib>
#include <iostream>

#include "../studies/studies.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/run_command.hpp"

#ifndef REPMON_SOURCE_DIR
#define REPMON_SOURCE_DIR ""
#endif

namespace repmon::experiments {
namespace {

// Figures come from scripts/plot_study.py (matplotlib, Debian's /usr/bin/python3). A missing
// interpreter or plotting failure leaves the results intact and says so.
void MakeFigures(const std::filesystem::path& folder) {
  const std::filesystem::path script = std::filesystem::path(REPMON_SOURCE_DIR) / "scripts" / "plot_study.py";
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "run: figures skipped (no " << script.string() << " or /usr/bin/python3)" << std::endl;
    return;
  }
  const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + folder.string() + "'";
  if (std::system(command.c_str()) != 0) {
    std::cerr << "run: figures failed (" << command << "); the results are complete" << std::endl;
  }
}

}  // namespace

int RunStudyCommand(const RunCommandArgs& args) {
  const std::filesystem::path config_path = args.config;
  const nlohmann::json json = ReadJsonFile(config_path);
  nlohmann::ordered_json resolved;
  JsonObject config(json, config_path.string(), "", &resolved);
  const std::string study = config.RequiredString("study");
  if (args.threads < 0) throw InputError("--threads: expected a positive count");
  studies::StudyEnvironment env;
  env.config_dir = config_path.parent_path();
  env.threads = args.threads == 0 ? DefaultThreadCount() : args.threads;
  env.name = study;
  const std::filesystem::path out =
      args.out.empty() ? std::filesystem::path("results") / config_path.stem() : std::filesystem::path(args.out);

  // Validate the whole config before anything is written: the studies read every key before
  // they simulate, so errors come out first; the staging folder only appears after that.
  std::unique_ptr<StagedOutputDir> staged;
  auto open_output = [&]() {
    staged = std::make_unique<StagedOutputDir>(out);
    env.out = staged->path();
  };
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json summary;
  if (study == "wear-test" || study == "mixed-tasks" || study == "weights" ||
      study == "pd-temperature" || study == "pd-wear") {
    open_output();
  } else {
    config.Fail("study", "expected wear-test, mixed-tasks, weights, pd-temperature or pd-wear, found '" +
                             study + "'");
  }
  if (study == "wear-test") summary = studies::RunWearTest(config, env);
  if (study == "mixed-tasks") summary = studies::RunMixedTasks(config, env);
  if (study == "weights") summary = studies::RunWeights(config, env);
  if (study == "pd-temperature") summary = studies::RunDetectionSweep(config, env, true);
  if (study == "pd-wear") summary = studies::RunDetectionSweep(config, env, false);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteTextAtomically(env.out / "config.resolved.json", resolved.dump(2) + "\n");
  WriteTextAtomically(env.out / "summary.json", summary.dump(2) + "\n");
  nlohmann::ordered_json timings = {{"seconds", seconds}, {"threads", env.threads}};
  WriteTextAtomically(env.out / "timings.json", timings.dump(2) + "\n");
  MakeFigures(env.out);
  staged->Commit();
  std::cerr << "run " << study << ": done in " << static_cast<long>(seconds) << " s, results in "
            << out.string() << std::endl;
  return 0;
}

}  // namespace repmon::experiments
