#pragma once
// The paper's studies, one Run function each over its typed config (study_config.hpp): each
// simulates, estimates, evaluates, writes its tables into env.out, and returns its summary and
// key figures. Private to experiments/src; RunStudy (study.hpp) dispatches.

#include "study_support.hpp"

namespace repmon::experiments::studies {

StudyOutcome RunWearTest(const WearTestConfig& config, const StudyEnvironment& env);
StudyOutcome RunMixedTasks(const MixedTasksConfig& config, const StudyEnvironment& env);
StudyOutcome RunWeights(const WeightsConfig& config, const StudyEnvironment& env);
/// pd-temperature (points over the temperature spread) and pd-wear (over the fault size).
StudyOutcome RunDetectionSweep(const DetectionConfig& config, const StudyEnvironment& env);
/// 1-D and 2-D signals on both detection designs, and the isolation of the worn joint.
StudyOutcome RunMultivariate(const MultivariateConfig& config, const StudyEnvironment& env);
/// The paper's detector against other distances and features on both Fig. 6 designs.
StudyOutcome RunBenchmark(const BenchmarkConfig& config, const StudyEnvironment& env);
/// CUSUM alarms on long runs under a temperature profile: run lengths, delays, isolation.
StudyOutcome RunAlarms(const AlarmsConfig& config, const StudyEnvironment& env);
/// The conditional in-control ARL of each threshold design over many commissioning windows.
StudyOutcome RunInControl(const InControlConfig& config, const StudyEnvironment& env);

}  // namespace repmon::experiments::studies
