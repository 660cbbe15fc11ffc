// The weights study (Ex. 4.1, Fig. 5): synchronised runs without and with wear under random
// temperature, per-sample class statistics against speed, the worst-case envelope, Fisher
// weights, and the Ceres fit of the sech-tanh weighting.

#include "repmon/experiments/errors.hpp"
#include "repmon/monitor/discriminant.hpp"
#include "repmon/monitor/sech_tanh_fit.hpp"
#include "repmon/sim/random.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunWeights(JsonObject& config, const StudyEnvironment& env) {
  const CommonConfig common = ParseCommon(config);
  const sim::Task task = LoadStudyTask(config, "task", env);
  const sim::Reference reference(task);
  const long runs = config.Integer("runs_per_class", 100);
  if (runs < 2) config.Fail("runs_per_class", "expected at least 2 runs per class");
  const double t_low = config.Number("temperature_low", 30.0);
  const double delta_t = config.Number("delta_t", 40.0);
  if (!(delta_t >= 0.0)) config.Fail("delta_t", "expected a value >= 0");
  const double fault_wear = config.Number("fault_wear", 35.0);
  monitor::WorstCaseOptions envelope_options;
  envelope_options.bins = config.Integer("speed_bins", 60);
  const auto range = config.NumberArray("speed_range", {-300.0, 300.0}, 2);
  envelope_options.speed_min = range[0];
  envelope_options.speed_max = range[1];
  envelope_options.min_samples_per_bin = config.Integer("min_samples_per_bin", 5);
  std::string why;
  if (!envelope_options.IsValid(&why)) config.Fail("speed_bins", why);

  config.RejectUnknownKeys();
  if (env.validate_only) return {};

  std::vector<Job> jobs;
  for (long c = 0; c < 2 * runs; ++c) {
    Job job{&common.setup, &task, &reference, {}};
    job.conditions.seed = ExecutionSeedOf(common.seed, jobs.size());
    sim::RandomStream draw(sim::DeriveSeed(job.conditions.seed, 100));
    job.conditions.temperature = t_low + delta_t * draw.Uniform();
    job.conditions.wear = sim::Vector2::Zero();
    job.conditions.wear(common.joint - 1) = c < runs ? 0.0 : fault_wear;
    jobs.push_back(job);
  }
  // The runs are synchronised (one task, one sample clock), so keep torque and speed per run.
  const Eigen::Index samples =
      static_cast<Eigen::Index>(
          std::floor(reference.Duration() * common.setup.controller.sample_rate + 1e-9)) /
          common.setup.output_decimation +
      1;
  Eigen::MatrixXd torque(2 * runs, samples);
  Eigen::MatrixXd speed(2 * runs, samples);
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    torque.row(static_cast<Eigen::Index>(j)) = MonitoredTorque(e, common.joint).transpose();
    speed.row(static_cast<Eigen::Index>(j)) = e.dphi.col(common.joint - 1).transpose();
  });
  const monitor::ClassStatistics c0 = monitor::ComputeClassStatistics(torque.topRows(runs));
  const monitor::ClassStatistics c1 = monitor::ComputeClassStatistics(torque.bottomRows(runs));
  const Eigen::VectorXd mean_speed = speed.colwise().mean().transpose();
  const monitor::WorstCaseEnvelope envelope =
      monitor::ComputeWorstCaseEnvelope(c0, c1, mean_speed, envelope_options);
  const Eigen::VectorXd fisher = monitor::FisherWeights(c0, c1);

  // Fit to the worst-case weights, scaled to a largest magnitude of 1.
  double largest = 0.0;
  for (double w : envelope.weight) {
    if (std::isfinite(w)) largest = std::max(largest, std::abs(w));
  }
  if (!(largest > 0.0)) throw InputError(env.name + ": no speed bin has a usable weight");
  const Eigen::VectorXd scaled = envelope.weight / largest;
  monitor::SechTanhFitOptions fit_options;
  const monitor::SechTanhFitSummary fit =
      monitor::FitSechTanh(envelope.bin_center, scaled, fit_options);
  const monitor::SechTanhWeighting& fitted = fit.weighting;
  const auto band = fitted.HalfMaximumBand();

  std::vector<std::vector<double>> bin_rows;
  for (Eigen::Index b = 0; b < envelope.bin_center.size(); ++b) {
    bin_rows.push_back({envelope.bin_center(b), envelope.mean_difference(b),
                        envelope.total_variance(b), envelope.weight(b), scaled(b),
                        fitted(envelope.bin_center(b)),
                        static_cast<double>(envelope.sample_count(b))});
  }
  WriteTable(env.out / "weights_by_speed.csv",
             "speed,worst_mean_difference,worst_total_variance,worst_case_weight,scaled_weight,"
             "fitted_weight,samples",
             bin_rows);
  std::vector<std::vector<double>> sample_rows;
  for (Eigen::Index i = 0; i < mean_speed.size(); ++i) {
    sample_rows.push_back(
        {mean_speed(i), c1.mean(i) - c0.mean(i), c1.variance(i) + c0.variance(i), fisher(i)});
  }
  WriteTable(env.out / "class_statistics.csv", "speed,mean_difference,total_variance,fisher_weight",
             sample_rows);

  nlohmann::ordered_json summary;
  summary["study"] = "weights";
  summary["runs_per_class"] = runs;
  summary["alpha"] = fitted.alpha;
  summary["beta"] = fitted.beta;
  summary["amplitude"] = fitted.amplitude;
  summary["alpha_stderr"] = fit.alpha_stderr;
  summary["beta_stderr"] = fit.beta_stderr;
  summary["amplitude_stderr"] = fit.amplitude_stderr;
  summary["peak_speed"] = fitted.PeakSpeed();
  summary["half_max_band"] = {band.first, band.second};
  summary["fit_cost"] = fit.final_cost;
  summary["fit_points"] = fit.point_count;
  summary["fit_termination"] = fit.termination;
  return summary;
}

}  // namespace repmon::experiments::studies
