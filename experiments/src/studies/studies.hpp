#pragma once
// The paper's studies. Each reads its own keys from the config (the common ones are parsed by
// ParseCommon), writes its tables into env.out, and returns its summary (results only).

#include <nlohmann/json.hpp>

#include "study_support.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunWearTest(JsonObject& config, const StudyEnvironment& env);
nlohmann::ordered_json RunMixedTasks(JsonObject& config, const StudyEnvironment& env);
nlohmann::ordered_json RunWeights(JsonObject& config, const StudyEnvironment& env);
/// pd-temperature (sweep over the temperature spread) and pd-wear (sweep over the fault size).
nlohmann::ordered_json RunDetectionSweep(JsonObject& config, const StudyEnvironment& env,
                                         bool over_temperature);

/// Runs the study named by the config's "study" key (an InputError for an unknown name).
nlohmann::ordered_json RunStudy(JsonObject& config, const StudyEnvironment& env);

/// The scalar results of a study's summary that a sweep tabulates, one column each (cases.csv):
/// weights: the fit; pd-*: Pd and AUC, raw and weighted, per point; wear-test: drift, last
/// distance and CUSUM; mixed-tasks: the envelope at the last execution and each task's drift.
nlohmann::ordered_json KeyFigures(const nlohmann::ordered_json& summary);

}  // namespace repmon::experiments::studies
