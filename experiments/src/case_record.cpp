#include "repmon/experiments/case_record.hpp"

#include <cmath>
#include <limits>

#include "repmon/error.hpp"

namespace repmon::experiments {

void to_json(nlohmann::ordered_json& j, const CaseRecord& record) {
  nlohmann::ordered_json figures = nlohmann::ordered_json::object();
  for (const KeyFigure& f : record.figures) {
    figures[f.name] =
        std::isfinite(f.value) ? nlohmann::ordered_json(f.value) : nlohmann::ordered_json(nullptr);
  }
  j = nlohmann::ordered_json::object();
  j["case"] = record.case_index;
  j["seed"] = record.seed;
  j["status"] = record.ok() ? "ok" : "failed";
  j["message"] = record.message;
  j["figures"] = std::move(figures);
  j["seconds"] = record.seconds;
  j["executions"] = record.executions;
}

void from_json(const nlohmann::ordered_json& j, CaseRecord& record) {
  try {
    record.case_index = j.at("case").get<long>();
    record.seed = j.at("seed").get<std::uint64_t>();
    const std::string status = j.at("status").get<std::string>();
    if (status != "ok" && status != "failed") throw InputError("unknown case status " + status);
    record.status = status == "ok" ? CaseStatus::kOk : CaseStatus::kFailed;
    record.message = j.at("message").get<std::string>();
    record.figures.clear();
    for (const auto& [name, value] : j.at("figures").items()) {
      record.figures.push_back({name, value.is_number()
                                          ? value.get<double>()
                                          : std::numeric_limits<double>::quiet_NaN()});
    }
    record.seconds = j.at("seconds").get<double>();
    record.executions = j.at("executions").get<long>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("a case record is malformed: ") + e.what());
  }
}

}  // namespace repmon::experiments
