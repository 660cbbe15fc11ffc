#pragma once
// What a sweep keeps of one finished case: a line of its journal, a row of cases.csv and of
// timings.csv.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "repmon/experiments/study.hpp"

namespace repmon::experiments {

enum class CaseStatus { kOk, kFailed };

struct CaseRecord {
  long case_index = 0;
  std::uint64_t seed = 0;
  CaseStatus status = CaseStatus::kOk;
  std::string message;  ///< why the case failed (one line), empty when it succeeded
  KeyFigures figures;   ///< the study's key figures, empty when the case failed
  double seconds = 0.0;
  long executions = 0;  ///< simulated, pilots included

  bool ok() const { return status == CaseStatus::kOk; }
};

/// The journal payload: {"case", "seed", "status", "message", "figures", "seconds",
/// "executions"}; a non-finite key figure is written as null and read back as NaN.
void to_json(nlohmann::ordered_json& j, const CaseRecord& record);
/// Throws InputError when a field is missing or of the wrong type.
void from_json(const nlohmann::ordered_json& j, CaseRecord& record);

}  // namespace repmon::experiments
