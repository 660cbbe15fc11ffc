// Every integer in every config description that has no upper bound of its own (a count, which
// may size an allocation) must be limited elsewhere before work starts: this test lists where.
// A new count without a bound fails it until its limit is written down here and checked.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "repmon/experiments/config_fields.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/study_config.hpp"
#include "repmon/experiments/sweep.hpp"

namespace repmon::experiments {
namespace {

// Description, key -> where its limit is checked before any work (docs/limits.md lists each).
const std::map<std::string, std::string>& CheckedElsewhere() {
  static const std::map<std::string, std::string> checked = {
      {"alarms:commissioning", "a Check: below earliest_onset, itself below executions"},
      {"alarms:commissioning_start",
       "a Check: commissioning_start + commissioning below earliest_onset, itself below "
       "executions"},
      {"alarms:earliest_onset", "a Check: earliest_onset + horizon <= executions"},
      {"alarms:executions",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"alarms:horizon",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory (the fault runs)"},
      {"alarms:sequences",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"benchmark:runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"common:seed", "not a size: any 64-bit seed"},
      {"in-control:commissioning", "a Check: settle + windows x the longest window <= executions"},
      {"in-control:executions",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"in-control:long_commissioning",
       "a Check: settle + windows x the longest window <= executions"},
      {"in-control:sequences",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"in-control:settle", "a Check: settle + windows x the longest window <= executions"},
      {"in-control:windows", "a Check: settle + windows x the longest window <= executions"},
      {"mixed-tasks:executions_per_task",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"mixed-tasks:nominal_runs",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"multivariate:isolation.runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"multivariate:runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"pd-temperature:runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory (RunDetectionSweep)"},
      {"pd-wear:runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory (RunDetectionSweep)"},
      {"simulate:integrator.max_order", "IntegratorOptions::IsValid: 1-12 for Adams, 1-5 for BDF"},
      {"simulate:integrator.max_steps",
       "not a size: CVODE's cap on its steps per controller sample (time, no memory)"},
      {"simulate:seed", "not a size: any 64-bit seed"},
      {"wear-test:executions",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
      {"wear-test:nominal_executions", "a Check: below executions"},
      {"weights:min_samples_per_bin", "not a size: a bin with fewer samples is left empty"},
      {"weights:runs_per_class",
       "CheckPlannedWork: at most kMaxPlannedExecutions (700,000) executions planned, and their "
       "memory"},
  };
  return checked;
}

std::map<std::string, std::vector<ConfigKey>> EveryDescription() {
  std::map<std::string, std::vector<ConfigKey>> out;
  out["task"] = ListConfig(sim::Task{}, [](auto& a, sim::Task& t) { DescribeTask(a, t); });
  out["simulate"] =
      ListConfig(SimulateConfig{}, [](auto& a, SimulateConfig& c) { DescribeSimulate(a, c); });
  out["common"] = CommonKeys();
  for (const char* study : {"wear-test", "mixed-tasks", "weights", "pd-temperature", "pd-wear",
                            "multivariate", "benchmark", "alarms", "in-control"}) {
    out[study] = StudyKeys(study);
  }
  out["sweep"] = ListConfig(SweepSection{}, [](auto& a, SweepSection& s) { DescribeSweep(a, s); });
  return out;
}

TEST(ConfigLimits, EveryUnboundedCountIsCheckedBeforeWork) {
  std::set<std::string> seen;
  for (const auto& [description, keys] : EveryDescription()) {
    for (const ConfigKey& key : keys) {
      if (!key.unbounded_count) continue;
      const std::string name = description + ":" + key.key;
      seen.insert(name);
      EXPECT_TRUE(CheckedElsewhere().count(name) == 1)
          << name << " is an integer without an upper bound: give it a Bound, or check its "
          << "limit before work and list it here";
    }
  }
  // No stale entries: each listed key is still an unbounded count.
  for (const auto& [name, where] : CheckedElsewhere()) {
    EXPECT_EQ(seen.count(name), 1U) << name << " (" << where << ") is no longer one";
  }
}

}  // namespace
}  // namespace repmon::experiments
