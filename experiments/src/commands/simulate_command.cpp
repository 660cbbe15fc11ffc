#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/executions_csv.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/simulate_command.hpp"
#include "repmon/sim/reference_samples.hpp"

namespace repmon::experiments {

nlohmann::ordered_json ExecutionJson(long index, const sim::Execution& e) {
  nlohmann::ordered_json j;
  j["execution"] = index;
  j["task"] = e.task;
  j["temperature"] = e.temperature;
  j["wear"] = e.wear;
  j["seed"] = e.seed;
  j["status"] = e.status == sim::ExecutionStatus::kOk ? "ok" : "failed";
  j["message"] = e.message;
  j["samples"] = e.time.size();
  j["max_tracking_error"] = e.max_tracking_error;
  j["solver"] = {{"steps", e.solver.steps},
                 {"rhs_evaluations", e.solver.rhs_evaluations},
                 {"jacobian_evaluations", e.solver.jacobian_evaluations},
                 {"error_test_failures", e.solver.error_test_failures},
                 {"nonlinear_iterations", e.solver.nonlinear_iterations}};
  return j;
}

namespace {

/// Each task's reference with the number of executions that run it (executions t, t + count,
/// t + 2 count, ... run task t), for the checks and totals made before any work.
std::vector<std::pair<sim::Reference, double>> PlannedTasks(const SimulateConfig& config) {
  const auto count = static_cast<long>(config.tasks.size());
  std::vector<std::pair<sim::Reference, double>> planned;
  for (long t = 0; t < count; ++t) {
    const double runs =
        std::ceil(static_cast<double>(config.executions - t) / static_cast<double>(count));
    planned.emplace_back(sim::Reference(config.tasks[static_cast<std::size_t>(t)].task),
                         std::max(runs, 0.0));
  }
  return planned;
}

}  // namespace

void CheckPlannedRows(const SimulateConfig& config, const std::string& source, double max_rows) {
  const sim::SimulationSetup& setup = config.simulation.setup;
  const auto planned = PlannedTasks(config);
  double rows = 0.0;
  for (std::size_t t = 0; t < planned.size(); ++t) {
    const auto& [reference, runs] = planned[t];
    if (const std::string why =
            sim::WhyTooManyControllerSamples(setup, config.tasks[t].task.name, reference);
        !why.empty()) {
      throw InputError(why, ErrorPlace::Pointer(source, "/controller/sample_rate"));
    }
    rows += runs * sim::RecordedSampleCount(setup, reference);
  }
  if (!(rows <= max_rows)) {
    throw InputError("the executions would record " + FormatNumber(std::ceil(rows)) +
                         " rows, more than the limit of " + FormatNumber(max_rows) +
                         " (--max-rows of repmon simulate or max_rows= in Python raises it; or "
                         "fewer executions, shorter tasks or a lower output_rate; docs/limits.md)",
                     ErrorPlace::File(source));
  }
}

double PlannedControllerSamples(const SimulateConfig& config) {
  double samples = 0.0;
  for (const auto& [reference, runs] : PlannedTasks(config)) {
    samples += runs * sim::ControllerSampleCount(config.simulation.setup, reference);
  }
  return samples;
}

std::vector<sim::Execution> SimulateExecutions(const SimulateConfig& config, int threads,
                                               const std::function<void(long)>& on_done,
                                               const ExecutionFollowUps& follow_ups,
                                               std::size_t max_waiting,
                                               std::atomic<std::int64_t>* samples_done) {
  std::vector<sim::Reference> references;
  for (const auto& task : config.tasks) references.emplace_back(task.task);
  // A table pays once a task has a second execution to read it (making one costs about what it
  // saves one execution); the tables are made on the threads. The results are the same either way.
  std::vector<std::unique_ptr<const sim::ReferenceSamples>> tables(references.size());
  const auto task_count = static_cast<long>(config.tasks.size());
  ParallelFor(task_count, threads, [&](long t) {
    if (config.executions - t > task_count) {  // executions t and t + task_count run task t
      tables[static_cast<std::size_t>(t)] =
          sim::TabulateReference(config.simulation.setup, references[static_cast<std::size_t>(t)]);
    }
  });
  std::vector<sim::Execution> results(static_cast<std::size_t>(config.executions));
  const auto task_of = [&](long j) { return static_cast<std::size_t>(j) % config.tasks.size(); };
  const std::vector<std::vector<long>> groups = GroupByKey(
      config.executions, task_of,
      [&](std::size_t t) { return sim::BatchWidth(config.simulation.setup, references[t]); });
  std::atomic<long> finished{0};
  ParallelForWithFollowUps(
      static_cast<long>(groups.size()), threads,
      [&](long g, std::vector<FollowUp>& more) {
        if (InterruptFlag().load()) throw Interrupted("simulate: interrupted");
        const std::vector<long>& group = groups[static_cast<std::size_t>(g)];
        const std::size_t t = task_of(group.front());
        std::vector<sim::ExecutionConditions> conditions;
        for (long j : group) conditions.push_back(ConditionsOf(config, j));
        std::vector<sim::Execution> runs = sim::SimulateBatch(
            config.simulation.setup, config.tasks[t].task, references[t], conditions,
            sim::RunControl(&InterruptFlag(), samples_done), tables[t].get());
        for (std::size_t k = 0; k < group.size(); ++k) {
          const auto j = static_cast<std::size_t>(group[k]);
          results[j] = std::move(runs[k]);
          if (follow_ups) follow_ups(group[k], results[j], more);
        }
        finished += static_cast<long>(group.size());
      },
      [&](long) {
        if (on_done) on_done(finished.load());
      },
      max_waiting);
  return results;
}

int RunSimulateCommand(const SimulateCommandArgs& args) {
  if (args.threads < 0) {
    throw InputError("expected a positive count", ErrorPlace::Parameter("--threads"));
  }
  const std::filesystem::path path = args.config;
  const SimulateConfig config = UseJsonFile(path, [&](const nlohmann::json& json) {
    SimulateConfig parsed = ParseSimulateConfig(json, args.config, path.parent_path());
    CheckPlannedRows(parsed, args.config, args.max_rows);
    return parsed;
  });
  const int threads = args.threads == 0 ? DefaultThreadCount() : args.threads;
  StagedOutputDir out(args.out);
  ScopedInterruptHandler interrupt;
  const bool terminal = ::isatty(2) != 0;
  auto last_report = std::chrono::steady_clock::now();
  std::optional<ExecutionsCsv> csv;
  if (args.format == SimulateFormat::kCsv) {
    csv.emplace(out / "executions.csv", args.columns, config.executions, &InterruptFlag());
  }
  // Each execution's summary is taken when it is done: the CSV releases its series afterwards.
  std::vector<nlohmann::ordered_json> summaries(static_cast<std::size_t>(config.executions));
  const ExecutionFollowUps after_each = [&](long j, sim::Execution& e,
                                            std::vector<FollowUp>& follow_ups) {
    summaries[static_cast<std::size_t>(j)] = ExecutionJson(j, e);
    if (csv) csv->AddFormatting(j, e, follow_ups);
  };
  // A run may be one long execution: a line every 10 s from the controller samples advanced,
  // shown once a run has lasted 5 s (ProgressLine), the end only when a line came before.
  std::atomic<std::int64_t> samples{0};
  const double planned = PlannedControllerSamples(config);
  std::atomic<bool> simulated{false};
  std::thread watcher([&] {
    ProgressLine line("simulate", "controller samples", static_cast<long>(planned), args.quiet,
                      ProgressLine::Final::kIfBegun);
    while (!simulated.load()) {
      line.Update(std::min(samples.load(), static_cast<std::int64_t>(planned) - 1));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  const auto stop_watching = [&] {
    simulated = true;
    if (watcher.joinable()) watcher.join();
  };
  std::vector<sim::Execution> results;
  try {
    results = SimulateExecutions(
        config, threads,
        [&](long finished) {
          const auto now = std::chrono::steady_clock::now();
          if (args.quiet) return;
          if (finished == config.executions || now - last_report > std::chrono::seconds(2)) {
            std::cerr << (terminal ? "\r" : "") << "simulate: " << finished << "/"
                      << config.executions << " executions" << (terminal ? "" : "\n") << std::flush;
            last_report = now;
          }
        },
        after_each, ExecutionsCsv::kMaxWaitingBlocks, &samples);
  } catch (...) {
    stop_watching();
    throw;
  }
  stop_watching();
  if (terminal) std::cerr << "\n";

  if (csv) {
    csv->Commit();
  } else {
    WriteNpyColumns(out.path(), results, args.columns, threads, &InterruptFlag());
  }
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  long failed = 0;
  for (std::size_t j = 0; j < results.size(); ++j) {
    summary.push_back(std::move(summaries[j]));
    if (results[j].status != sim::ExecutionStatus::kOk) ++failed;
  }
  WriteTextAtomically(out / "executions.json", summary.dump(2) + "\n");
  out.Commit();
  if (failed > 0) {
    std::cerr << "simulate: " << failed << " of " << config.executions
              << " executions failed; see executions.json" << std::endl;
    return 1;
  }
  return 0;
}

}  // namespace repmon::experiments
