#include "repmon/experiments/run_command.hpp"

#include <chrono>
#include <iostream>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/study.hpp"
#include "repmon/experiments/sweep.hpp"
#include "sweep_run.hpp"

namespace repmon::experiments {

int RunStudyCommand(const RunCommandArgs& args) {
  const std::filesystem::path config_path = args.config;
  const std::string text = ReadJsonText(config_path);
  const nlohmann::json json = ParseJsonText(text, config_path.string());
  // A sweep case's refusal names the keys of the case, whose values are not those written in the
  // file: it gets no line.
  if (HasSweep(json)) return RunConfig(args, json, config_path);
  try {
    return RunConfig(args, json, config_path);
  } catch (const InputError& e) {
    throw WithLineOfPointer(e, config_path.string(), text);
  }
}

int RunConfig(const RunCommandArgs& args, const nlohmann::json& json,
              const std::filesystem::path& config_path) {
  if (args.threads < 0) {
    throw InputError("expected a positive count", ErrorPlace::Parameter("--threads"));
  }
  if (HasSweep(json)) return RunSweepCommand(args, json, config_path);
  if (args.list_cases || args.case_index) {
    throw InputError("--case and --list-cases need a config with a \"sweep\" section",
                     ErrorPlace::File(config_path.string()));
  }
  // The parse is the whole validation: nothing is written before it has passed.
  const StudyConfig config =
      ParseStudyConfig(json, config_path.string(), config_path.parent_path());
  StudyEnvironment env;
  env.threads = args.threads == 0 ? DefaultThreadCount() : args.threads;
  env.name = StudyName(config);
  env.memory_limit_bytes = args.memory_limit_bytes;
  env.quiet = args.quiet;
  const std::filesystem::path out = args.out.empty()
                                        ? std::filesystem::path("results") / config_path.stem()
                                        : OutputFolderPath(args.out);
  StagedOutputDir staged(out);
  env.out = staged.path();
  ScopedInterruptHandler interrupt;
  env.stop = &InterruptFlag();
  const auto start = std::chrono::steady_clock::now();
  StudyOutcome outcome;
  try {
    outcome = RunStudy(config, env);
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(config_path.string()));  // a limit met once work is planned
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  WriteTextAtomically(env.out / "config.resolved.json", ResolvedConfig(config).dump(2) + "\n");
  WriteTextAtomically(env.out / "summary.json", outcome.summary.dump(2) + "\n");
  nlohmann::ordered_json timings = {{"seconds", seconds}, {"threads", env.threads}};
  if (!outcome.timings.is_null()) timings["study"] = outcome.timings;
  WriteTextAtomically(env.out / "timings.json", timings.dump(2) + "\n");
  if (args.draw_figures) args.draw_figures(env.out, FigureKind::kStudy);
  staged.Commit();
  std::cerr << "run " << env.name << ": done in " << static_cast<long>(seconds) << " s, results in "
            << out.string() << std::endl;
  return 0;
}

}  // namespace repmon::experiments
