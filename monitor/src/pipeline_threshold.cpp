// The pipeline's threshold design: the resampled design on the nominal executions' distances
// (with the bootstrap guarantee when asked), or one of the i.i.d. chains on their increments,
// and the commissioning diagnostics beside it. The offline and the online pipeline share it.

#include <cmath>

#include "pipeline_steps.hpp"
#include "repmon/error.hpp"

namespace repmon::monitor {

void PipelineOptions::CheckThresholdOptions() const {
  std::string why;
  if (!simulation.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("design_paths"));
  if (design_neighbours && (*design_neighbours < 0 || *design_neighbours == 1)) {
    throw InputError("expected 0 (all) or at least " + std::to_string(kMinNeighbours) +
                         " neighbours (a one-way walk needs a choice at each step)",
                     ErrorPlace::Parameter("design_neighbours"));
  }
  if (arl_tolerance != 0.0 && !arl_guarantee) {
    throw InputError("a tolerance goes with a guarantee", ErrorPlace::Parameter("arl_tolerance"));
  }
  if (!arl_guarantee) return;
  if (!arl) throw InputError("a guarantee needs an arl", ErrorPlace::Parameter("arl_guarantee"));
  if (arl_method != ArlMethod::kResampled) {
    throw InputError("the guarantee is of the resampled design, not " + ToString(arl_method),
                     ErrorPlace::Parameter("arl_guarantee"));
  }
  GuaranteeOptions guarantee;
  guarantee.coverage = *arl_guarantee;
  guarantee.tolerance = arl_tolerance;
  guarantee.replicates = bootstrap_replicates;
  if (!guarantee.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("arl_guarantee"));
  if (design_neighbours.value_or(0) != 0) {
    throw InputError(
        "the guarantee's bootstrap takes the executions as exchangeable: no "
        "neighbourhood goes with it",
        ErrorPlace::Parameter("design_neighbours"));
  }
}

namespace steps {

std::vector<std::size_t> CommissioningTaskOrder(const std::vector<std::size_t>& task_of,
                                                std::size_t tasks, long nominal) {
  if (tasks < 2) return {};
  std::vector<long> seen(tasks, 0);
  std::vector<std::size_t> order;
  for (const std::size_t t : task_of) {
    const long k = seen[t]++;
    if (k >= 1 && k < nominal) order.push_back(t);  // execution k ends nominal increment k - 1
  }
  return order;
}

namespace {

GuaranteeOptions GuaranteeOf(const PipelineOptions& options) {
  GuaranteeOptions g;
  g.coverage = *options.arl_guarantee;
  g.tolerance = options.arl_tolerance;
  g.replicates = options.bootstrap_replicates;
  g.kappa = options.kappa;
  g.simulation = options.simulation;
  return g;
}

double ResampledThreshold(const std::vector<TaskCommissioning>& tasks,
                          const std::vector<std::size_t>& task_order,
                          const PipelineOptions& options, ThresholdReport& report) {
  if (options.arl_guarantee) {
    std::vector<CommissioningPool> pools;
    for (const TaskCommissioning& task : tasks) pools.push_back({task.distances});
    report.neighbours.assign(tasks.size(), 0);
    report.guarantee = GuaranteeOf(options);
    report.guaranteed =
        DesignGuaranteedThreshold(pools, task_order, *options.arl, report.guarantee);
    report.simulated = report.guaranteed->unadjusted;
    return report.guaranteed->threshold;
  }
  std::vector<ExecutionPool> pools;
  for (const TaskCommissioning& task : tasks) {
    const long neighbours = options.design_neighbours.value_or(ChooseNeighbours(task.distances));
    pools.push_back({task.distances, task.drift, neighbours});
    report.neighbours.push_back(neighbours);
  }
  report.simulated = DesignBySimulation(ConsecutiveDistanceModel(std::move(pools), task_order),
                                        *options.arl, options.simulation);
  return report.simulated->threshold;
}

}  // namespace

std::pair<double, ThresholdReport> DesignPipelineThreshold(
    const std::vector<TaskCommissioning>& tasks, const std::vector<std::size_t>& task_order,
    const PipelineOptions& options) {
  options.CheckThresholdOptions();
  ThresholdReport report;
  report.method = options.arl_method;
  report.target = *options.arl;
  for (const TaskCommissioning& task : tasks) {
    report.diagnostics.push_back(task.increments.size() >= kMinDiagnosedValues
                                     ? std::optional(DiagnoseCommissioning(task.increments))
                                     : std::nullopt);
  }
  if (options.arl_method == ArlMethod::kResampled) {
    for (const TaskCommissioning& task : tasks) {
      const Eigen::Index n = task.distances.rows();
      report.exchangeability.push_back(
          n - 1 >= kMinDiagnosedValues
              ? std::optional(DiagnoseCommissioning(task.distances.row(0).tail(n - 1).transpose()))
              : std::nullopt);
    }
    const double h = ResampledThreshold(tasks, task_order, options, report);
    return {h, report};
  }
  // Each task's nominal increments against its drift, the tasks equally likely (the share of
  // each in the rest of the log is unknown to an online monitor, which must design the same).
  std::vector<IncrementSource> sources;
  for (const TaskCommissioning& task : tasks) {
    sources.push_back({task.increments, task.drift, 1.0 / static_cast<double>(tasks.size())});
  }
  return {DesignThreshold(sources, *options.arl, options.arl_method), report};
}

}  // namespace steps
}  // namespace repmon::monitor
