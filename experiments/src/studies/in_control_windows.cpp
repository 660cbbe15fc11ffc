#include "in_control_windows.hpp"

#include "repmon/error.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::experiments::studies::in_control {

std::string NameOf(Design design) {
  switch (design) {
    case Design::kGamma:
      return "gamma";
    case Design::kResampled:
      return "resampled";
    case Design::kExchangeable:
      return "exchangeable";
    case Design::kGuaranteed:
      return "guaranteed";
  }
  return "";
}

namespace {

/// Executions of one joint of a sequence, from kept index `first` on, `count` of them.
std::vector<const alarms::JointFeatures*> SeriesOf(const Features& features, long sequence,
                                                   std::size_t joint, long first, long count) {
  const auto& executions = features[static_cast<std::size_t>(sequence)];
  std::vector<const alarms::JointFeatures*> series;
  for (long j = first; j < first + count; ++j) {
    series.push_back(&executions[static_cast<std::size_t>(j)][joint]);
  }
  return series;
}

/// What one window's designs estimate from: the commissioning statistic and, for a consecutive
/// statistic, the distances between the window's executions.
struct Commissioning {
  Eigen::VectorXd nominal;
  Eigen::MatrixXd distances;  ///< empty for the reference statistic
};

Commissioning CommissioningOf(const MonitorSpec& spec, const alarms::StatisticModel& model,
                              const std::vector<const alarms::JointFeatures*>& series,
                              bool consecutive) {
  const auto n = static_cast<long>(series.size());
  Commissioning out;
  out.nominal = alarms::StatisticsOf(model, series, std::max(1L, model.NominalStart(n)), n);
  if (consecutive) out.distances = alarms::CommissioningDistances(spec, model, series, n);
  return out;
}

/// The chart of `design` for ARL `target` (InputError when the design refuses).
Chart DesignChart(const InControlConfig& c, Design design, double target, const Commissioning& data,
                  std::uint64_t seed, const std::atomic<bool>* stop) {
  alarms::CusumDesign how;
  how.method =
      design == Design::kGamma ? monitor::ArlMethod::kGamma : monitor::ArlMethod::kResampled;
  how.neighbours = design == Design::kExchangeable ? 0 : -1;
  how.guarantee = design == Design::kGuaranteed ? &c.guarantee : nullptr;
  how.kappa = c.kappa;
  how.arl_states = c.arl_states;
  how.simulation.paths = c.design_paths;
  how.simulation.seed = seed;
  how.simulation.control.stop = stop;
  Chart chart;
  chart.design = design;
  const alarms::DesignedCusum designed =
      alarms::DesignCommissionedCusum(how, data.nominal, data.distances, target, &chart.neighbours);
  chart.drift = designed.drift;
  chart.threshold = designed.threshold;
  return chart;
}

/// The designs a window gets: the guarantee only on the short windows of consecutive monitors.
std::vector<Design> DesignsFor(const InControlConfig& c, const MonitorSpec& spec,
                               const Window& window) {
  if (spec.statistic != alarms::Statistic::kConsecutive)
    return {Design::kGamma, Design::kResampled};
  std::vector<Design> designs = {Design::kGamma, Design::kResampled, Design::kExchangeable};
  if (c.guarantee.coverage > 0.0 && window.length == c.commissioning) {
    designs.push_back(Design::kGuaranteed);
  }
  return designs;
}

/// The monitor's statistic on every sequence but the window's, under the window's model.
std::vector<Eigen::VectorXd> HeldOutValues(const alarms::StatisticModel& model,
                                           const Features& features, const Window& window,
                                           std::size_t joint, const HeldOutStreams& cached) {
  std::vector<Eigen::VectorXd> out;
  for (std::size_t s = 0; s < features.size(); ++s) {
    if (static_cast<long>(s) == window.sequence) continue;
    if (!cached.empty()) {
      out.push_back(cached[s][joint]);
      continue;
    }
    const auto kept = static_cast<long>(features[s].size());
    out.push_back(alarms::StatisticsOf(
        model, SeriesOf(features, static_cast<long>(s), joint, 0, kept), 1, kept));
  }
  return out;
}

void RunHeldOut(Chart& chart, const std::vector<Eigen::VectorXd>& held_out) {
  monitor::CusumOptions options;
  options.threshold = chart.threshold;
  options.reset_after_alarm = true;
  for (const Eigen::VectorXd& values : held_out) {
    chart.steps += static_cast<long>(values.size());
    chart.alarms += static_cast<long>(monitor::RunCusum(values, chart.drift, options).alarm_count);
  }
}

}  // namespace

WindowOutcome StudyWindow(const InControlConfig& c, const MonitorSpec& spec, std::size_t joint,
                          const Window& window, const Features& features,
                          const HeldOutStreams& held_out, std::uint64_t seed,
                          const std::atomic<bool>* stop) {
  const bool consecutive = spec.statistic == alarms::Statistic::kConsecutive;
  const auto series = SeriesOf(features, window.sequence, joint, window.first, window.length);
  const alarms::StatisticModel model(spec, series);
  const Commissioning data = CommissioningOf(spec, model, series, consecutive);
  WindowOutcome out;
  out.joint = joint;
  out.window = window;
  out.diagnostics = monitor::DiagnoseCommissioning(data.nominal);
  if (consecutive) {
    out.exchangeability =
        monitor::DiagnoseCommissioning(data.distances.row(0).tail(window.length - 1).transpose());
  }
  const std::vector<Eigen::VectorXd> values =
      HeldOutValues(model, features, window, joint, held_out);
  for (const Design design : DesignsFor(c, spec, window)) {
    for (std::size_t a = 0; a < c.arl.size(); ++a) {
      Chart chart;
      try {
        chart = DesignChart(c, design, c.arl[a], data, seed, stop);
      } catch (const InputError& e) {
        chart.design = design;
        chart.refusal = e.message();  // the drift alone keeps the chart below the target, say
      }
      chart.target = a;
      if (chart.Designed()) {
        RunHeldOut(chart, values);
        chart.promise_withheld =
            alarms::PromiseWithheld(spec, out.diagnostics, data.nominal, chart.drift, c.arl[a]);
      }
      out.charts.push_back(std::move(chart));
    }
  }
  return out;
}

}  // namespace repmon::experiments::studies::in_control
