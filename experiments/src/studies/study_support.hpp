#pragma once
// What the studies share: the common config sections, running planned executions in parallel
// with progress, pilot grids, and small table writers. Private to experiments/src.

#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/experiments/json_config.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/weighting.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::experiments::studies {

struct StudyEnvironment {
  std::filesystem::path config_dir;  ///< task paths are relative to it
  std::filesystem::path out;         ///< staging folder to write into
  int threads = 1;
  std::string name;    ///< study id, for progress lines
  bool quiet = false;  ///< no progress lines (a sweep reports per case instead)
  /// Only read and check the config, then return an empty summary (a sweep checks every case
  /// before it runs any).
  bool validate_only = false;
  /// Polled between executions; when it reads true the study throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
  /// Counts every simulated execution (pilots included), when given.
  std::atomic<long>* executions = nullptr;
};

/// Simulates one execution, counting it in env.executions; throws Interrupted when env.stop is
/// raised and InputError (naming `label`) when the solver fails, since no study can do without
/// an execution it planned.
sim::Execution SimulateOne(const StudyEnvironment& env, const sim::SimulationSetup& setup,
                           const sim::Task& task, const sim::Reference& reference,
                           const sim::ExecutionConditions& conditions,
                           const std::string& label = "pilot execution");

/// Sections every study has: "seed", "simulation", "monitored_joint", "density", "weighting".
struct CommonConfig {
  std::uint64_t seed = 2012;
  sim::SimulationSetup setup;
  int joint = 1;  ///< monitored (and worn) joint, 1 or 2
  monitor::DensityOptions density;
  Eigen::Index grid_size = monitor::kDefaultGridSize;
  double grid_padding = 0.25;  ///< grid = pilot range widened by this fraction on each side
  monitor::SechTanhWeighting weighting;  ///< default: the paper's alpha and beta
};

CommonConfig ParseCommon(JsonObject& config);
sim::Task LoadStudyTask(JsonObject& config, const std::string& key, const StudyEnvironment& env);

/// One planned execution.
struct Job {
  const sim::SimulationSetup* setup = nullptr;
  const sim::Task* task = nullptr;
  const sim::Reference* reference = nullptr;
  sim::ExecutionConditions conditions;
};

/// Simulates every job on env.threads threads; `reduce(index, execution)` runs on the worker, must
/// only touch its own slot, and should keep only what the study needs. Failed executions throw
/// InputError naming the job (a study cannot go on without them); see SimulateOne.
void RunJobs(const std::vector<Job>& jobs, const StudyEnvironment& env,
             const std::function<void(std::size_t, const sim::Execution&)>& reduce);

/// Seed of planned execution `index` of a study seeded `seed` (see ExecutionSeed).
std::uint64_t ExecutionSeedOf(std::uint64_t seed, std::size_t index);

/// The monitored torque, and the torque weighted by the sech-tanh of the monitored motor speed.
Eigen::VectorXd MonitoredTorque(const sim::Execution& e, int joint);
Eigen::VectorXd WeightedTorque(const sim::Execution& e, int joint,
                               const monitor::SechTanhWeighting& weighting);

/// Which signal a study monitors: the motor torque as measured, or weighted by the sech-tanh of
/// the motor speed. Read from the key "data" ("raw" or "weighted", default "raw").
struct MonitoredSignal {
  bool weighted = false;
  int joint = 1;
  monitor::SechTanhWeighting weighting;
  Eigen::VectorXd operator()(const sim::Execution& e) const {
    return weighted ? WeightedTorque(e, joint, weighting) : MonitoredTorque(e, joint);
  }
};
MonitoredSignal ParseMonitoredSignal(JsonObject& config, const CommonConfig& common);

/// A grid over `samples`' range widened by `padding` of the range on each side.
monitor::Grid PilotGrid(const Eigen::VectorXd& samples, double padding, Eigen::Index size);

/// Writes `header` and `rows` (already formatted) to out/name.
void WriteTable(const std::filesystem::path& path, const std::string& header,
                const std::vector<std::vector<double>>& rows);

nlohmann::ordered_json ToJson(const Eigen::VectorXd& v);

}  // namespace repmon::experiments::studies
