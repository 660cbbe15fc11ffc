#include "alarms_monitors.hpp"

#include <cmath>
#include <string>

#include "repmon/error.hpp"

#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/monitor/threshold_design.hpp"
#include "study_support.hpp"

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

}  // namespace

StudySetup SetupFromPilot(const CommonConfig& common, long speed_bins,
                          const sim::Execution& pilot) {
  StudySetup setup;
  for (int q = 1; q <= kJoints; ++q) {
    setup[q - 1] = {PilotGrid(MonitoredTorque(pilot, q), common.density),
                    PilotGrid(WeightedTorque(pilot, q, common.weighting), common.density),
                    PilotSpeedBins(pilot.dphi.col(q - 1), speed_bins)};
  }
  return setup;
}

ExecutionFeatures Features(const sim::Execution& e, const CommonConfig& common,
                           const StudySetup& setup) {
  ExecutionFeatures out;
  const monitor::DensityOptions& options = common.density.options;
  for (int q = 1; q <= kJoints; ++q) {
    const JointSetup& s = setup[q - 1];
    const Eigen::VectorXd raw = MonitoredTorque(e, q);
    out[q - 1] = {
        monitor::EstimateDensity(raw, s.raw_grid, options),
        monitor::EstimateDensity(WeightedTorque(e, q, common.weighting), s.weighted_grid, options),
        monitor::SpeedBinnedMean(raw, e.dphi.col(q - 1), s.bins)};
  }
  return out;
}

StatisticModel::StatisticModel(MonitorSpec spec,
                               const std::vector<const JointFeatures*>& commissioning)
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

double StatisticModel::operator()(const JointFeatures& previous,
                                  const JointFeatures& current) const {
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

Eigen::MatrixXd CommissioningDistances(const MonitorSpec& spec, const StatisticModel& model,
                                       const std::vector<const JointFeatures*>& series, long n) {
  if (spec.detector == Detector::kSpeedBinned) {
    std::vector<Eigen::VectorXd> vectors;
    for (long k = 0; k < n; ++k) vectors.push_back(series[static_cast<std::size_t>(k)]->binned);
    return monitor::LeavePairOutMahalanobis(vectors);
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (long k = 0; k < n; ++k) {
    for (long i = 0; i < n; ++i) {
      if (i != k)
        d(i, k) = model(*series[static_cast<std::size_t>(i)], *series[static_cast<std::size_t>(k)]);
    }
  }
  return d;
}

namespace {

/// The alarms study's design for `arl`: its method, its guarantee, its seed.
DesignedCusum DesignCusum(const AlarmsConfig& c, const Eigen::VectorXd& nominal,
                          const Eigen::MatrixXd& distances, double arl,
                          const std::atomic<bool>* stop) {
  CusumDesign design;
  design.method = c.arl_method;
  design.guarantee = &c.guarantee;
  design.kappa = c.kappa;
  design.arl_states = c.arl_states;
  design.simulation.seed = c.common.seed;
  design.simulation.control.stop = stop;
  return DesignCommissionedCusum(design, nominal, distances, arl);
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

std::optional<monitor::CommissioningDiagnostics> DiagnoseNominal(const Eigen::VectorXd& nominal) {
  if (nominal.size() < monitor::kMinDiagnosedValues) return std::nullopt;
  return monitor::DiagnoseCommissioning(nominal);
}

bool PromiseWithheld(const MonitorSpec& spec,
                     const std::optional<monitor::CommissioningDiagnostics>& d,
                     const Eigen::VectorXd& nominal, double drift, double target) {
  const bool level = spec.statistic == Statistic::kReference;
  if (!d) return level;
  return d->Trends() || (level && !d->RulesOutTrendOver(target, drift - nominal.mean()));
}

DesignedCusum DesignCommissionedCusum(const CusumDesign& design, const Eigen::VectorXd& nominal,
                                      const Eigen::MatrixXd& distances, double target,
                                      long* neighbours) {
  const double nominal_drift =
      monitor::DriftFromNominal(nominal, nominal.size(), design.kappa).Value();
  if (design.method != monitor::ArlMethod::kResampled) {
    return {nominal_drift, monitor::DesignThreshold(nominal, nominal_drift, target, design.method,
                                                    static_cast<int>(design.arl_states))};
  }
  if (distances.size() == 0) {
    const monitor::IndependentDrawModel model(nominal, nominal_drift);
    return {nominal_drift, monitor::DesignBySimulation(model, target, design.simulation).threshold};
  }
  // The drift of the increments the design resamples (the monitored ones for the speed bins).
  const double drift = monitor::ConsecutiveDrift(distances, design.kappa);
  if (design.guarantee != nullptr && design.guarantee->coverage > 0.0) {
    if (neighbours != nullptr) *neighbours = 0;  // the guarantee draws from all executions
    const monitor::GuaranteeOptions options =
        design.guarantee->Options(design.kappa, design.simulation);
    return {drift,
            monitor::DesignGuaranteedThreshold({{distances}}, {}, target, options).threshold};
  }
  const long walk =
      design.neighbours < 0 ? monitor::ChooseNeighbours(distances) : design.neighbours;
  if (neighbours != nullptr) *neighbours = walk;
  const monitor::ConsecutiveDistanceModel model({{distances, drift, walk}}, {});
  return {drift, monitor::DesignBySimulation(model, target, design.simulation).threshold};
}

JointTrace TraceJoint(const AlarmsConfig& c, MonitorSpec spec,
                      const std::vector<ExecutionFeatures>& features, std::size_t joint,
                      const std::vector<FaultRun>& runs, const std::atomic<bool>* stop) {
  const long start = c.commissioning_start, n = c.commissioning, length = c.executions;
  const long first = FirstMonitored(c);
  std::vector<const JointFeatures*> series;
  for (long j = 0; j < length; ++j) series.push_back(&features[static_cast<std::size_t>(j)][joint]);
  const std::vector<const JointFeatures*> commissioning(series.begin() + start,
                                                        series.begin() + first);
  const StatisticModel model(spec, commissioning);
  const Eigen::VectorXd nominal =
      StatisticsOf(model, commissioning, std::max(1L, model.NominalStart(n)), n);
  const Eigen::VectorXd monitored = StatisticsOf(model, series, first, length);
  CheckFinite(monitored, first, spec);
  JointTrace trace;
  trace.statistic = Eigen::VectorXd::Constant(length, std::nan(""));
  trace.statistic.segment(first - nominal.size(), nominal.size()) = nominal;
  trace.statistic.tail(length - first) = monitored;
  const Eigen::MatrixXd distances =
      c.arl_method == monitor::ArlMethod::kResampled && spec.statistic == Statistic::kConsecutive
          ? CommissioningDistances(spec, model, commissioning, n)
          : Eigen::MatrixXd();
  const std::optional<monitor::CommissioningDiagnostics> diagnostics = DiagnoseNominal(nominal);
  for (const double arl : c.arl) {
    DesignedCusum designed = DesignCusum(c, nominal, distances, arl, stop);
    designed.promise_withheld = PromiseWithheld(spec, diagnostics, nominal, designed.drift, arl);
    trace.designs.push_back(designed);
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const long onset = runs[r].onset;
    std::vector<const JointFeatures*> faulty(series.begin(), series.begin() + onset);
    const std::size_t base =
        static_cast<std::size_t>(length) + r * static_cast<std::size_t>(c.horizon);
    for (long k = 0; k < c.horizon; ++k) {
      faulty.push_back(&features[base + static_cast<std::size_t>(k)][joint]);
    }
    Eigen::VectorXd values(onset + c.horizon - first);
    values << monitored.head(onset - first), StatisticsOf(model, faulty, onset, onset + c.horizon);
    CheckFinite(values, first, spec);
    trace.runs.push_back(std::move(values));
  }
  return trace;
}

}  // namespace repmon::experiments::studies::alarms
