#include <chrono>
#include <cstdlib>
#include <iostream>

#include "../studies/studies.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/run_command.hpp"
#include "repmon/experiments/sweep.hpp"
#include "sweep_run.hpp"

#ifndef REPMON_SOURCE_DIR
#define REPMON_SOURCE_DIR ""
#endif

namespace repmon::experiments {

// Figures come from scripts/ (matplotlib, Debian's /usr/bin/python3).
void MakeFigures(const std::filesystem::path& folder, const std::string& script_name) {
  const std::filesystem::path script =
      std::filesystem::path(REPMON_SOURCE_DIR) / "scripts" / script_name;
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "run: figures skipped (no " << script.string() << " or /usr/bin/python3)"
              << std::endl;
    return;
  }
  const std::string command =
      "/usr/bin/python3 '" + script.string() + "' '" + folder.string() + "'";
  if (std::system(command.c_str()) != 0) {
    std::cerr << "run: figures failed (" << command << "); the results are complete" << std::endl;
  }
}

int RunStudyCommand(const RunCommandArgs& args) {
  const std::filesystem::path config_path = args.config;
  const nlohmann::json json = ReadJsonFile(config_path);
  nlohmann::ordered_json resolved;
  JsonObject config(json, config_path.string(), "", &resolved);
  if (args.threads < 0) throw InputError("--threads: expected a positive count");
  if (HasSweep(json)) return RunSweepCommand(args, json, config_path);
  if (args.list_cases || args.case_index >= 0) {
    throw InputError(config_path.string() +
                     ": --case and --list-cases need a config with a \"sweep\" section");
  }
  const std::string study = config.RequiredString("study");
  studies::StudyEnvironment env;
  env.config_dir = config_path.parent_path();
  env.threads = args.threads == 0 ? DefaultThreadCount() : args.threads;
  env.name = study;
  const std::filesystem::path out = args.out.empty()
                                        ? std::filesystem::path("results") / config_path.stem()
                                        : std::filesystem::path(args.out);

  // Validate the whole config before anything is written; the staging folder comes after.
  {
    JsonObject check(json, config_path.string());
    studies::StudyEnvironment dry = env;
    dry.validate_only = true;
    studies::RunStudy(check, dry);
  }
  StagedOutputDir staged(out);
  env.out = staged.path();
  ScopedInterruptHandler interrupt;
  env.stop = &InterruptFlag();
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::ordered_json summary = studies::RunStudy(config, env);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteTextAtomically(env.out / "config.resolved.json", resolved.dump(2) + "\n");
  WriteTextAtomically(env.out / "summary.json", summary.dump(2) + "\n");
  nlohmann::ordered_json timings = {{"seconds", seconds}, {"threads", env.threads}};
  WriteTextAtomically(env.out / "timings.json", timings.dump(2) + "\n");
  if (args.figures) MakeFigures(env.out, "plot_study.py");
  staged.Commit();
  std::cerr << "run " << study << ": done in " << static_cast<long>(seconds) << " s, results in "
            << out.string() << std::endl;
  return 0;
}

}  // namespace repmon::experiments
