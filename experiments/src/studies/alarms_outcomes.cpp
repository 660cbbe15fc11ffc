#include "alarms_outcomes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "repmon/monitor/score.hpp"

namespace repmon::experiments::studies::alarms {

long WarmupEnd(const AlarmsConfig& c) {
  return static_cast<long>(
      std::ceil(3.0 * c.temperature.warmup_time_constant / c.temperature.cycle_time));
}

namespace {

/// `length` executions from execution `first` on, scored as `repmon score` scores a stream
/// (monitor/score.hpp): alarmed at `alarms`, faulty from `onset` on (never when it is past them).
monitor::StreamScore ScoreExecutions(const std::vector<long>& alarms, long first, long length,
                                     long onset) {
  std::vector<bool> alarm(static_cast<std::size_t>(length), false);
  std::vector<bool> faulty(static_cast<std::size_t>(length), false);
  for (const long j : alarms) alarm[static_cast<std::size_t>(j - first)] = true;
  for (long k = std::max(onset - first, 0L); k < length; ++k) {
    faulty[static_cast<std::size_t>(k)] = true;
  }
  return monitor::ScoreStream(alarm, faulty, 0);
}

/// The false alarms of joint `joint` over every sequence at ARL target `a` and this scale.
InControlTally TallyInControl(const AlarmsConfig& c, const MonitorTraces& m, std::size_t a,
                              std::size_t joint, double scale) {
  const long n = FirstMonitored(c), length = c.executions, warmup_end = WarmupEnd(c);
  InControlTally tally;
  for (std::size_t s = 0; s < m.sequences.size(); ++s) {
    const JointTrace& trace = m.sequences[s][joint];
    tally.steps += length - n;
    tally.warmup_steps += std::clamp(warmup_end - n, 0L, length - n);
    const std::vector<long> alarms =
        trace.designs[a].Alarms(trace.statistic.tail(length - n), n, scale);
    tally.alarms += ScoreExecutions(alarms, n, length - n, length).false_alarms;  // all healthy
    for (const long j : alarms) {
      tally.at.emplace_back(static_cast<long>(s), j);
      if (j < warmup_end) ++tally.warmup_alarms;
    }
  }
  return tally;
}

}  // namespace

Evaluation Evaluate(const AlarmsConfig& c, const MonitorTraces& m,
                    const std::vector<SequencePlan>& plans, std::size_t arl_index,
                    std::array<double, kJoints> scale) {
  Evaluation e;
  e.scale = scale;
  for (std::size_t q = 0; q < kJoints; ++q) {
    e.in_control[q] = TallyInControl(c, m, arl_index, q, scale[q]);
  }
  for (std::size_t s = 0; s < plans.size(); ++s) {
    for (std::size_t r = 0; r < plans[s].runs.size(); ++r) {
      RunOutcome outcome{plans[s].sequence, plans[s].runs[r], {}};
      for (std::size_t q = 0; q < kJoints; ++q) {
        // The run's executions from the commissioning's end, faulty from the onset: the delay
        // to the first alarm at or after it, as `repmon score` gives it.
        const Eigen::VectorXd& values = m.sequences[s][q].runs[r];
        const std::vector<long> alarms =
            m.sequences[s][q].designs[arl_index].Alarms(values, FirstMonitored(c), scale[q]);
        outcome.delay[q] =
            ScoreExecutions(alarms, FirstMonitored(c), values.size(), outcome.run.onset).delay;
      }
      e.runs.push_back(outcome);
    }
  }
  return e;
}

std::array<double, kJoints> CalibratedScales(const AlarmsConfig& c, const MonitorTraces& m,
                                             std::size_t arl_index) {
  std::array<double, kJoints> scales{};
  for (std::size_t q = 0; q < kJoints; ++q) {
    auto quiet = [&](double log2_scale) {
      const InControlTally t = TallyInControl(c, m, arl_index, q, std::exp2(log2_scale));
      return static_cast<double>(t.alarms) * c.arl[arl_index] <= static_cast<double>(t.steps);
    };
    // Bracket in log2(scale): `low` too many alarms, `high` few enough; then bisect. (The count
    // falls with the threshold, but not strictly: a restart moves later alarms.)
    double high = 0.0;
    while (!quiet(high) && high < 30.0) high += 1.0;
    double low = high - 1.0;
    while (quiet(low) && low > -30.0) low -= 1.0;
    if (quiet(low)) {
      scales[q] = std::exp2(low);  // even a threshold near 0 raises few enough alarms
      continue;
    }
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (low + high);
      (quiet(mid) ? high : low) = mid;
    }
    scales[q] = std::exp2(high);
  }
  return scales;
}

DelaySummary SummariseDelays(const std::vector<std::optional<long>>& delays) {
  std::vector<double> sorted;
  DelaySummary d;
  double sum = 0.0;
  for (const std::optional<long>& delay : delays) {
    sorted.push_back(delay ? static_cast<double>(*delay) : std::numeric_limits<double>::infinity());
    if (delay) {
      ++d.detected;
      sum += static_cast<double>(*delay);
    }
  }
  std::sort(sorted.begin(), sorted.end());
  d.runs = static_cast<long>(sorted.size());
  // The empirical distribution's inverse: the smallest delay with at least a share p at or below.
  auto quantile = [&](double p) {
    if (sorted.empty()) return std::nan("");
    const auto k = static_cast<std::size_t>(
        std::max(0.0, std::ceil(p * static_cast<double>(sorted.size())) - 1.0));
    return std::isfinite(sorted[k]) ? sorted[k] : std::nan("");
  };
  d.q25 = quantile(0.25);
  d.median = quantile(0.5);
  d.q75 = quantile(0.75);
  d.mean_detected = d.detected > 0 ? sum / static_cast<double>(d.detected) : std::nan("");
  return d;
}

std::vector<std::optional<long>> WornJointDelays(const Evaluation& e, FaultShape shape,
                                                 std::optional<std::size_t> size_index) {
  std::vector<std::optional<long>> out;
  for (const RunOutcome& r : e.runs) {
    if (r.run.shape != shape || (size_index && r.run.size_index != *size_index)) continue;
    out.push_back(r.delay[static_cast<std::size_t>(r.run.joint - 1)]);
  }
  return out;
}

int NamedJoint(const std::array<std::optional<long>, kJoints>& delay) {
  if (!delay[0] && !delay[1]) return 3;
  if (delay[0] && delay[1] && *delay[0] == *delay[1]) return 2;
  if (!delay[1] || (delay[0] && *delay[0] < *delay[1])) return 0;
  return 1;
}

Confusion ConfusionOf(const Evaluation& e) {
  Confusion confusion{};
  for (const RunOutcome& r : e.runs) {
    ++confusion[static_cast<std::size_t>(r.run.joint - 1)]
               [static_cast<std::size_t>(NamedJoint(r.delay))];
  }
  return confusion;
}

InControlTally Pooled(const std::array<InControlTally, kJoints>& joints) {
  InControlTally sum;
  for (const InControlTally& t : joints) {
    sum.steps += t.steps;
    sum.alarms += t.alarms;
    sum.warmup_steps += t.warmup_steps;
    sum.warmup_alarms += t.warmup_alarms;
  }
  return sum;
}

}  // namespace repmon::experiments::studies::alarms
