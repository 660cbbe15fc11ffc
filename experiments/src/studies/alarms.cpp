// alarms: the paper's "alarm generation and isolation were not addressed", measured. Sequences of
// fault-free executions at a temperature that follows a warm-up and the day; on each, faults (a
// wear step and the Eq. 9 profile) switched on at a random execution on a random joint, simulated
// from their onset with the same random streams as the fault-free executions they replace. Both
// joints are monitored by CUSUMs whose drift and threshold are set on each sequence's first
// executions for an in-control average run length. Measured: the in-control run length against
// its target, the detection delay and which joint alarms first, at the designed thresholds and
// at thresholds calibrated to the target on the in-control sequences (a fair comparison of the
// monitors' delays when the design misses its target).

#include <algorithm>
#include <cmath>

#include "alarms_monitors.hpp"
#include "alarms_outcomes.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/random.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace alarms {
namespace {

SequencePlan PlanSequence(const AlarmsConfig& c, long sequence) {
  RandomStream draw(
      DeriveSeed(DeriveSeed(c.common.seed, kSequenceStream), static_cast<std::uint64_t>(sequence)));
  SequencePlan plan{sequence, c.temperature, {}};
  plan.temperature.start_time += c.start_time_spread * draw.Uniform();
  const long latest = c.executions - c.horizon;
  const auto choices = static_cast<double>(latest - c.earliest_onset + 1);
  for (const FaultShape shape : kShapes) {
    for (std::size_t k = 0; k < c.fault_sizes.size(); ++k) {
      FaultRun run{shape, k, 1, 0};
      run.onset = std::min(
          latest, c.earliest_onset + static_cast<long>(std::floor(choices * draw.Uniform())));
      run.joint = draw.Uniform() < 0.5 ? 1 : 2;
      plan.runs.push_back(run);
    }
  }
  return plan;
}

double WearOf(const AlarmsConfig& c, const FaultRun& run, long execution) {
  const double size = c.fault_sizes[run.size_index];
  if (run.shape == FaultShape::kStep) return size;
  const sim::WearProfile profile{0.0, size, c.profile_midpoint, c.profile_sharpness};
  return profile(static_cast<double>(execution - run.onset));
}

// --- executions -------------------------------------------------------------------------------

/// A sequence's jobs: its fault-free executions 0 .. executions - 1, then each fault run's from
/// its onset to onset + horizon - 1. Execution j of every run of a sequence has the seed and
/// temperature of fault-free execution j, so that a fault run differs from the fault-free
/// sequence by its wear alone.
std::vector<Job> SequenceJobs(const AlarmsConfig& c, const SequencePlan& plan,
                              const sim::Task& task, const sim::Reference& reference) {
  auto job_at = [&](long j) {
    Job job{&c.common.simulation.setup, &task, &reference, {}};
    job.conditions.seed = ExecutionSeed(c.common.seed, plan.sequence * c.executions + j);
    job.conditions.temperature = plan.temperature(static_cast<double>(j));
    job.conditions.wear = sim::Vector2::Zero();
    return job;
  };
  std::vector<Job> jobs;
  for (long j = 0; j < c.executions; ++j) jobs.push_back(job_at(j));
  for (const FaultRun& run : plan.runs) {
    for (long j = run.onset; j < run.onset + c.horizon; ++j) {
      jobs.push_back(job_at(j));
      jobs.back().conditions.wear(run.joint - 1) = WearOf(c, run, j);
    }
  }
  return jobs;
}

/// Simulates one sequence with its fault runs; returns per monitor what it saw on each joint.
std::vector<std::array<JointTrace, kJoints>> RunSequence(
    const AlarmsConfig& c, const SequencePlan& plan, const StudySetup& setup, const sim::Task& task,
    const sim::Reference& reference, const StudyEnvironment& env) {
  const std::vector<Job> jobs = SequenceJobs(c, plan, task, reference);
  std::vector<ExecutionFeatures> features(jobs.size());
  StudyEnvironment sequence_env = env;
  sequence_env.name = env.name + " sequence " + std::to_string(plan.sequence + 1) + "/" +
                      std::to_string(c.sequences);
  RunJobs(jobs, sequence_env, [&](std::size_t j, const sim::Execution& e) {
    features[j] = Features(e, c.common, setup);
  });
  const std::vector<MonitorSpec> monitors = Monitors();
  std::vector<std::array<JointTrace, kJoints>> traces(monitors.size());
  // Each (monitor, joint) fills a slot of its own, so they run in parallel: its threshold
  // designs (a Markov chain solved per root-finding step) take a tenth of a second or so each.
  ParallelFor(static_cast<long>(monitors.size()) * kJoints, env.threads, [&](long t) {
    if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
    const auto joint = static_cast<std::size_t>(t % kJoints);
    const auto m = static_cast<std::size_t>(t / kJoints);
    try {
      traces[m][joint] = TraceJoint(c, monitors[m], features, joint, plan.runs, env.stop);
    } catch (const InputError& e) {
      // A threshold the drift alone exceeds (see `kappa`), commissioning statistics without
      // spread, an execution without a statistic: name the monitor and the sequence.
      throw InputError(env.name + ": " + monitors[m].Name() + " on joint " +
                       std::to_string(joint + 1) + " of sequence " +
                       std::to_string(plan.sequence + 1) + ": " + e.message());
    }
  });
  return traces;
}

// --- summaries ----------------------------------------------------------------------------------

/// The measured in-control run length (monitored executions per false alarm) and its interval
/// from the exact Poisson interval of the count; null where there were no alarms to divide by.
nlohmann::ordered_json InControlJson(const InControlTally& t, double confidence) {
  auto ratio = [](double steps, double count) {
    return count > 0.0 ? nlohmann::ordered_json(steps / count) : nlohmann::ordered_json(nullptr);
  };
  const auto [low, high] = monitor::PoissonMeanInterval(t.alarms, confidence);
  const auto steps = static_cast<double>(t.steps);
  return {{"steps", t.steps},
          {"false_alarms", t.alarms},
          {"run_length", ratio(steps, static_cast<double>(t.alarms))},
          {"run_length_lower", ratio(steps, high)},
          {"run_length_upper", ratio(steps, low)},
          {"warmup_steps", t.warmup_steps},
          {"warmup_false_alarms", t.warmup_alarms}};
}

nlohmann::ordered_json DelayJson(const DelaySummary& d) {
  return {{"runs", d.runs},         {"detected", d.detected},
          {"q25", Nullable(d.q25)}, {"median", Nullable(d.median)},
          {"q75", Nullable(d.q75)}, {"mean_detected", Nullable(d.mean_detected)}};
}

nlohmann::ordered_json ConfusionJson(const Confusion& confusion) {
  nlohmann::ordered_json out;
  for (std::size_t q = 0; q < kJoints; ++q) {
    const auto& row = confusion[q];
    out["joint " + std::to_string(q + 1)] = {{"joint_1_first", row[0]},
                                             {"joint_2_first", row[1]},
                                             {"both_at_once", row[2]},
                                             {"neither", row[3]}};
  }
  return out;
}

nlohmann::ordered_json EvaluationJson(const AlarmsConfig& c, const Evaluation& e) {
  nlohmann::ordered_json out = {{"threshold_scale", e.scale}};
  out["in_control"] = InControlJson(Pooled(e.in_control), c.confidence);
  for (std::size_t q = 0; q < kJoints; ++q) {
    out["in_control_joint_" + std::to_string(q + 1)] = InControlJson(e.in_control[q], c.confidence);
  }
  for (const FaultShape shape : kShapes) {
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < c.fault_sizes.size(); ++k) {
      nlohmann::ordered_json d = DelayJson(SummariseDelays(WornJointDelays(e, shape, k)));
      d["fault_size"] = c.fault_sizes[k];
      sizes.push_back(d);
    }
    out["delays_" + NameOf(shape)] = sizes;
  }
  out["isolation"] = ConfusionJson(ConfusionOf(e));
  return out;
}

/// One monitor at one ARL target: at the designed thresholds and at the calibrated ones.
struct TargetOutcome {
  Evaluation designed, calibrated;
};

/// Per ARL target and threshold kind: the false alarms per 1,000 monitored executions, per shape
/// the share detected within the horizon and the median delay, and the share of runs whose first
/// alarm names the worn joint alone: what a sweep tabulates.
void AddFigures(const AlarmsConfig& c, const MonitorSpec& spec,
                const std::vector<TargetOutcome>& outcomes, KeyFigures& figures) {
  for (std::size_t a = 0; a < c.arl.size(); ++a) {
    for (const bool calibrated : {false, true}) {
      const Evaluation& e = calibrated ? outcomes[a].calibrated : outcomes[a].designed;
      std::string at = calibrated ? "_calibrated@" : "@";  // (GCC 12 -Wrestrict and "@" + s)
      at += FormatNumber(c.arl[a]);
      if (!calibrated) {
        const InControlTally t = Pooled(e.in_control);
        figures.push_back({"false_alarms_per_1000_" + spec.Name() + at,
                           1000.0 * static_cast<double>(t.alarms) / static_cast<double>(t.steps)});
      }
      for (const FaultShape shape : kShapes) {
        const DelaySummary d = SummariseDelays(WornJointDelays(e, shape, std::nullopt));
        const std::string name = spec.Name() + "_" + NameOf(shape) + at;
        figures.push_back(
            {"detected_" + name, static_cast<double>(d.detected) / static_cast<double>(d.runs)});
        figures.push_back({"median_delay_" + name, d.median});
      }
      long right = 0;
      for (const RunOutcome& r : e.runs) right += NamedJoint(r.delay) == r.run.joint - 1;
      figures.push_back({"isolated_" + spec.Name() + at,
                         static_cast<double>(right) / static_cast<double>(e.runs.size())});
    }
  }
}

// --- tables ----------------------------------------------------------------------------------

/// One monitor's traces and its outcomes at each ARL target.
struct MonitorOutcome {
  MonitorTraces traces;
  std::vector<TargetOutcome> targets;
};

/// Calls f(monitor, ARL index, "designed" or "calibrated", evaluation) for every evaluation.
template <typename F>
void ForEachEvaluation(const std::vector<MonitorOutcome>& monitors, F&& f) {
  for (const MonitorOutcome& m : monitors) {
    for (std::size_t a = 0; a < m.targets.size(); ++a) {
      f(m.traces.spec, a, std::string("designed"), m.targets[a].designed);
      f(m.traces.spec, a, std::string("calibrated"), m.targets[a].calibrated);
    }
  }
}

std::string Cell(const std::optional<long>& value) {
  return value ? std::to_string(*value) : std::string();
}

void WriteRunsTable(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                    const std::filesystem::path& path) {
  std::string text =
      "sequence,shape,fault_size,joint,onset,monitor,detector,statistic,arl_target,thresholds,"
      "delay_joint1,delay_joint2\n";
  ForEachEvaluation(monitors, [&](const MonitorSpec& spec, std::size_t a, const std::string& kind,
                                  const Evaluation& e) {
    for (const RunOutcome& r : e.runs) {
      text += std::to_string(r.sequence) + ',' + NameOf(r.run.shape) + ',' +
              FormatNumber(c.fault_sizes[r.run.size_index]) + ',' + std::to_string(r.run.joint) +
              ',' + std::to_string(r.run.onset) + ',' + spec.Name() + ',' + spec.DetectorName() +
              ',' + spec.StatisticName() + ',' + FormatNumber(c.arl[a]) + ',' + kind + ',' +
              Cell(r.delay[0]) + ',' + Cell(r.delay[1]) + '\n';
    }
  });
  WriteTextAtomically(path, text);
}

void WriteInControlTable(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                         const std::filesystem::path& path) {
  std::string text =
      "monitor,detector,statistic,arl_target,thresholds,joint,threshold_scale,steps,false_alarms,"
      "warmup_steps,warmup_false_alarms\n";
  ForEachEvaluation(monitors, [&](const MonitorSpec& spec, std::size_t a, const std::string& kind,
                                  const Evaluation& e) {
    for (std::size_t q = 0; q < kJoints; ++q) {
      const InControlTally& t = e.in_control[q];
      text += spec.Name() + ',' + spec.DetectorName() + ',' + spec.StatisticName() + ',' +
              FormatNumber(c.arl[a]) + ',' + kind + ',' + std::to_string(q + 1) + ',' +
              FormatNumber(e.scale[q]) + ',' + std::to_string(t.steps) + ',' +
              std::to_string(t.alarms) + ',' + std::to_string(t.warmup_steps) + ',' +
              std::to_string(t.warmup_alarms) + '\n';
    }
  });
  WriteTextAtomically(path, text);
}

/// Every in-control false alarm: where it happened, so that it can be set against the
/// temperature.
void WriteFalseAlarmTable(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                          const std::filesystem::path& path) {
  std::string text = "monitor,arl_target,thresholds,joint,sequence,execution\n";
  ForEachEvaluation(monitors, [&](const MonitorSpec& spec, std::size_t a, const std::string& kind,
                                  const Evaluation& e) {
    for (std::size_t q = 0; q < kJoints; ++q) {
      for (const auto& [sequence, execution] : e.in_control[q].at) {
        text += spec.Name() + ',' + FormatNumber(c.arl[a]) + ',' + kind + ',' +
                std::to_string(q + 1) + ',' + std::to_string(sequence) + ',' +
                std::to_string(execution) + '\n';
      }
    }
  });
  WriteTextAtomically(path, text);
}

/// Every monitor's statistic at every fault-free execution, in one column per monitor and joint:
/// what the thresholds were designed from and what they were applied to.
void WriteStatisticTable(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                         const std::filesystem::path& path) {
  std::string header = "sequence,execution";
  for (const MonitorOutcome& m : monitors) {
    for (int q = 1; q <= kJoints; ++q) {
      header += ',' + m.traces.spec.Name() + "_joint" + std::to_string(q);
    }
  }
  std::vector<std::vector<double>> rows;
  for (long s = 0; s < c.sequences; ++s) {
    for (long j = 0; j < c.executions; ++j) {
      std::vector<double> row = {static_cast<double>(s), static_cast<double>(j)};
      for (const MonitorOutcome& m : monitors) {
        for (const JointTrace& trace : m.traces.sequences[static_cast<std::size_t>(s)]) {
          row.push_back(trace.statistic(j));
        }
      }
      rows.push_back(std::move(row));
    }
  }
  WriteTable(path, header, rows);
}

/// Each sequence's drift and designed threshold per monitor, joint and ARL target.
void WriteDesignTable(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                      const std::filesystem::path& path) {
  std::string text = "monitor,joint,arl_target,sequence,drift,threshold,promise_withheld\n";
  for (const MonitorOutcome& m : monitors) {
    for (std::size_t a = 0; a < c.arl.size(); ++a) {
      for (std::size_t q = 0; q < kJoints; ++q) {
        for (std::size_t s = 0; s < m.traces.sequences.size(); ++s) {
          const DesignedCusum& d = m.traces.sequences[s][q].designs[a];
          text += m.traces.spec.Name() + ',' + std::to_string(q + 1) + ',' +
                  FormatNumber(c.arl[a]) + ',' + std::to_string(s) + ',' + FormatNumber(d.drift) +
                  ',' + FormatNumber(d.threshold) + ',' + (d.promise_withheld ? "1" : "0") + '\n';
        }
      }
    }
  }
  WriteTextAtomically(path, text);
}

void WriteTemperatureTable(const AlarmsConfig& c, const std::vector<SequencePlan>& plans,
                           const std::filesystem::path& path) {
  std::vector<std::vector<double>> rows;
  for (std::size_t s = 0; s < plans.size(); ++s) {
    for (long j = 0; j < c.executions; ++j) {
      const auto x = static_cast<double>(j);
      rows.push_back(
          {static_cast<double>(s), x, x * c.temperature.cycle_time, plans[s].temperature(x)});
    }
  }
  WriteTable(path, "sequence,execution,time,temperature", rows);
}

void WriteTables(const AlarmsConfig& c, const std::vector<MonitorOutcome>& monitors,
                 const std::vector<SequencePlan>& plans, const std::filesystem::path& out) {
  WriteTemperatureTable(c, plans, out / "temperature.csv");
  WriteInControlTable(c, monitors, out / "in_control.csv");
  WriteRunsTable(c, monitors, out / "runs.csv");
  WriteFalseAlarmTable(c, monitors, out / "false_alarms.csv");
  WriteStatisticTable(c, monitors, out / "statistics.csv");
  WriteDesignTable(c, monitors, out / "designs.csv");
}

// --- the study ---------------------------------------------------------------------------------

long ExecutionsPerSequence(const AlarmsConfig& c) {
  return c.executions + static_cast<long>(kShapes.size() * c.fault_sizes.size()) * c.horizon;
}

/// Refuses, before anything runs, too many executions in all or per sequence's memory: two
/// estimates and the bin means per joint and execution.
void CheckPlan(const AlarmsConfig& c, const StudyEnvironment& env) {
  const auto per_sequence = static_cast<double>(ExecutionsPerSequence(c));
  const std::string keys = "/sequences, /executions, /fault_sizes, /horizon";
  CheckPlannedWork(static_cast<double>(c.sequences) * per_sequence, 0.0, env, keys);
  const double bytes = 8.0 * kJoints *
                       (2.0 * static_cast<double>(c.common.density.grid_size) +
                        static_cast<double>(c.speed_bins) + 16.0);
  CheckPlannedWork(per_sequence, bytes, env, keys + ", /density/grid_size");
}

/// The (sequence, joint) commissionings whose diagnostics withhold the promise of target `a`.
long PromisesWithheld(const MonitorTraces& traces, std::size_t a) {
  long withheld = 0;
  for (const auto& sequence : traces.sequences) {
    for (const JointTrace& joint : sequence) withheld += joint.designs[a].promise_withheld;
  }
  return withheld;
}

nlohmann::ordered_json PlanJson(const AlarmsConfig& c, const std::vector<SequencePlan>& plans) {
  nlohmann::ordered_json starts = nlohmann::ordered_json::array();
  for (const SequencePlan& p : plans) starts.push_back(p.temperature.start_time);
  return {
      {"sequences", c.sequences}, {"executions", c.executions}, {"commissioning", c.commissioning},
      {"horizon", c.horizon},     {"warmup_end", WarmupEnd(c)}, {"fault_sizes", c.fault_sizes},
      {"arl_targets", c.arl},     {"start_times", starts}};
}

/// Every sequence simulated and traced by every monitor; the plans in `plans`.
std::vector<MonitorOutcome> TraceSequences(const AlarmsConfig& c, const StudyEnvironment& env,
                                           std::vector<SequencePlan>& plans) {
  const sim::Task& task = c.task.task;
  const sim::Reference reference(task);
  const double middle = c.temperature.ambient + c.temperature.warmup_rise / 2.0;
  const StudySetup setup =
      SetupFromPilot(c.common, c.speed_bins, SimulatePilot(env, c.common, task, reference, middle));
  std::vector<MonitorOutcome> monitors;
  for (const MonitorSpec& spec : Monitors()) monitors.push_back({{spec, {}}, {}});
  for (long s = 0; s < c.sequences; ++s) {
    plans.push_back(PlanSequence(c, s));
    auto traces = RunSequence(c, plans.back(), setup, task, reference, env);
    for (std::size_t m = 0; m < monitors.size(); ++m) {
      monitors[m].traces.sequences.push_back(std::move(traces[m]));
    }
  }
  return monitors;
}

StudyOutcome Run(const AlarmsConfig& c, const StudyEnvironment& env) {
  CheckPlan(c, env);
  std::vector<SequencePlan> plans;
  std::vector<MonitorOutcome> monitors = TraceSequences(c, env, plans);
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "alarms";
  s["plan"] = PlanJson(c, plans);
  nlohmann::ordered_json summaries;
  for (MonitorOutcome& m : monitors) {
    nlohmann::ordered_json per_target = nlohmann::ordered_json::array();
    for (std::size_t a = 0; a < c.arl.size(); ++a) {
      m.targets.push_back({Evaluate(c, m.traces, plans, a, {1.0, 1.0}),
                           Evaluate(c, m.traces, plans, a, CalibratedScales(c, m.traces, a))});
      per_target.push_back({{"arl_target", c.arl[a]},
                            {"promise_withheld", PromisesWithheld(m.traces, a)},
                            {"designed", EvaluationJson(c, m.targets[a].designed)},
                            {"calibrated", EvaluationJson(c, m.targets[a].calibrated)}});
    }
    summaries[m.traces.spec.Name()] = {{"detector", m.traces.spec.DetectorName()},
                                       {"statistic", m.traces.spec.StatisticName()},
                                       {"arl", per_target}};
    AddFigures(c, m.traces.spec, m.targets, outcome.figures);
  }
  s["monitors"] = summaries;
  WriteTables(c, monitors, plans, env.out);
  return outcome;
}

}  // namespace
}  // namespace alarms

StudyOutcome RunAlarms(const AlarmsConfig& c, const StudyEnvironment& env) {
  return alarms::Run(c, env);
}

}  // namespace repmon::experiments::studies
