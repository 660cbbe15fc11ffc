#include "alarms_monitors.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "repmon/error.hpp"

#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::experiments::studies::alarms {

std::string MonitorSpec::DetectorName() const {
  switch (detector) {
    case Detector::kHellingerRaw:
      return "hellinger_raw";
    case Detector::kHellingerWeighted:
      return "hellinger_weighted";
    case Detector::kTotalVariationWeighted:
      return "tv_weighted";
    case Detector::kSpeedBinned:
      return "speed_binned_mean";
  }
  return "";
}

std::vector<MonitorSpec> Monitors() {
  std::vector<MonitorSpec> out;
  for (const Statistic statistic : {Statistic::kConsecutive, Statistic::kReference}) {
    for (const Detector detector : kDetectors) out.push_back({detector, statistic});
  }
  return out;
}

std::vector<long> DesignedCusum::Alarms(const Eigen::VectorXd& values, long first,
                                        double scale) const {
  monitor::CusumOptions options;
  options.threshold = scale * threshold;
  options.reset_after_alarm = true;
  const monitor::CusumResult r = monitor::RunCusum(values, drift, options);
  std::vector<long> alarms;
  for (Eigen::Index k = 0; k < r.alarm.size(); ++k) {
    if (r.alarm(k)) alarms.push_back(first + k);
  }
  return alarms;
}

namespace {

const monitor::DensityEstimate& EstimateOf(const JointFeatures& f, Detector d) {
  return d == Detector::kHellingerRaw ? f.raw : f.weighted;
}

/// The density of the commissioning reference: the mixture (mean) of its executions' estimates,
/// all on the pilot's grid; with equal bandwidths, close to the estimate of their samples pooled
/// (each estimate is renormalised on the grid by itself).
monitor::DensityEstimate MeanEstimate(const std::vector<const JointFeatures*>& executions,
                                      Detector d) {
  monitor::DensityEstimate mean = EstimateOf(*executions.front(), d);
  mean.density.setZero();
  mean.bandwidth = 0.0;
  mean.sample_count = 0;
  for (const JointFeatures* f : executions) {
    const monitor::DensityEstimate& e = EstimateOf(*f, d);
    mean.density += e.density;
    mean.bandwidth += e.bandwidth;
    mean.sample_count += e.sample_count;
  }
  mean.density /= static_cast<double>(executions.size());
  mean.bandwidth /= static_cast<double>(executions.size());
  return mean;
}

/// A monitor's statistic on one joint of one sequence, commissioned on its first executions: the
/// consecutive statistic compares an execution with the one before (speed bins under the
/// covariance of all commissioning executions); the reference statistic compares it with the
/// first half's mean density or mean bin vector (under the first half's covariance), so that the
/// second half's values are out of sample, as the monitored executions' are.
class StatisticModel {
 public:
  StatisticModel(MonitorSpec spec, const std::vector<const JointFeatures*>& commissioning)
      : spec_(spec) {
    const std::size_t half = commissioning.size() / 2;
    const std::vector<const JointFeatures*> first(commissioning.begin(),
                                                  commissioning.begin() + static_cast<long>(half));
    const auto& basis = spec.statistic == Statistic::kReference ? first : commissioning;
    if (spec.detector != Detector::kSpeedBinned) {
      if (spec.statistic == Statistic::kReference) reference_ = MeanEstimate(first, spec.detector);
      return;
    }
    std::vector<Eigen::VectorXd> vectors;
    for (const JointFeatures* f : basis) vectors.push_back(f->binned);
    mahalanobis_.emplace(vectors);
    if (spec.statistic != Statistic::kReference) return;
    mean_ = Eigen::VectorXd::Zero(vectors.front().size());
    for (const Eigen::VectorXd& v : vectors) mean_ += v;
    mean_ /= static_cast<double>(vectors.size());
  }

  /// The statistic of execution `current`, `previous` being the execution before it.
  double operator()(const JointFeatures& previous, const JointFeatures& current) const {
    const bool consecutive = spec_.statistic == Statistic::kConsecutive;
    if (spec_.detector == Detector::kSpeedBinned) {
      return (*mahalanobis_)(consecutive ? previous.binned : mean_, current.binned);
    }
    const monitor::Metric metric = spec_.detector == Detector::kTotalVariationWeighted
                                       ? monitor::Metric::kTotalVariation
                                       : monitor::Metric::kHellinger;
    return monitor::Distance(consecutive ? EstimateOf(previous, spec_.detector) : reference_,
                             EstimateOf(current, spec_.detector), metric);
  }

  /// Where the commissioning values that set the drift and threshold start: the first
  /// increment, or the first execution of the second half.
  long NominalStart(long commissioning) const {
    return spec_.statistic == Statistic::kConsecutive ? 1 : commissioning / 2;
  }

 private:
  MonitorSpec spec_;
  monitor::DensityEstimate reference_;
  std::optional<monitor::MahalanobisDistance> mahalanobis_;
  Eigen::VectorXd mean_;
};

/// The statistic at executions from..to-1 of `series` (from >= 1).
Eigen::VectorXd StatisticsOf(const StatisticModel& model,
                             const std::vector<const JointFeatures*>& series, long from, long to) {
  Eigen::VectorXd out(to - from);
  for (long j = from; j < to; ++j) {
    out(j - from) =
        model(*series[static_cast<std::size_t>(j - 1)], *series[static_cast<std::size_t>(j)]);
  }
  return out;
}

/// The statistic between every two commissioning executions (model(i, k): k after i).
Eigen::MatrixXd CommissioningDistances(const StatisticModel& model,
                                       const std::vector<const JointFeatures*>& series, long n) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (long k = 0; k < n; ++k) {
    for (long i = 0; i < n; ++i) {
      if (i != k)
        d(i, k) = model(*series[static_cast<std::size_t>(i)], *series[static_cast<std::size_t>(k)]);
    }
  }
  return d;
}

/// The drift and threshold for `arl` from the commissioning statistics `nominal`: the resampled
/// design draws the consecutive statistic from the commissioning executions (`distances`), the
/// reference statistic independently from its values; the other designs take them as i.i.d.
DesignedCusum DesignCusum(const AlarmsConfig& c, MonitorSpec spec, const Eigen::VectorXd& nominal,
                          const Eigen::MatrixXd& distances, double arl) {
  const monitor::Drift drift = monitor::DriftFromNominal(nominal, nominal.size(), c.kappa);
  if (c.arl_method != monitor::ArlMethod::kResampled) {
    return {drift.Value(), monitor::DesignThreshold(nominal, drift.Value(), arl, c.arl_method,
                                                    static_cast<int>(c.arl_states))};
  }
  monitor::SimulationDesignOptions options;
  options.seed = c.common.seed;
  if (spec.statistic == Statistic::kConsecutive) {
    const monitor::ConsecutiveDistanceModel model({{distances, drift.Value()}}, {});
    return {drift.Value(), monitor::DesignBySimulation(model, arl, options).threshold};
  }
  const monitor::IndependentDrawModel model(nominal, drift.Value());
  return {drift.Value(), monitor::DesignBySimulation(model, arl, options).threshold};
}

/// InputError naming the first execution (values(0) is execution `first`) without a finite
/// statistic: a speed bin that this execution leaves with too few samples, say.
void CheckFinite(const Eigen::VectorXd& values, long first, const MonitorSpec& spec) {
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values(k))) {
      throw InputError("execution " + std::to_string(first + k) + " has no finite " + spec.Name() +
                       " statistic (for the speed bins: a bin it leaves with too "
                       "few samples; try fewer `speed_bins`)");
    }
  }
}

}  // namespace

JointTrace TraceJoint(const AlarmsConfig& c, MonitorSpec spec,
                      const std::vector<ExecutionFeatures>& features, std::size_t joint,
                      const std::vector<FaultRun>& runs) {
  const long n = c.commissioning, length = c.executions;
  std::vector<const JointFeatures*> series;
  for (long j = 0; j < length; ++j) series.push_back(&features[static_cast<std::size_t>(j)][joint]);
  const StatisticModel model(spec,
                             std::vector<const JointFeatures*>(series.begin(), series.begin() + n));
  const Eigen::VectorXd nominal =
      StatisticsOf(model, series, std::max(1L, model.NominalStart(n)), n);
  const Eigen::VectorXd monitored = StatisticsOf(model, series, n, length);
  CheckFinite(monitored, n, spec);
  JointTrace trace;
  trace.statistic = Eigen::VectorXd::Constant(length, std::nan(""));
  trace.statistic.segment(n - nominal.size(), nominal.size()) = nominal;
  trace.statistic.tail(length - n) = monitored;
  const Eigen::MatrixXd distances =
      c.arl_method == monitor::ArlMethod::kResampled && spec.statistic == Statistic::kConsecutive
          ? CommissioningDistances(model, series, n)
          : Eigen::MatrixXd();
  for (const double arl : c.arl) {
    trace.designs.push_back(DesignCusum(c, spec, nominal, distances, arl));
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const long onset = runs[r].onset;
    std::vector<const JointFeatures*> faulty(series.begin(), series.begin() + onset);
    const std::size_t base =
        static_cast<std::size_t>(length) + r * static_cast<std::size_t>(c.horizon);
    for (long k = 0; k < c.horizon; ++k) {
      faulty.push_back(&features[base + static_cast<std::size_t>(k)][joint]);
    }
    Eigen::VectorXd values(onset + c.horizon - n);
    values << monitored.head(onset - n), StatisticsOf(model, faulty, onset, onset + c.horizon);
    CheckFinite(values, n, spec);
    trace.runs.push_back(std::move(values));
  }
  return trace;
}

}  // namespace repmon::experiments::studies::alarms
