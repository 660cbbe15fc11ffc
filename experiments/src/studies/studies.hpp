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

}  // namespace repmon::experiments::studies
