// The task reader on arbitrary text: parse, check, and build the reference path of a valid task
// (bounded: a task the simulator would refuse for its length is skipped).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/config_fields.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/experiments/sim_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace repmon::experiments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = ParseJsonText(text, "task.json");
    repmon::sim::Task task;
    ConfigReader reader(JsonObject(json, "task.json"), {});
    DescribeTask(reader, task);
    reader.Finish([&](std::string* why) { return task.IsValid(why); });
    const repmon::sim::Reference reference(task);
    const double duration = reference.Duration();
    if (duration < 60.0) {
      for (double t = 0.0; t <= duration; t += duration / 64.0 + 1e-3) reference.At(t);
    }
  });
  return 0;
}
