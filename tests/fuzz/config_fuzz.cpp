// The JSON config readers on arbitrary text: a study config (every study's schema, chosen by its
// "study" key), a sweep (its section and its first cases), and a `repmon simulate` config.
// Task files are looked up in an empty folder, so a config can name none that exists.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/study_config.hpp"
#include "repmon/experiments/sweep.hpp"

namespace {

const std::filesystem::path& EmptyFolder() {
  static const std::filesystem::path folder = [] {
    const auto path = std::filesystem::temp_directory_path() / "repmon_config_fuzz";
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace repmon::experiments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = ParseJsonText(text, "fuzz.json");
    if (HasSweep(json)) {
      const SweepPlan plan = ParseSweepPlan(json, "fuzz.json");
      for (long k = 0; k < std::min(plan.CaseCount(), 3L); ++k) {
        repmon::fuzz::ExpectOnlyInputErrors(
            [&] { ParseStudyConfig(plan.ConfigOf(k), "fuzz.json", EmptyFolder()); });
      }
    } else if (json.is_object() && json.contains("tasks") && !json.contains("study")) {
      ParseSimulateConfig(json, "fuzz.json", EmptyFolder());
    } else {
      const StudyConfig config = ParseStudyConfig(json, "fuzz.json", EmptyFolder());
      ResolvedConfig(config);
    }
  });
  return 0;
}
