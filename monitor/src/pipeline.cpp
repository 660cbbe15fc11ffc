#include "repmon/monitor/pipeline.hpp"

#include "repmon/error.hpp"
#include "repmon/monitor/indicators.hpp"

namespace repmon::monitor {

namespace {

// Each execution needs samples with spread for its own bandwidth; name the first that has none.
void CheckExecutions(const std::vector<Eigen::VectorXd>& executions,
                     const std::vector<std::string>& labels) {
  for (std::size_t j = 0; j < executions.size(); ++j) {
    const Eigen::VectorXd& x = executions[j];
    const std::string name =
        "execution '" + (j < labels.size() ? labels[j] : std::to_string(j)) + "'";
    if (x.size() < 2) {
      throw InputError(name + " has " + std::to_string(x.size()) +
                       " sample(s); a density estimate needs at least 2");
    }
    if (x.allFinite() && x.maxCoeff() == x.minCoeff()) {
      throw InputError(name + ": all " + std::to_string(x.size()) + " samples are equal (" +
                       std::to_string(x(0)) + "), so they have no spread to estimate from");
    }
  }
}

}  // namespace

PipelineResult MonitorExecutions(const std::vector<Eigen::VectorXd>& executions,
                                 const PipelineOptions& options,
                                 const std::vector<std::string>& labels) {
  if (options.nominal < 2) throw InputError("nominal: expected at least 2 executions");
  if (executions.size() < static_cast<std::size_t>(options.nominal)) {
    throw InputError(std::to_string(executions.size()) + " executions, fewer than the " +
                     std::to_string(options.nominal) + " nominal ones");
  }
  if (options.threshold && options.arl) throw InputError("give a threshold or an ARL, not both");
  CusumOptions cusum_options;
  cusum_options.threshold = options.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why);
  CheckExecutions(executions, labels);
  const std::vector<DensityEstimate> estimates =
      EstimateOnSharedGrid(executions, options.density, options.grid);
  PipelineResult r;
  r.distance_to_reference = DistanceToReference(estimates, 0, options.metric);
  r.increments = ConsecutiveIncrements(estimates, options.metric);
  // n nominal executions give n - 1 nominal increments.
  r.drift = DriftFromNominal(r.increments, options.nominal - 1, options.kappa);
  if (options.arl) {
    cusum_options.threshold = DesignThreshold(r.increments.head(options.nominal - 1),
                                              r.drift.Value(), *options.arl, options.arl_method);
  }
  r.threshold = cusum_options.threshold;
  r.cusum = RunCusum(r.increments, r.drift.Value(), cusum_options);
  return r;
}

}  // namespace repmon::monitor
