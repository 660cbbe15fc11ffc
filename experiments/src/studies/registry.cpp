// The study names `repmon run` knows, and the scalar key figures a sweep keeps of each.

#include <algorithm>

#include "repmon/experiments/csv.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunStudy(JsonObject& config, const StudyEnvironment& env) {
  const std::string study = config.RequiredString("study");
  if (study == "wear-test") return RunWearTest(config, env);
  if (study == "mixed-tasks") return RunMixedTasks(config, env);
  if (study == "weights") return RunWeights(config, env);
  if (study == "pd-temperature") return RunDetectionSweep(config, env, true);
  if (study == "pd-wear") return RunDetectionSweep(config, env, false);
  config.Fail(
      "study",
      "expected wear-test, mixed-tasks, weights, pd-temperature or pd-wear, found '" + study + "'");
}

namespace {

void DetectionFigures(const nlohmann::ordered_json& summary, nlohmann::ordered_json& figures) {
  const bool over_temperature = summary["study"] == "pd-temperature";
  const nlohmann::ordered_json& points = over_temperature ? summary["delta_t"] : summary["wear"];
  const std::size_t n = summary["pd_raw"].size();
  for (std::size_t p = 0; p < n; ++p) {
    // One point: plain names; several: the point's value in the name, e.g. "pd_raw@dt=25".
    const std::string suffix = n == 1 ? ""
                                      : std::string(over_temperature ? "@dt=" : "@wc=") +
                                            FormatNumber(points[p].get<double>());
    figures["pd_raw" + suffix] = summary["pd_raw"][p]["pd"];
    figures["pd_weighted" + suffix] = summary["pd_weighted"][p]["pd"];
    figures["auc_raw" + suffix] = summary["pd_raw"][p]["auc"];
    figures["auc_weighted" + suffix] = summary["pd_weighted"][p]["auc"];
  }
}

double MaxOf(const nlohmann::ordered_json& list) {
  double m = 0.0;
  for (const auto& v : list) m = std::max(m, v.get<double>());
  return m;
}

}  // namespace

nlohmann::ordered_json KeyFigures(const nlohmann::ordered_json& summary) {
  nlohmann::ordered_json figures = nlohmann::ordered_json::object();
  const std::string study = summary.value("study", "");
  if (study == "weights") {
    for (const char* key : {"alpha", "beta", "alpha_stderr", "beta_stderr", "peak_speed"}) {
      figures[key] = summary[key];
    }
    figures["half_max_low"] = summary["half_max_band"][0];
    figures["half_max_high"] = summary["half_max_band"][1];
    figures["fit_cost"] = summary["fit_cost"];
  } else if (study == "pd-temperature" || study == "pd-wear") {
    DetectionFigures(summary, figures);
  } else if (study == "wear-test") {
    figures["drift"] = summary["drift"]["value"];
    figures["distance_last"] = summary["distance_to_reference"].back();
    figures["cusum_last"] = summary["cusum"].back();
    figures["cusum_max"] = MaxOf(summary["cusum"]);
    figures["spearman_wear_distance"] = summary["spearman_wear_distance"];
  } else if (study == "mixed-tasks") {
    figures["envelope_min_last"] = summary["envelope_min"].back();
    figures["envelope_max_last"] = summary["envelope_max"].back();
    for (const auto& [task, drift] : summary["drift_per_task"].items()) {
      figures["drift_" + task] = drift["value"];
    }
  }
  return figures;
}

}  // namespace repmon::experiments::studies
