#include "repmon/monitor/threshold_design.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

// Uniform in 0 .. n-1 from the high 32 bits of one draw (Lemire's multiply-shift; its bias,
// below n / 2^32, is far under any Monte Carlo error here).
std::int32_t UniformIndex(RandomStream& random, std::uint32_t n) {
  return static_cast<std::int32_t>(random.UniformBelow(n));
}

void CheckDistances(const Eigen::MatrixXd& d, const std::string& what) {
  if (d.rows() < 2 || d.rows() != d.cols()) {
    throw InputError(what + ": needs a square matrix of at least 2 executions, got " +
                     std::to_string(d.rows()) + " x " + std::to_string(d.cols()));
  }
  if (d.rows() > (std::int64_t{1} << 30)) throw InputError(what + ": too many executions");
  if (!d.allFinite() || (d.array() < 0.0).any()) {
    throw InputError(what + ": distances must be finite and >= 0");
  }
}

/// The mean of the steps a pool may take that rise above its drift (0 when none does).
double MeanRisingStep(const ExecutionPool& pool) {
  double sum = 0.0;
  long count = 0;
  for (Eigen::Index i = 0; i < pool.distances.rows(); ++i) {
    for (Eigen::Index k = pool.First(i); k <= pool.Last(i); ++k) {
      if (k != i && pool.distances(i, k) > pool.drift) {
        sum += pool.distances(i, k) - pool.drift;
        ++count;
      }
    }
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

[[noreturn]] void ThrowNeverRises() {
  throw InputError(
      "threshold design: no in-control statistic exceeds the drift, so the CUSUM never rises "
      "and no threshold has a finite run length; use a smaller kappa or more commissioning "
      "executions");
}

}  // namespace

bool ExecutionPool::Rises() const {
  for (Eigen::Index i = 0; i < distances.rows(); ++i) {
    for (Eigen::Index k = First(i); k <= Last(i); ++k) {
      if (k != i && distances(i, k) > drift) return true;
    }
  }
  return false;
}

long ChooseNeighbours(const Eigen::Ref<const Eigen::MatrixXd>& distances) {
  const Eigen::Index n = distances.rows();
  if (distances.cols() != n) throw InputError("threshold design: needs a square matrix");
  if (n - 1 < kMinDiagnosedValues) return 0;
  const Eigen::VectorXd increments = distances.diagonal(1);
  const double sd = std::sqrt((increments.array() - increments.mean()).square().sum() /
                              static_cast<double>(n - 2));
  // Weighted least squares of the pairs' distances on their lag over lags 1 .. W, grown one lag
  // at a time: s0, s1, s2 sum 1, l, l^2 over the pairs, t0, t1 their distance and l times it.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, t0 = 0.0, t1 = 0.0;
  long widest = kMinNeighbours;
  for (Eigen::Index lag = 1; lag < n; ++lag) {
    const auto l = static_cast<double>(lag);
    const auto pairs = 2.0 * static_cast<double>(n - lag);
    const double sum = distances.diagonal(lag).sum() + distances.diagonal(-lag).sum();
    s0 += pairs;
    s1 += pairs * l;
    s2 += pairs * l * l;
    t0 += sum;
    t1 += sum * l;
    const double spread = s0 * s2 - s1 * s1;
    if (lag == 1 || !(spread > 0.0)) continue;
    // The mean pair over the neighbourhood minus the line's value at lag 1.
    const double bias = (s0 * t1 - s1 * t0) / spread * (s1 / s0 - 1.0);
    if (bias <= kNeighbourBiasBudget * sd) widest = std::max(widest, static_cast<long>(lag));
  }
  return widest >= n - 1 ? 0 : widest;
}

ConsecutiveDistanceModel::ConsecutiveDistanceModel(std::vector<ExecutionPool> pools,
                                                   std::vector<std::size_t> task_order,
                                                   bool require_rise)
    : pools_(std::move(pools)), task_order_(std::move(task_order)) {
  if (pools_.empty()) throw InputError("threshold design: needs at least one task's executions");
  if (pools_.size() > 1 && task_order_.empty()) {
    throw InputError("threshold design: several tasks need the order in which they interleave");
  }
  for (const std::size_t t : task_order_) {
    if (t >= pools_.size()) throw InputError("threshold design: a task order names no task");
  }
  for (const ExecutionPool& pool : pools_) {
    CheckDistances(pool.distances, "threshold design");
    if (!std::isfinite(pool.drift)) throw InputError("threshold design: the drift must be finite");
    if (pool.neighbours < 0 || pool.neighbours == 1) {
      throw InputError("threshold design: neighbours must be 0 (all) or at least " +
                       std::to_string(kMinNeighbours));
    }
    scale_ = std::max(scale_, MeanRisingStep(pool));
  }
  if (require_rise && !(scale_ > 0.0)) ThrowNeverRises();
}

void ConsecutiveDistanceModel::Start(RandomStream& random, std::span<std::int32_t> state) const {
  for (std::size_t t = 0; t < pools_.size(); ++t) {
    state[2 * t] = UniformIndex(random, static_cast<std::uint32_t>(pools_[t].distances.rows()));
    state[2 * t + 1] = pools_[t].neighbours > 0 ? (UniformIndex(random, 2) == 0 ? -1 : 1) : 0;
  }
}

double ConsecutiveDistanceModel::Step(std::int64_t j, RandomStream& random,
                                      std::span<std::int32_t> state) const {
  const std::size_t t =
      task_order_.empty() ? 0 : task_order_[static_cast<std::size_t>(j) % task_order_.size()];
  const ExecutionPool& pool = pools_[t];
  const std::int32_t last = state[2 * t];
  std::int32_t next = 0;
  if (pool.neighbours > 0) {
    std::int32_t& direction = state[2 * t + 1];
    direction = pool.Heading(last, direction);
    const auto ahead = static_cast<std::uint32_t>(pool.Ahead(last, direction));
    next = last + direction * (1 + UniformIndex(random, ahead));
  } else {
    // Uniform among the others: draw from their count and skip the last one.
    next = UniformIndex(random, static_cast<std::uint32_t>(pool.distances.rows() - 1));
    if (next >= last) ++next;
  }
  state[2 * t] = next;
  return pool.distances(last, next) - pool.drift;
}

PooledStreamsModel::PooledStreamsModel(std::vector<ConsecutiveDistanceModel> streams,
                                       double switch_probability)
    : streams_(std::move(streams)), switch_probability_(switch_probability) {
  if (streams_.empty()) throw InputError("threshold design: needs at least one stream");
  if (!(switch_probability_ > 0.0 && switch_probability_ <= 1.0)) {
    throw InputError("threshold design: the switch probability must be in (0, 1]");
  }
  for (const ConsecutiveDistanceModel& stream : streams_) {
    state_size_ = std::max(state_size_, stream.StateSize());
    scale_ = std::max(scale_, stream.Scale());
  }
  if (!(scale_ > 0.0)) ThrowNeverRises();
}

void PooledStreamsModel::EnterStream(RandomStream& random, std::span<std::int32_t> state) const {
  const std::int32_t s =
      streams_.size() == 1 ? 0 : UniformIndex(random, static_cast<std::uint32_t>(streams_.size()));
  state[0] = s;
  const ConsecutiveDistanceModel& stream = streams_[static_cast<std::size_t>(s)];
  stream.Start(random, state.subspan(1, stream.StateSize()));
}

void PooledStreamsModel::Start(RandomStream& random, std::span<std::int32_t> state) const {
  EnterStream(random, state);
}

double PooledStreamsModel::Step(std::int64_t j, RandomStream& random,
                                std::span<std::int32_t> state) const {
  // One stream alone never moves on, and draws nothing for it: its design is that stream's.
  if (streams_.size() > 1 && j > 0 && random.Uniform() < switch_probability_) {
    EnterStream(random, state);
  }
  const ConsecutiveDistanceModel& stream = streams_[static_cast<std::size_t>(state[0])];
  return stream.Step(j, random, state.subspan(1, stream.StateSize()));
}

IndependentDrawModel::IndependentDrawModel(Eigen::VectorXd values, double drift) {
  if (values.size() < 1 || !values.allFinite() || !std::isfinite(drift)) {
    throw InputError("threshold design: needs at least one finite statistic and a finite drift");
  }
  steps_.resize(static_cast<std::size_t>(values.size()));
  double rising = 0.0;
  long count = 0;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    steps_[static_cast<std::size_t>(i)] = values(i) - drift;
    if (values(i) > drift) {
      rising += values(i) - drift;
      ++count;
    }
  }
  if (count == 0) ThrowNeverRises();
  scale_ = rising / static_cast<double>(count);
}

double IndependentDrawModel::Step(std::int64_t, RandomStream& random,
                                  std::span<std::int32_t>) const {
  return steps_[static_cast<std::size_t>(
      UniformIndex(random, static_cast<std::uint32_t>(steps_.size())))];
}

void DesignControl::Poll(long long done, long long total, const char* what) const {
  if (stop != nullptr && stop->load()) throw Interrupted("threshold design: interrupted");
  if (progress) progress(std::min(done, total), total, what);
}

bool SimulationDesignOptions::IsValid(std::string* why) const {
  if (paths < 2 || paths > kMaxDesignPaths) {
    if (why != nullptr) {
      *why = "the design's paths must be 2 .. " + std::to_string(kMaxDesignPaths) + ", got " +
             std::to_string(paths);
    }
    return false;
  }
  return true;
}

// --- the run-length sample ----------------------------------------------------------------------

RunLengthSample::RunLengthSample(const StepModel& model, const SimulationDesignOptions& options)
    : model_(&model), control_(options.control) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("threshold design: " + why);
  paths_.reserve(static_cast<std::size_t>(options.paths));
  for (long p = 0; p < options.paths; ++p) {
    Path path{RandomStream(DeriveSeed(options.seed, static_cast<std::uint64_t>(p))),
              std::vector<std::int32_t>(model.StateSize()),
              0.0,
              0,
              {}};
    model.Start(path.random, path.state);
    paths_.push_back(std::move(path));
  }
}

void RunLengthSample::ExtendTo(double level) {
  if (level < simulated_to_) return;
  double known_to = std::numeric_limits<double>::infinity();
  for (Path& path : paths_) {
    double top = path.records.empty() ? 0.0 : path.records.back().level;
    long long steps = 0;
    while (!(top > level)) {
      if (censor_after_ > 0 && path.step >= censor_after_) {
        // Censored: its run length at any threshold above its top is at least this.
        top = std::numeric_limits<double>::infinity();
        path.records.push_back({top, path.step + 1});
        break;
      }
      path.cusum = std::max(0.0, path.cusum + model_->Step(path.step, path.random, path.state));
      ++path.step;
      ++steps;
      if (path.cusum > top) {
        top = path.cusum;
        path.records.push_back({top, path.step});
      }
      // Polled on the design's total, not the path's: many short paths poll as often as one long.
      if (steps_ + steps < next_poll_) continue;
      next_poll_ += kPollEvery;
      control_.Poll(steps_ + steps, static_cast<long long>(kMaxDesignSteps), kDesignStepsCounted);
      if (static_cast<double>(steps_ + steps) > kMaxDesignSteps) {
        throw InputError("threshold design: more than " +
                         std::to_string(static_cast<long long>(kMaxDesignSteps)) +
                         " in-control increments would be simulated (limit kMaxDesignSteps, "
                         "docs/limits.md); ask for a shorter run length or fewer paths");
      }
    }
    steps_ += steps;
    known_to = std::min(known_to, top);
  }
  simulated_to_ = known_to;
}

std::int64_t RunLengthSample::RunLengthOf(const Path& path, double h) const {
  const auto it = std::upper_bound(path.records.begin(), path.records.end(), h,
                                   [](double x, const Record& r) { return x < r.level; });
  if (it == path.records.end()) throw InternalError("run-length sample: h beyond the paths");
  return it->step;
}

double RunLengthSample::AverageRunLength(double h) const {
  if (!(h >= 0.0 && h < simulated_to_)) {
    throw InternalError("run-length sample: threshold outside the simulated range");
  }
  double sum = 0.0;
  for (const Path& path : paths_) sum += static_cast<double>(RunLengthOf(path, h));
  return sum / static_cast<double>(paths_.size());
}

double RunLengthSample::StandardError(double h) const {
  const double mean = AverageRunLength(h);
  double squares = 0.0;
  for (const Path& path : paths_) {
    const double d = static_cast<double>(RunLengthOf(path, h)) - mean;
    squares += d * d;
  }
  const auto n = static_cast<double>(paths_.size());
  return std::sqrt(squares / (n - 1.0) / n);
}

namespace {

// Where the paths' ARL changes: at the level of a record that is not a path's last, its run
// length moves on to the next record's step.
struct RunLengthEvent {
  double level;
  std::int64_t added;
};

// Where to simulate to next when the ARL at `top` is `arl_top` < target: log ARL is close to
// linear in h, so extrapolate its slope between top / 2 and top to 1.3 x target, within
// [1.1, 4] x top.
double NextLevel(double top, double arl_top, double arl_half, double target) {
  const double slope = std::log(arl_top / arl_half) / (0.5 * top);
  double next = 2.0 * top;
  if (std::isfinite(slope) && slope > 0.0) next = top + std::log(1.3 * target / arl_top) / slope;
  return std::clamp(next, 1.1 * top, 4.0 * top);
}

}  // namespace

double RunLengthSample::ThresholdFor(double target) {
  if (!(target > 1.0) || !std::isfinite(target)) {
    throw InputError("threshold design: the target run length must be finite and exceed 1");
  }
  censor_after_ =
      std::max(censor_after_, static_cast<std::int64_t>(std::ceil(kCensorFactor * target)));
  if (simulated_to_ < 0.0) ExtendTo(model_->Scale());
  const double needed = target * static_cast<double>(paths_.size());
  for (;;) {
    std::vector<RunLengthEvent> events;
    double sum = 0.0;
    const double valid_to = simulated_to_;
    for (const Path& path : paths_) {
      sum += static_cast<double>(path.records.front().step);
      for (std::size_t k = 0; k + 1 < path.records.size(); ++k) {
        events.push_back({path.records[k].level, path.records[k + 1].step - path.records[k].step});
      }
    }
    if (!(sum < needed)) {
      std::ostringstream message;
      message << std::setprecision(3)
              << "threshold design: with this drift even a threshold near 0 runs "
              << sum / static_cast<double>(paths_.size())
              << " increments on average before a false alarm, more than the target; ask for a "
                 "longer run length or use a smaller kappa";
      throw InputError(message.str());
    }
    std::sort(events.begin(), events.end(),
              [](const RunLengthEvent& a, const RunLengthEvent& b) { return a.level < b.level; });
    for (std::size_t e = 0; e < events.size() && events[e].level < valid_to; ++e) {
      sum += static_cast<double>(events[e].added);
      const bool last_at_level = e + 1 == events.size() || events[e + 1].level > events[e].level;
      if (last_at_level && sum >= needed) {
        const double next =
            e + 1 < events.size() ? std::min(events[e + 1].level, valid_to) : valid_to;
        // Every path censored above this level: the sample's ARL is the same for any h above
        // it, and the middle of the step would be infinite.
        if (!std::isfinite(next)) return 2.0 * events[e].level;  // records are above 0
        return 0.5 * (events[e].level + next);
      }
    }
    const double top = std::nextafter(simulated_to_, 0.0);
    ExtendTo(NextLevel(top, AverageRunLength(top), AverageRunLength(0.5 * top), target));
  }
}

SimulatedDesign DesignBySimulation(const StepModel& model, double target_run_length,
                                   const SimulationDesignOptions& options) {
  RunLengthSample sample(model, options);
  SimulatedDesign design;
  design.target = target_run_length;
  design.threshold = sample.ThresholdFor(target_run_length);
  design.average_run_length = sample.AverageRunLength(design.threshold);
  design.standard_error = sample.StandardError(design.threshold);
  const double margin = 2.0 * design.standard_error;
  // Below the target, h -> 0 may already run long enough: the interval then starts at 0.
  const bool low_exists =
      target_run_length - margin > 1.0 && sample.AverageRunLength(0.0) < target_run_length - margin;
  design.threshold_low = low_exists ? sample.ThresholdFor(target_run_length - margin) : 0.0;
  design.threshold_high = sample.ThresholdFor(target_run_length + margin);
  design.paths = sample.Paths();
  design.steps = sample.StepsSimulated();
  return design;
}

// --- the augmented chain ------------------------------------------------------------------------

double AugmentedChainAverageRunLength(const ExecutionPool& pool, double threshold, int bins) {
  CheckDistances(pool.distances, "augmented chain");
  const Eigen::Index n = pool.distances.rows();
  const bool walks = pool.neighbours > 0;
  const Eigen::Index directions = walks ? 2 : 1;
  if (!(threshold > 0.0) || bins < 2 ||
      static_cast<double>(bins) * static_cast<double>(n * directions) >
          static_cast<double>(kMaxAugmentedChainStates)) {
    throw InputError(
        "augmented chain: needs a threshold > 0 and 2 <= bins, bins x executions x directions "
        "<= " +
        std::to_string(kMaxAugmentedChainStates));
  }
  const double w = 2.0 * threshold / (2.0 * bins - 1.0);
  const Eigen::Index states = bins * n * directions;
  // State (b, e, i): the CUSUM in bin b (centre b w; bin 0 is [0, w/2]) after execution i,
  // heading later (e = 1) or earlier (e = 0); without a neighbourhood e is always 0.
  auto index = [&](Eigen::Index b, Eigen::Index e, Eigen::Index i) {
    return (b * directions + e) * n + i;
  };
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(states, states);
  // A step from (b, i) in any direction state `from_e` to execution k, heading `e`.
  auto add_step = [&](Eigen::Index b, Eigen::Index from_e, Eigen::Index i, Eigen::Index e,
                      Eigen::Index k, double p) {
    const double x = static_cast<double>(b) * w + pool.distances(i, k) - pool.drift;
    if (x > threshold) return;  // absorbed: the alarm
    const Eigen::Index to = x <= 0.5 * w ? 0 : static_cast<Eigen::Index>(std::floor(x / w + 0.5));
    system(index(b, from_e, i), index(std::min<Eigen::Index>(to, bins - 1), e, k)) -= p;
  };
  for (Eigen::Index b = 0; b < bins; ++b) {
    for (Eigen::Index e = 0; e < directions; ++e) {
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!walks) {
          for (Eigen::Index k = 0; k < n; ++k) {
            if (k != i) add_step(b, e, i, e, k, 1.0 / static_cast<double>(n - 1));
          }
          continue;
        }
        const int direction = pool.Heading(i, e == 1 ? 1 : -1);
        const Eigen::Index ahead = pool.Ahead(i, direction);
        const Eigen::Index heading = direction > 0 ? 1 : 0;
        for (Eigen::Index s = 1; s <= ahead; ++s) {
          add_step(b, e, i, heading, i + direction * s, 1.0 / static_cast<double>(ahead));
        }
      }
    }
  }
  const Eigen::VectorXd run_lengths = system.partialPivLu().solve(Eigen::VectorXd::Ones(states));
  return run_lengths.head(n * directions).mean();
}

double ExtrapolatedChainAverageRunLength(const ExecutionPool& pool, double threshold, int bins) {
  return 2.0 * AugmentedChainAverageRunLength(pool, threshold, 2 * bins) -
         AugmentedChainAverageRunLength(pool, threshold, bins);
}

}  // namespace repmon::monitor
