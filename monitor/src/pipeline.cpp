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

// The nominal executions' samples in one vector.
Eigen::VectorXd PooledSamples(std::span<const Eigen::VectorXd> nominal) {
  Eigen::Index total = 0;
  for (const auto& x : nominal) total += x.size();
  Eigen::VectorXd pooled(total);
  Eigen::Index at = 0;
  for (const auto& x : nominal) {
    pooled.segment(at, x.size()) = x;
    at += x.size();
  }
  return pooled;
}

}  // namespace

ReferenceKind ParseReferenceKind(const std::string& text) {
  if (text == "first") return ReferenceKind::kFirst;
  if (text == "pooled") return ReferenceKind::kPooled;
  throw InputError("expected first or pooled, found '" + text + "'");
}

std::string ToString(ReferenceKind kind) {
  return kind == ReferenceKind::kPooled ? "pooled" : "first";
}

PipelineResult MonitorExecutions(const std::vector<Eigen::VectorXd>& all_executions,
                                 const PipelineOptions& options,
                                 const std::vector<std::string>& all_labels) {
  if (options.nominal < 2) throw InputError("nominal: expected at least 2 executions");
  if (options.skip < 0) throw InputError("skip: expected 0 or more executions");
  if (all_executions.size() < static_cast<std::size_t>(options.skip + options.nominal)) {
    throw InputError(std::to_string(all_executions.size()) + " executions, fewer than the " +
                     (options.skip > 0 ? std::to_string(options.skip) + " skipped and the " : "") +
                     std::to_string(options.nominal) + " nominal ones");
  }
  const auto skip = static_cast<std::size_t>(options.skip);
  const std::vector<Eigen::VectorXd> executions(all_executions.begin() + options.skip,
                                                all_executions.end());
  const std::vector<std::string> labels(
      all_labels.begin() + static_cast<long>(std::min(skip, all_labels.size())), all_labels.end());
  if (options.threshold && options.arl) throw InputError("give a threshold or an ARL, not both");
  CusumOptions cusum_options;
  cusum_options.threshold = options.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why);
  CheckExecutions(executions, labels);
  const std::vector<DensityEstimate> estimates =
      EstimateOnSharedGrid(executions, options.density, options.grid);
  PipelineResult r;
  if (options.reference == ReferenceKind::kPooled) {
    const DensityEstimate pooled = EstimateDensity(
        PooledSamples(std::span(executions).first(static_cast<std::size_t>(options.nominal))),
        estimates.front().grid, options.density);
    r.distance_to_reference.resize(static_cast<Eigen::Index>(estimates.size()));
    for (std::size_t j = 0; j < estimates.size(); ++j) {
      r.distance_to_reference(static_cast<Eigen::Index>(j)) =
          Distance(pooled, estimates[j], options.metric);
    }
  } else {
    r.distance_to_reference = DistanceToReference(estimates, 0, options.metric);
  }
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
