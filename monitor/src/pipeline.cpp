#include "repmon/monitor/pipeline.hpp"

#include "repmon/error.hpp"
#include "repmon/monitor/indicators.hpp"

namespace repmon::monitor {

namespace {

// Why an execution has no density estimate of its own (it needs samples with spread for its
// bandwidth); empty when it has one.
std::string DegenerateReason(const Eigen::VectorXd& x) {
  if (x.size() < 2) {
    return "has " + std::to_string(x.size()) + " sample(s); a density estimate needs at least 2";
  }
  if (x.allFinite() && x.maxCoeff() == x.minCoeff()) {
    return "all " + std::to_string(x.size()) + " samples are equal (" + std::to_string(x(0)) +
           "), so they have no spread to estimate from";
  }
  return "";
}

// The executions after `skip` that can be monitored (the others refused or left out, as the
// policy says), with their positions in `r.monitored` and the left-out ones in `r.left_out`.
std::vector<Eigen::VectorXd> MonitoredExecutions(const std::vector<Eigen::VectorXd>& executions,
                                                 const std::vector<std::string>& labels,
                                                 DegeneratePolicy policy, PipelineResult& r) {
  std::vector<Eigen::VectorXd> kept;
  for (std::size_t j = 0; j < executions.size(); ++j) {
    const std::string why = DegenerateReason(executions[j]);
    if (why.empty()) {
      kept.push_back(executions[j]);
      r.monitored.push_back(j);
    } else if (policy == DegeneratePolicy::kSkip) {
      r.left_out.emplace_back(j, why);
    } else {
      const std::string name = j < labels.size() ? labels[j] : std::to_string(j);
      throw InputError("execution '" + name + "'" + (why.rfind("has ", 0) == 0 ? " " : ": ") + why);
    }
  }
  return kept;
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

DegeneratePolicy ParseDegeneratePolicy(const std::string& text) {
  if (text == "error") return DegeneratePolicy::kError;
  if (text == "skip") return DegeneratePolicy::kSkip;
  throw InputError("expected error or skip, found '" + text + "'");
}

std::string ToString(DegeneratePolicy policy) {
  return policy == DegeneratePolicy::kSkip ? "skip" : "error";
}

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
  if (options.nominal < kMinNominalExecutions) {
    throw InputError("nominal: expected at least " + std::to_string(kMinNominalExecutions) +
                     " executions (their increments set the drift)");
  }
  if (options.skip < 0) throw InputError("skip: expected 0 or more executions");
  if (all_executions.size() < static_cast<std::size_t>(options.skip + options.nominal)) {
    throw InputError(std::to_string(all_executions.size()) + " executions, fewer than the " +
                     (options.skip > 0 ? std::to_string(options.skip) + " skipped and the " : "") +
                     std::to_string(options.nominal) + " nominal ones");
  }
  if (options.threshold && options.arl) throw InputError("give a threshold or an ARL, not both");
  CusumOptions cusum_options;
  cusum_options.threshold = options.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why);
  const auto skip = static_cast<std::size_t>(options.skip);
  const std::vector<Eigen::VectorXd> after_skip(all_executions.begin() + options.skip,
                                                all_executions.end());
  const std::vector<std::string> labels(
      all_labels.begin() + static_cast<long>(std::min(skip, all_labels.size())), all_labels.end());
  PipelineResult r;
  const std::vector<Eigen::VectorXd> executions =
      MonitoredExecutions(after_skip, labels, options.on_degenerate, r);
  if (executions.size() < static_cast<std::size_t>(options.nominal)) {
    throw InputError(std::to_string(executions.size()) + " executions can be monitored (" +
                     std::to_string(r.left_out.size()) + " left out), fewer than the " +
                     std::to_string(options.nominal) + " nominal ones");
  }
  const std::vector<DensityEstimate> estimates =
      EstimateOnSharedGrid(executions, options.density, options.grid);
  r.grid = estimates.front().grid;
  r.narrowest_bandwidth_in_steps = NarrowestBandwidthInSteps(estimates);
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
