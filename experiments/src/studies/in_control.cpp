// in-control: does a threshold keep its promise? Fault-free sequences at a temperature past its
// warm-up are cut into commissioning windows; on each, every monitor designs a drift and a
// threshold per ARL target by the gamma design, the resampled executions (within the chosen
// neighbourhood, and among all: exchangeable) and (short windows) the guaranteed design, and
// runs the chart, restarted after each alarm, on all the other
// sequences. The steps per alarm there estimate that commissioning's conditional in-control ARL;
// over the windows, their distribution is what a user who commissions once can expect.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>

#include "in_control_windows.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/random.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace in_control {
namespace {

sim::TemperatureProfile TemperatureOf(const InControlConfig& c, long sequence) {
  RandomStream draw(
      DeriveSeed(DeriveSeed(c.common.seed, kSequenceStream), static_cast<std::uint64_t>(sequence)));
  sim::TemperatureProfile profile = c.temperature;
  profile.start_time += c.start_time_spread * draw.Uniform();
  return profile;
}

long KeptPerSequence(const InControlConfig& c) {
  return c.executions - c.settle;
}

/// The steps each window's chart runs on: every other sequence's consecutive statistics.
long HeldOutSteps(const InControlConfig& c) {
  return (c.sequences - 1) * (KeptPerSequence(c) - 1);
}

/// Run lengths a window's CARL at `target` rests on when it is near the target: below about 100
/// its relative error (1/sqrt of the count) misclassifies the windows near the target, which
/// pulls the share reaching it toward one half (docs/method.md, "Measured: the in-control study").
constexpr double kWantedRunLengthsPerCarl = 100.0;

/// One line on stderr, before anything runs, when the plan measures the CARLs too coarsely.
void WarnOfCoarseCarls(const InControlConfig& c, const StudyEnvironment& env) {
  const double largest = *std::max_element(c.arl.begin(), c.arl.end());
  const double run_lengths = static_cast<double>(HeldOutSteps(c)) / largest;
  if (run_lengths >= kWantedRunLengthsPerCarl) return;
  std::cerr << "run " << env.name << ": warning: a window's CARL at ARL " << FormatNumber(largest)
            << " rests on about " << FormatNumber(std::floor(run_lengths))
            << " run lengths (fewer than " << FormatNumber(kWantedRunLengthsPerCarl)
            << "), so the shares reaching the target lean toward one half; more /sequences or "
               "/executions give more\n";
}

/// Simulates every sequence's executions from `settle` on (an execution depends on its own
/// seed and temperature only, so the warm-up need not run) and keeps their features.
Features SimulateSequences(const InControlConfig& c, const std::vector<sim::TemperatureProfile>& t,
                           const StudyEnvironment& env) {
  const sim::Task& task = c.task.task;
  const sim::Reference reference(task);
  const double middle = c.temperature.ambient + c.temperature.warmup_rise / 2.0;
  const alarms::StudySetup setup = alarms::SetupFromPilot(
      c.common, c.speed_bins, SimulatePilot(env, c.common, task, reference, middle));
  const long kept = KeptPerSequence(c);
  std::vector<Job> jobs;
  for (long s = 0; s < c.sequences; ++s) {
    for (long j = c.settle; j < c.executions; ++j) {
      Job job{&c.common.simulation.setup, &task, &reference, {}};
      job.conditions.seed = ExecutionSeed(c.common.seed, s * c.executions + j);
      job.conditions.temperature = t[static_cast<std::size_t>(s)](static_cast<double>(j));
      job.conditions.wear = sim::Vector2::Zero();
      jobs.push_back(job);
    }
  }
  Features features(static_cast<std::size_t>(c.sequences),
                    std::vector<ExecutionFeatures>(static_cast<std::size_t>(kept)));
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    features[j / static_cast<std::size_t>(kept)][j % static_cast<std::size_t>(kept)] =
        alarms::Features(e, c.common, setup);
  });
  return features;
}

/// The windows, short ones first: per length, per sequence, one after another from `settle`.
std::vector<Window> WindowsOf(const InControlConfig& c) {
  std::vector<Window> out;
  for (const long length : {c.commissioning, c.long_commissioning}) {
    if (length == 0) continue;
    for (long s = 0; s < c.sequences; ++s) {
      for (long w = 0; w < c.windows; ++w) out.push_back({s, w * length, length});
    }
  }
  return out;
}

/// Per monitor, its commissioning-free statistic on every sequence (empty for the others).
std::vector<HeldOutStreams> CacheStreams(const std::vector<MonitorSpec>& monitors,
                                         const Features& features, int threads) {
  std::vector<HeldOutStreams> out(monitors.size());
  for (std::size_t m = 0; m < monitors.size(); ++m) {
    if (monitors[m].IsCommissioningFree()) {
      out[m].resize(features.size());
    }
  }
  const auto count = static_cast<long>(monitors.size() * features.size() * kJoints);
  ParallelFor(count, threads, [&](long t) {
    const auto q = static_cast<std::size_t>(t % kJoints);
    const auto s = static_cast<std::size_t>(t / kJoints) % features.size();
    const auto m = static_cast<std::size_t>(t / kJoints) / features.size();
    if (out[m].empty()) return;
    std::vector<const alarms::JointFeatures*> series;
    for (const ExecutionFeatures& e : features[s]) series.push_back(&e[q]);
    const alarms::StatisticModel model(monitors[m], {});
    out[m][s][q] = alarms::StatisticsOf(model, series, 1, static_cast<long>(series.size()));
  });
  return out;
}

/// Every (window, monitor, joint), each in a slot of its own; progress on stderr every 10 s.
std::vector<WindowOutcome> StudyWindows(const InControlConfig& c,
                                        const std::vector<MonitorSpec>& monitors,
                                        const Features& features, const StudyEnvironment& env) {
  const std::vector<Window> windows = WindowsOf(c);
  const std::vector<HeldOutStreams> cached = CacheStreams(monitors, features, env.threads);
  const long count = static_cast<long>(windows.size() * monitors.size() * kJoints);
  std::vector<WindowOutcome> out(static_cast<std::size_t>(count));
  std::atomic<long> finished{0};
  ProgressLine progress("run " + env.name, "commissionings designed and run", count, env.quiet);
  const std::uint64_t designs = DeriveSeed(c.common.seed, kDesignStream);
  ParallelFor(
      count, env.threads,
      [&](long t) {
        if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
        const auto q = static_cast<std::size_t>(t % kJoints);
        const auto m = static_cast<std::size_t>(t / kJoints) % monitors.size();
        const Window& w = windows[static_cast<std::size_t>(t / kJoints) / monitors.size()];
        try {
          out[static_cast<std::size_t>(t)] =
              StudyWindow(c, monitors[m], q, w, features, cached[m],
                          DeriveSeed(designs, static_cast<std::uint64_t>(t)), env.stop);
        } catch (const InputError& e) {
          throw InputError(env.name + ": " + monitors[m].Name() + " on joint " +
                           std::to_string(q + 1) + " of sequence " +
                           std::to_string(w.sequence + 1) + ": " + e.message());
        }
        out[static_cast<std::size_t>(t)].monitor = m;
        ++finished;
      },
      [&](long) { progress.Update(finished.load()); });
  return out;
}

// --- summaries ----------------------------------------------------------------------------------

/// The charts of one monitor, window length, design and target, over their windows, with the
/// designed ones whose promise the diagnostics withhold (Chart::promise_withheld).
nlohmann::ordered_json ChartsJson(const InControlConfig& c, const std::vector<const Chart*>& charts,
                                  double target) {
  std::vector<double> run_lengths, thresholds, neighbours;
  long steps = 0, alarms = 0, refused = 0, reached = 0, reached_tolerance = 0, withheld = 0;
  for (const Chart* chart : charts) {
    if (!chart->Designed()) {
      ++refused;
      continue;
    }
    withheld += chart->promise_withheld;
    const double carl = chart->MeasuredRunLength();
    run_lengths.push_back(carl);
    thresholds.push_back(chart->threshold);
    if (chart->neighbours >= 0) neighbours.push_back(static_cast<double>(chart->neighbours));
    steps += chart->steps;
    alarms += chart->alarms;
    reached += carl >= target;
    reached_tolerance += carl >= 0.8 * target;
  }
  nlohmann::ordered_json out = {{"arl_target", target},
                                {"commissionings", static_cast<long>(charts.size())},
                                {"refused", refused},
                                {"promise_withheld", withheld}};
  if (run_lengths.empty()) return out;
  std::sort(run_lengths.begin(), run_lengths.end());
  std::sort(thresholds.begin(), thresholds.end());
  const auto designed = static_cast<double>(run_lengths.size());
  const auto [low, high] = monitor::PoissonMeanInterval(alarms, c.confidence);
  const auto total = static_cast<double>(steps);
  out["conditional_arl_median"] = Nullable(monitor::SortedQuantile(run_lengths, 0.5));
  out["conditional_arl_q10"] = Nullable(monitor::SortedQuantile(run_lengths, 0.1));
  out["conditional_arl_q90"] = Nullable(monitor::SortedQuantile(run_lengths, 0.9));
  out["share_reaching_target"] = static_cast<double>(reached) / designed;
  out["share_reaching_80_percent"] = static_cast<double>(reached_tolerance) / designed;
  out["pooled_steps"] = steps;
  out["pooled_false_alarms"] = alarms;
  out["pooled_run_length"] =
      Nullable(alarms > 0 ? total / static_cast<double>(alarms) : std::nan(""));
  out["pooled_run_length_lower"] = Nullable(total / high);
  out["pooled_run_length_upper"] = Nullable(low > 0.0 ? total / low : std::nan(""));
  out["threshold_median"] = monitor::SortedQuantile(thresholds, 0.5);
  if (!neighbours.empty()) {
    std::sort(neighbours.begin(), neighbours.end());
    out["neighbours_median"] = monitor::SortedQuantile(neighbours, 0.5);  // 0: all
  }
  return out;
}

/// Per monitor and window length: the diagnostics' verdicts and each design's charts.
nlohmann::ordered_json MonitorJson(const InControlConfig& c, std::size_t m, long length,
                                   const std::vector<WindowOutcome>& outcomes) {
  long windows = 0, flagged = 0, trending = 0, not_exchangeable = 0;
  std::vector<Design> designs;
  for (const WindowOutcome& o : outcomes) {
    if (o.monitor != m || o.window.length != length) continue;
    ++windows;
    flagged += o.Flagged();
    trending += o.diagnostics.Trends();
    not_exchangeable += o.exchangeability && o.exchangeability->Trends();
    for (const Chart& chart : o.charts) {
      if (std::find(designs.begin(), designs.end(), chart.design) == designs.end()) {
        designs.push_back(chart.design);
      }
    }
  }
  nlohmann::ordered_json out = {{"commissioning", length},
                                {"commissionings", windows},
                                {"flagged", flagged},
                                {"statistic_trends", trending},
                                {"distance_to_first_trends", not_exchangeable}};
  for (const Design design : designs) {
    nlohmann::ordered_json per_target = nlohmann::ordered_json::array();
    for (std::size_t a = 0; a < c.arl.size(); ++a) {
      std::vector<const Chart*> charts;
      for (const WindowOutcome& o : outcomes) {
        if (o.monitor != m || o.window.length != length) continue;
        for (const Chart& chart : o.charts) {
          if (chart.design == design && chart.target == a) charts.push_back(&chart);
        }
      }
      per_target.push_back(ChartsJson(c, charts, c.arl[a]));
    }
    out[NameOf(design)] = per_target;
  }
  return out;
}

void AddFigures(const InControlConfig& c, const std::string& monitor,
                const nlohmann::ordered_json& per_length, KeyFigures& figures) {
  for (const auto& [design, per_target] : per_length.items()) {
    if (!per_target.is_array()) continue;
    for (std::size_t a = 0; a < c.arl.size(); ++a) {
      const nlohmann::ordered_json& t = per_target[a];
      if (!t.contains("share_reaching_target")) continue;
      std::string name = monitor + "_" + design + "_n" +
                         std::to_string(per_length["commissioning"].get<long>()) + "@";
      name += FormatNumber(c.arl[a]);
      figures.push_back(
          {"share_reaching_target_" + name, t["share_reaching_target"].get<double>()});
      const auto& pooled = t["pooled_run_length"];
      figures.push_back(
          {"pooled_run_length_" + name, pooled.is_null() ? std::nan("") : pooled.get<double>()});
    }
  }
}

// --- tables -------------------------------------------------------------------------------------

void WriteWindowTable(const InControlConfig& c, const std::vector<MonitorSpec>& monitors,
                      const std::vector<WindowOutcome>& outcomes,
                      const std::filesystem::path& path) {
  std::string body =
      "monitor,joint,sequence,first_execution,commissioning,design,arl_target,drift,threshold,"
      "neighbours,steps,false_alarms,lag1_autocorrelation,trend_p_value,trend_slope_upper,"
      "distance_to_first_trend_p_value,flagged,promise_withheld\n";
  for (const WindowOutcome& o : outcomes) {
    const std::string exchangeability =
        o.exchangeability ? FormatNumber(o.exchangeability->trend_p_value) : "nan";
    const std::string window = monitors[o.monitor].Name() + ',' + std::to_string(o.joint + 1) +
                               ',' + std::to_string(o.window.sequence + 1) + ',' +
                               std::to_string(c.settle + o.window.first) + ',' +
                               std::to_string(o.window.length) + ',';
    for (const Chart& chart : o.charts) {
      body += window + NameOf(chart.design) + ',' + FormatNumber(c.arl[chart.target]) + ',' +
              FormatNumber(chart.drift) + ',' + FormatNumber(chart.threshold) + ',' +
              std::to_string(chart.neighbours) + ',' + std::to_string(chart.steps) + ',' +
              std::to_string(chart.alarms) + ',' +
              FormatNumber(o.diagnostics.lag1_autocorrelation) + ',' +
              FormatNumber(o.diagnostics.trend_p_value) + ',' +
              FormatNumber(o.diagnostics.trend_slope_high) + ',' + exchangeability + ',' +
              (o.Flagged() ? "1" : "0") + ',' + (chart.promise_withheld ? "1" : "0") + '\n';
    }
  }
  WriteTextAtomically(path, body);
}

void WriteTemperatureTable(const InControlConfig& c, const std::vector<sim::TemperatureProfile>& t,
                           const std::filesystem::path& path) {
  std::string body = "sequence,execution,temperature\n";
  for (std::size_t s = 0; s < t.size(); ++s) {
    for (long j = c.settle; j < c.executions; j += 10) {
      body += std::to_string(s + 1) + ',' + std::to_string(j) + ',' +
              FormatNumber(t[s](static_cast<double>(j))) + '\n';
    }
  }
  WriteTextAtomically(path, body);
}

// --- the study ---------------------------------------------------------------------------------

/// Refuses, before anything runs, too many executions or more memory than allowed: every kept
/// execution's two estimates and bin means per joint stay until the end.
void CheckPlan(const InControlConfig& c, const StudyEnvironment& env) {
  const double kept = static_cast<double>(c.sequences) * static_cast<double>(KeptPerSequence(c));
  const double bytes = 8.0 * kJoints *
                       (2.0 * static_cast<double>(c.common.density.grid_size) +
                        static_cast<double>(c.speed_bins) + 16.0);
  CheckPlannedWork(kept, bytes, env, "/sequences, /executions, /settle, /density/grid_size");
}

StudyOutcome Run(const InControlConfig& c, const StudyEnvironment& env) {
  CheckPlan(c, env);
  WarnOfCoarseCarls(c, env);
  std::vector<sim::TemperatureProfile> temperatures;
  for (long s = 0; s < c.sequences; ++s) temperatures.push_back(TemperatureOf(c, s));
  const Features features = SimulateSequences(c, temperatures, env);
  const std::vector<MonitorSpec> monitors = alarms::Monitors();
  const std::vector<WindowOutcome> outcomes = StudyWindows(c, monitors, features, env);
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "in-control";
  nlohmann::ordered_json starts = nlohmann::ordered_json::array();
  for (const sim::TemperatureProfile& t : temperatures) starts.push_back(t.start_time);
  s["plan"] = {{"sequences", c.sequences}, {"executions", c.executions},
               {"settle", c.settle},       {"windows", c.windows},
               {"arl_targets", c.arl},     {"held_out_steps_per_window", HeldOutSteps(c)},
               {"start_times", starts}};
  nlohmann::ordered_json summaries;
  for (std::size_t m = 0; m < monitors.size(); ++m) {
    nlohmann::ordered_json per_length = nlohmann::ordered_json::array();
    for (const long length : {c.commissioning, c.long_commissioning}) {
      if (length == 0) continue;
      per_length.push_back(MonitorJson(c, m, length, outcomes));
      AddFigures(c, monitors[m].Name(), per_length.back(), outcome.figures);
    }
    summaries[monitors[m].Name()] = {{"detector", monitors[m].DetectorName()},
                                     {"statistic", monitors[m].StatisticName()},
                                     {"windows", per_length}};
  }
  s["monitors"] = summaries;
  WriteWindowTable(c, monitors, outcomes, env.out / "windows.csv");
  WriteTemperatureTable(c, temperatures, env.out / "temperatures.csv");
  return outcome;
}

}  // namespace
}  // namespace in_control

StudyOutcome RunInControl(const InControlConfig& c, const StudyEnvironment& env) {
  return in_control::Run(c, env);
}

}  // namespace repmon::experiments::studies
