#include "study_support.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/random.hpp"
#include "repmon/sim/reference_samples.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::experiments::studies {

namespace {

/// InputError naming the config key when one execution of `task` would take more controller
/// samples than sim::kMaxControllerSamples, before any of them is simulated (the plant itself
/// refuses it too, but without the key).
void CheckControllerSamples(const sim::SimulationSetup& setup, const sim::Task& task,
                            const sim::Reference& reference, const StudyEnvironment& env) {
  if (const std::string why = sim::WhyTooManyControllerSamples(setup, task.name, reference);
      !why.empty()) {
    throw InputError(why, ErrorPlace{{}, 0, 0, "/simulation/controller/sample_rate", env.name});
  }
}

}  // namespace

sim::Execution SimulateOne(const StudyEnvironment& env, const sim::SimulationSetup& setup,
                           const sim::Task& task, const sim::Reference& reference,
                           const sim::ExecutionConditions& conditions) {
  if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
  CheckControllerSamples(setup, task, reference, env);
  if (env.executions != nullptr) ++*env.executions;
  sim::Execution e = sim::Simulate(setup, task, reference, conditions, env.stop);
  if (e.status != sim::ExecutionStatus::kOk) {
    throw SolverError(env.name + ": pilot execution failed: " + e.message);
  }
  return e;
}

sim::Execution SimulatePilot(const StudyEnvironment& env, const CommonConfig& common,
                             const sim::Task& task, const sim::Reference& reference,
                             double temperature, std::size_t task_index) {
  const sim::ExecutionConditions conditions = {temperature, sim::Vector2::Zero(),
                                               DeriveSeed(common.seed, kPilotStream + task_index)};
  return SimulateOne(env, common.simulation.setup, task, reference, conditions);
}

Job PlannedJob(const CommonConfig& common, const sim::Task& task, const sim::Reference& reference,
               std::size_t index, double temperature, double wear) {
  Job job{&common.simulation.setup, &task, &reference, {}};
  job.conditions.seed = ExecutionSeed(common.seed, static_cast<long>(index));
  job.conditions.temperature = temperature;
  job.conditions.wear = sim::Vector2::Zero();
  job.conditions.wear(common.monitored_joint - 1) = wear;
  return job;
}

Job PlannedJobAtRandomTemperature(const CommonConfig& common, const sim::Task& task,
                                  const sim::Reference& reference, std::size_t index, double low,
                                  double spread, double wear) {
  Job job = PlannedJob(common, task, reference, index, low, wear);
  RandomStream draw(DeriveSeed(job.conditions.seed, kConditionsStream));
  job.conditions.temperature = low + spread * draw.Uniform();
  return job;
}

std::vector<Job> TwoClassJobs(const CommonConfig& common, const ClassDesign& design,
                              const sim::Task& task, const sim::Reference& reference,
                              double delta_t, double wear, std::size_t& next_index) {
  std::vector<Job> jobs;
  for (long k = 0; k < 2 * design.runs_per_class; ++k) {
    jobs.push_back(PlannedJobAtRandomTemperature(common, task, reference, next_index++,
                                                 design.temperature_low, delta_t,
                                                 k < design.runs_per_class ? 0.0 : wear));
  }
  return jobs;
}

monitor::DetectionOptions DetectionOptionsOf(double pf, double confidence) {
  monitor::DetectionOptions options;
  options.false_alarm_probability = pf;
  options.confidence_level = confidence;
  return options;
}

monitor::SpeedBins PilotSpeedBins(const Eigen::VectorXd& speed, long bins) {
  const double lo = speed.minCoeff(), hi = speed.maxCoeff();
  monitor::SpeedBins out;
  out.speed_min = lo + 0.05 * (hi - lo);
  out.speed_max = hi - 0.05 * (hi - lo);
  out.bins = bins;
  return out;
}

nlohmann::ordered_json PointPerformanceJson(const monitor::DetectionPerformance& d) {
  return {{"pd", d.detection_probability},
          {"lower", d.pd_lower},
          {"upper", d.pd_upper},
          {"auc", d.auc}};
}

nlohmann::ordered_json DesignAxesJson(const std::vector<std::pair<double, double>>& points,
                                      bool over_temperature) {
  nlohmann::ordered_json axis = nlohmann::ordered_json::array();
  for (const auto& [dt, wear] : points) axis.push_back(over_temperature ? dt : wear);
  nlohmann::ordered_json design;
  design[over_temperature ? "delta_t" : "fault_wear"] = axis;
  design[over_temperature ? "fault_wear" : "delta_t"] =
      over_temperature ? points.front().second : points.front().first;
  return design;
}

StudyEnvironment PointEnvironment(const StudyEnvironment& env, double delta_t, double wear) {
  StudyEnvironment point = env;
  point.name =
      env.name + " (delta_t " + FormatNumber(delta_t) + ", wear " + FormatNumber(wear) + ")";
  return point;
}

void CheckPlannedWork(double executions, double bytes_per_execution, const StudyEnvironment& env,
                      const std::string& keys) {
  const ErrorPlace place{{}, 0, 0, keys, env.name};
  if (!(executions <= static_cast<double>(kMaxPlannedExecutions))) {
    throw InputError("the config plans " + FormatNumber(executions) +
                         " executions, more than the " + std::to_string(kMaxPlannedExecutions) +
                         " one study may plan (kMaxPlannedExecutions, docs/limits.md)",
                     place);
  }
  const double bytes = executions * bytes_per_execution;
  if (!(bytes <= env.memory_limit_bytes)) {
    throw InputError("the config plans to keep " + FormatNumber(std::ceil(bytes / (1 << 20))) +
                         " MiB of results, more than the memory limit of " +
                         FormatNumber(env.memory_limit_bytes / (1 << 30)) +
                         " GiB (--memory-limit GIB raises it; or fewer executions or a smaller "
                         "grid_size; kDefaultStudyMemoryBytes, docs/limits.md)",
                     place);
  }
}

namespace {

// The jobs grouped by the setup, task and reference they share (a study has one to a few such
// keys): per key one reference table, read by all threads, and the batch width; the groups of
// at most that width that run together.
struct JobGroups {
  struct Shared {
    std::unique_ptr<const sim::ReferenceSamples> table;
    int width = 1;
  };
  std::vector<Shared> shared;           // by key
  std::vector<std::size_t> key_of_job;  // by job
  std::vector<std::vector<long>> groups;

  const sim::ReferenceSamples* TableOf(const std::vector<long>& group) const {
    return shared[key_of_job[static_cast<std::size_t>(group.front())]].table.get();
  }
};

JobGroups GroupJobs(const std::vector<Job>& jobs, const StudyEnvironment& env) {
  std::map<std::tuple<const sim::SimulationSetup*, const sim::Task*, const sim::Reference*>,
           std::size_t>
      keys;
  JobGroups g;
  for (const Job& job : jobs) {
    const auto [key, added] =
        keys.emplace(std::make_tuple(job.setup, job.task, job.reference), keys.size());
    if (added) {
      CheckControllerSamples(*job.setup, *job.task, *job.reference, env);
      g.shared.push_back({sim::TabulateReference(*job.setup, *job.reference),
                          sim::BatchWidth(*job.setup, *job.reference)});
    }
    g.key_of_job.push_back(key->second);
  }
  g.groups = GroupByKey(
      static_cast<long>(jobs.size()),
      [&](long j) { return g.key_of_job[static_cast<std::size_t>(j)]; },
      [&](std::size_t key) { return g.shared[key].width; });
  return g;
}

// The jobs of one group, simulated together (sim::SimulateBatch) and reduced in order; a failed
// execution throws SolverError naming it.
void SimulateGroup(const StudyEnvironment& env, const std::vector<Job>& jobs,
                   const std::vector<long>& group, const sim::ReferenceSamples* table,
                   const std::function<void(std::size_t, const sim::Execution&)>& reduce) {
  if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
  const Job& first = jobs[static_cast<std::size_t>(group.front())];
  std::vector<sim::ExecutionConditions> conditions;
  for (long j : group) conditions.push_back(jobs[static_cast<std::size_t>(j)].conditions);
  if (env.executions != nullptr) *env.executions += static_cast<long>(group.size());
  const std::vector<sim::Execution> runs =
      sim::SimulateBatch(*first.setup, *first.task, *first.reference, conditions, env.stop, table);
  for (std::size_t k = 0; k < group.size(); ++k) {
    if (runs[k].status != sim::ExecutionStatus::kOk) {
      throw SolverError(env.name + ": execution " + std::to_string(group[k]) +
                        " failed: " + runs[k].message);
    }
    reduce(static_cast<std::size_t>(group[k]), runs[k]);
  }
}

}  // namespace

void RunJobs(const std::vector<Job>& jobs, const StudyEnvironment& env,
             const std::function<void(std::size_t, const sim::Execution&)>& reduce) {
  ProgressLine progress("run " + env.name, "executions", static_cast<long>(jobs.size()), env.quiet,
                        ProgressLine::Final::kAlways, std::chrono::seconds(3));
  const JobGroups grouped = GroupJobs(jobs, env);
  std::atomic<long> finished{0};
  ParallelFor(
      static_cast<long>(grouped.groups.size()), env.threads,
      [&](long g) {
        const std::vector<long>& group = grouped.groups[static_cast<std::size_t>(g)];
        SimulateGroup(env, jobs, group, grouped.TableOf(group), reduce);
        finished += static_cast<long>(group.size());
      },
      [&](long) { progress.Update(finished.load()); });
}

Eigen::VectorXd MonitoredTorque(const sim::Execution& e, int joint) {
  return e.tau.col(joint - 1);
}

Eigen::VectorXd WeightedTorque(const sim::Execution& e, int joint,
                               const monitor::SechTanhWeighting& weighting) {
  return monitor::ApplyWeighting(e.tau.col(joint - 1), weighting(e.dphi.col(joint - 1)));
}

MonitoredSignal SignalOf(MonitoredData data, const CommonConfig& common) {
  return {data == MonitoredData::kWeighted, common.monitored_joint, common.weighting};
}

monitor::Grid PilotGrid(const Eigen::VectorXd& samples, const DensityConfig& density) {
  const double lo = samples.minCoeff();
  const double hi = samples.maxCoeff();
  const double margin = density.grid_padding * std::max(hi - lo, 1e-12);
  return monitor::Grid{lo - margin, hi + margin, density.grid_size};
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

nlohmann::ordered_json Nullable(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace repmon::experiments::studies
