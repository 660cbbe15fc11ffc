// The weights study (Ex. 4.1, Fig. 5): synchronised runs without and with wear under random
// temperature, per-sample class statistics against speed, the worst-case envelope, Fisher
// weights, and the Ceres fit of the sech-tanh weighting.

#include <cmath>

#include "repmon/experiments/weights_fit.hpp"
#include "repmon/monitor/discriminant.hpp"
#include "repmon/monitor/sech_tanh_fit.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

LabelledRuns SimulateWeights(const WeightsConfig& c, const StudyEnvironment& env) {
  const sim::Reference reference(c.design.task.task);
  std::vector<Job> jobs;
  LabelledRuns runs;
  for (long k = 0; k < 2 * c.design.runs_per_class; ++k) {
    const bool faulty = k >= c.design.runs_per_class;
    jobs.push_back(PlannedJobAtRandomTemperature(c.common, c.design.task.task, reference,
                                                 jobs.size(), c.design.temperature_low, c.delta_t,
                                                 faulty ? c.fault_wear : 0.0));
    runs.labels.push_back(std::to_string(k));
    runs.faulty.push_back(faulty);
  }
  runs.value.resize(jobs.size());
  runs.speed.resize(jobs.size());
  const int joint = c.common.monitored_joint;
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    runs.value[j] = MonitoredTorque(e, joint);
    runs.speed[j] = e.dphi.col(joint - 1);
  });
  return runs;
}

/// The study's analysis is `repmon weights`' on the simulated runs (synchronised statistics).
WeightsFit Analyse(const WeightsConfig& c, const LabelledRuns& runs, const StudyEnvironment& env) {
  WeightsFitOptions options;
  options.bins = c.envelope;
  options.statistics = WeightStatistics::kSynchronised;
  return FitWeights(runs, options, env.name);
}

void WriteWeightsTables(const WeightsFit& a, const std::filesystem::path& out) {
  const monitor::WorstCaseEnvelope& envelope = a.envelope;
  std::vector<std::vector<double>> rows;
  for (Eigen::Index b = 0; b < envelope.bin_center.size(); ++b) {
    rows.push_back({envelope.bin_center(b), envelope.mean_difference(b), envelope.total_variance(b),
                    envelope.weight(b), a.scaled(b), a.fit.weighting(envelope.bin_center(b)),
                    static_cast<double>(envelope.sample_count(b))});
  }
  WriteTable(out / "weights_by_speed.csv",
             "speed,worst_mean_difference,worst_total_variance,worst_case_weight,scaled_weight,"
             "fitted_weight,samples",
             rows);
  rows.clear();
  const Eigen::VectorXd fisher = monitor::FisherWeights(a.fault_free, a.faulty);
  for (Eigen::Index i = 0; i < a.mean_speed.size(); ++i) {
    rows.push_back({a.mean_speed(i), a.faulty.mean(i) - a.fault_free.mean(i),
                    a.faulty.variance(i) + a.fault_free.variance(i), fisher(i)});
  }
  WriteTable(out / "class_statistics.csv", "speed,mean_difference,total_variance,fisher_weight",
             rows);
}

StudyOutcome Summarise(const WeightsConfig& c, const WeightsFit& a) {
  const monitor::SechTanhFitSummary& fit = a.fit;
  const monitor::SechTanhWeighting& fitted = fit.weighting;
  const auto band = fitted.HalfMaximumBand();
  const double peak_speed = fitted.PeakSpeed();
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "weights";
  s["runs_per_class"] = c.design.runs_per_class;
  s["alpha"] = fitted.alpha;
  s["beta"] = fitted.beta;
  s["amplitude"] = fitted.amplitude;
  s["alpha_stderr"] = fit.alpha_stderr;
  s["beta_stderr"] = fit.beta_stderr;
  s["amplitude_stderr"] = fit.amplitude_stderr;
  s["peak_speed"] = peak_speed;
  s["half_max_band"] = {band.first, band.second};
  s["fit_cost"] = fit.final_cost;
  s["fit_points"] = fit.point_count;
  s["fit_termination"] = fit.termination;
  outcome.figures = {{"alpha", fitted.alpha},
                     {"beta", fitted.beta},
                     {"alpha_stderr", fit.alpha_stderr},
                     {"beta_stderr", fit.beta_stderr},
                     {"peak_speed", peak_speed},
                     {"half_max_low", band.first},
                     {"half_max_high", band.second},
                     {"fit_cost", fit.final_cost}};
  return outcome;
}

}  // namespace

StudyOutcome RunWeights(const WeightsConfig& c, const StudyEnvironment& env) {
  // Torque and speed of every recorded sample of every run.
  const sim::Reference reference(c.design.task.task);
  const sim::SimulationSetup& setup = c.common.simulation.setup;
  const double recorded = sim::RecordedSampleCount(setup, reference);
  CheckPlannedWork(2.0 * static_cast<double>(c.design.runs_per_class), 16.0 * recorded, env,
                   "/runs_per_class");
  const LabelledRuns runs = SimulateWeights(c, env);
  const WeightsFit analysis = Analyse(c, runs, env);
  WriteWeightsTables(analysis, env.out);
  return Summarise(c, analysis);
}

}  // namespace repmon::experiments::studies
