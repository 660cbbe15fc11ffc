#pragma once
// What the studies share: running planned executions in parallel with progress, pilot grids, the
// monitored signal, and small table writers. Private to experiments/src.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "repmon/experiments/study.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/monitor/weighting.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::experiments::studies {

/// Simulates one (pilot) execution, counting it in env.executions; throws Interrupted when
/// env.stop is raised and SolverError when the solver fails, since no study can do without an
/// execution it planned.
sim::Execution SimulateOne(const StudyEnvironment& env, const sim::SimulationSetup& setup,
                           const sim::Task& task, const sim::Reference& reference,
                           const sim::ExecutionConditions& conditions);

/// The pilot execution of task `task_index` (no wear, at `temperature`) whose signal range sets a
/// study's grid; it has a random stream of its own (random_streams.hpp).
sim::Execution SimulatePilot(const StudyEnvironment& env, const CommonConfig& common,
                             const sim::Task& task, const sim::Reference& reference,
                             double temperature, std::size_t task_index = 0);

/// One planned execution.
struct Job {
  const sim::SimulationSetup* setup = nullptr;
  const sim::Task* task = nullptr;
  const sim::Reference* reference = nullptr;
  sim::ExecutionConditions conditions;
};

/// The job of planned execution `index` of a study: seeded from (master seed, index), at
/// `temperature`, with `wear` on the monitored joint.
Job PlannedJob(const CommonConfig& common, const sim::Task& task, const sim::Reference& reference,
               std::size_t index, double temperature, double wear);
/// The same with the temperature drawn from U[low, low + spread] on the job's conditions stream.
Job PlannedJobAtRandomTemperature(const CommonConfig& common, const sim::Task& task,
                                  const sim::Reference& reference, std::size_t index, double low,
                                  double spread, double wear);

/// The two classes of one detection point: design.runs_per_class executions without wear, then
/// as many with `wear` on the monitored joint, at temperatures U[low, low + delta_t]; their
/// planned indices continue from `next_index`, which is advanced past them.
std::vector<Job> TwoClassJobs(const CommonConfig& common, const ClassDesign& design,
                              const sim::Task& task, const sim::Reference& reference,
                              double delta_t, double wear, std::size_t& next_index);

/// The options of EvaluateDetection from a detection study's `pf` and `confidence` keys.
monitor::DetectionOptions DetectionOptionsOf(double pf, double confidence);

/// A point's Pd, its interval and its AUC as the detection studies' summaries list them.
nlohmann::ordered_json PointPerformanceJson(const monitor::DetectionPerformance& d);

/// A design's points in a summary: {"delta_t": [...], "fault_wear": w} over the temperature
/// spread, {"fault_wear": [...], "delta_t": dt} over the fault size.
nlohmann::ordered_json DesignAxesJson(const std::vector<std::pair<double, double>>& points,
                                      bool over_temperature);

/// The environment of one point of a design, whose progress lines and errors name the point.
StudyEnvironment PointEnvironment(const StudyEnvironment& env, double delta_t, double wear);

/// Throws InputError, before anything runs, when a study would plan more than
/// kMaxPlannedExecutions executions or keep more than env.memory_limit_bytes of them
/// (`bytes_per_execution` each).
/// `keys` names the config keys that set the plan (JSON pointers, "/runs_per_class, /delta_t"),
/// for the refusal's place.
void CheckPlannedWork(double executions, double bytes_per_execution, const StudyEnvironment& env,
                      const std::string& keys);

/// Simulates every job on env.threads threads, the jobs of one setup, task and reference
/// sim::BatchWidth at a time (sim::SimulateBatch: the same numbers as one by one), tabulating
/// each reference once (sim::TabulateReference); `reduce(index, execution)` runs on the worker,
/// must only touch its own slot, and should keep only what the study needs. Failed executions throw
/// SolverError naming the job (a study cannot go on without them); see SimulateOne.
void RunJobs(const std::vector<Job>& jobs, const StudyEnvironment& env,
             const std::function<void(std::size_t, const sim::Execution&)>& reduce);

/// The monitored torque, and the torque weighted by the sech-tanh of the monitored motor speed.
Eigen::VectorXd MonitoredTorque(const sim::Execution& e, int joint);
Eigen::VectorXd WeightedTorque(const sim::Execution& e, int joint,
                               const monitor::SechTanhWeighting& weighting);

/// The signal a study monitors (raw or weighted torque of the monitored joint).
struct MonitoredSignal {
  bool weighted = false;
  int joint = 1;
  monitor::SechTanhWeighting weighting;
  Eigen::VectorXd operator()(const sim::Execution& e) const {
    return weighted ? WeightedTorque(e, joint, weighting) : MonitoredTorque(e, joint);
  }
  std::string Name() const { return weighted ? "weighted" : "raw"; }
};
MonitoredSignal SignalOf(MonitoredData data, const CommonConfig& common);

/// A grid over `samples`' range widened by the config's padding on each side.
monitor::Grid PilotGrid(const Eigen::VectorXd& samples, const DensityConfig& density);

/// `bins` equal bins over the pilot's range of `speed` without its 5 % at each end, where a bin
/// would hold a handful of samples.
monitor::SpeedBins PilotSpeedBins(const Eigen::VectorXd& speed, long bins);

/// Writes `header` and `rows` to `path` (numbers shortest round-trip).
void WriteTable(const std::filesystem::path& path, const std::string& header,
                const std::vector<std::vector<double>>& rows);

nlohmann::ordered_json ToJson(const Eigen::VectorXd& v);
/// `value`, or null where it is not finite (JSON has no infinities or NaN).
nlohmann::ordered_json Nullable(double value);

}  // namespace repmon::experiments::studies
