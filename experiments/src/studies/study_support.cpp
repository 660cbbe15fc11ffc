#include "study_support.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/sim_config.hpp"

namespace repmon::experiments::studies {

CommonConfig ParseCommon(JsonObject& config) {
  CommonConfig common;
  common.seed = config.Seed("seed", 2012);
  JsonObject simulation = config.Object("simulation");
  common.setup = ParseSimulationSetup(simulation);
  const double output_rate = simulation.Number("output_rate", 1000.0);
  const double ratio = common.setup.controller.sample_rate / output_rate;
  if (!(output_rate > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    simulation.Fail("output_rate", "expected a rate that divides the controller's sample rate");
  }
  common.setup.output_decimation = static_cast<int>(std::round(ratio));
  simulation.RejectUnknownKeys();
  common.joint = static_cast<int>(config.Integer("monitored_joint", 1));
  if (common.joint != 1 && common.joint != 2) config.Fail("monitored_joint", "expected 1 or 2");

  JsonObject density = config.Object("density");
  try {
    common.density.bandwidth = monitor::ParseBandwidth(density.String("bandwidth", "normal"));
  } catch (const std::invalid_argument& e) {
    density.Fail("bandwidth", e.what());
  }
  try {
    common.density.method = monitor::ParseDensityMethod(density.String("method", "binned"));
  } catch (const std::invalid_argument& e) {
    density.Fail("method", e.what());
  }
  common.grid_size = density.Integer("grid_size", common.grid_size);
  if (common.grid_size < 16) density.Fail("grid_size", "expected at least 16 points");
  common.grid_padding =
      density.InRange("grid_padding", density.Number("grid_padding", 0.25), 0.0, 10.0);
  density.RejectUnknownKeys();

  JsonObject weighting = config.Object("weighting");
  common.weighting.alpha = weighting.Number("alpha", common.weighting.alpha);
  common.weighting.beta = weighting.Number("beta", common.weighting.beta);
  std::string why;
  if (!common.weighting.IsValid(&why)) weighting.Fail("alpha", why);
  weighting.RejectUnknownKeys();
  return common;
}

sim::Task LoadStudyTask(JsonObject& config, const std::string& key, const StudyEnvironment& env) {
  std::filesystem::path path = config.String(key, "tasks/pick-and-place.json");
  if (path.is_relative()) path = env.config_dir / path;
  return LoadTask(path);
}

sim::Execution SimulateOne(const StudyEnvironment& env, const sim::SimulationSetup& setup,
                           const sim::Task& task, const sim::Reference& reference,
                           const sim::ExecutionConditions& conditions, const std::string& label) {
  if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
  if (env.executions != nullptr) ++*env.executions;
  sim::Execution e = sim::Simulate(setup, task, reference, conditions);
  if (e.status != sim::ExecutionStatus::kOk) {
    throw InputError(env.name + ": " + label + " failed: " + e.message);
  }
  return e;
}

void RunJobs(const std::vector<Job>& jobs, const StudyEnvironment& env,
             const std::function<void(std::size_t, const sim::Execution&)>& reduce) {
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  const bool terminal = ::isatty(2) != 0;
  ParallelFor(
      static_cast<long>(jobs.size()), env.threads,
      [&](long j) {
        const Job& job = jobs[static_cast<std::size_t>(j)];
        const sim::Execution e = SimulateOne(env, *job.setup, *job.task, *job.reference,
                                             job.conditions, "execution " + std::to_string(j));
        reduce(static_cast<std::size_t>(j), e);
      },
      [&](long finished) {
        if (env.quiet) return;
        const auto now = std::chrono::steady_clock::now();
        if (finished == static_cast<long>(jobs.size()) || now - last > std::chrono::seconds(3)) {
          const double elapsed = std::chrono::duration<double>(now - start).count();
          std::cerr << (terminal ? "\r" : "") << "run " << env.name << ": " << finished << "/"
                    << jobs.size() << " executions, " << static_cast<long>(elapsed) << " s"
                    << (terminal ? "   " : "\n") << std::flush;
          last = now;
        }
      });
  if (terminal && !env.quiet) std::cerr << "\n";
}

std::uint64_t ExecutionSeedOf(std::uint64_t seed, std::size_t index) {
  return ExecutionSeed(seed, static_cast<long>(index));
}

Eigen::VectorXd MonitoredTorque(const sim::Execution& e, int joint) {
  return e.tau.col(joint - 1);
}

Eigen::VectorXd WeightedTorque(const sim::Execution& e, int joint,
                               const monitor::SechTanhWeighting& weighting) {
  return monitor::ApplyWeighting(e.tau.col(joint - 1), weighting(e.dphi.col(joint - 1)));
}

MonitoredSignal ParseMonitoredSignal(JsonObject& config, const CommonConfig& common) {
  const std::string data = config.String("data", "raw");
  if (data != "raw" && data != "weighted") {
    config.Fail("data", "expected raw or weighted, found '" + data + "'");
  }
  return {data == "weighted", common.joint, common.weighting};
}

monitor::Grid PilotGrid(const Eigen::VectorXd& samples, double padding, Eigen::Index size) {
  const double lo = samples.minCoeff();
  const double hi = samples.maxCoeff();
  const double margin = padding * std::max(hi - lo, 1e-12);
  return monitor::Grid{lo - margin, hi + margin, size};
}

void WriteTable(const std::filesystem::path& path, const std::string& header,
                const std::vector<std::vector<double>>& rows) {
  std::string text = header + "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) text += ',';
      text += FormatNumber(row[c]);
    }
    text += '\n';
  }
  WriteTextAtomically(path, text);
}

nlohmann::ordered_json ToJson(const Eigen::VectorXd& v) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (double x : v) array.push_back(x);
  return array;
}

}  // namespace repmon::experiments::studies
