#include "repmon/experiments/config_docs.hpp"

#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/study_config.hpp"
#include "repmon/experiments/sweep.hpp"

namespace repmon::experiments {

std::string ConfigKeyTables() {
  std::string text;
  auto section = [&](const std::string& title, const std::vector<ConfigKey>& keys) {
    text += "### " + title + "\n\n" + KeyTable(keys) + "\n";
  };
  section("Task files (`configs/tasks/*.json`)",
          ListConfig(sim::Task{}, [](auto& a, sim::Task& t) { DescribeTask(a, t); }));
  section("`repmon simulate CONFIG.json`",
          ListConfig(SimulateConfig{}, [](auto& a, SimulateConfig& c) { DescribeSimulate(a, c); }));
  section("Keys every study shares", CommonKeys());
  for (const char* study : {"wear-test", "mixed-tasks", "weights", "pd-temperature", "pd-wear",
                            "multivariate", "benchmark", "alarms", "in-control"}) {
    section(std::string("Study `") + study + "`", StudyKeys(study));
  }
  section("The `sweep` section",
          ListConfig(SweepSection{}, [](auto& a, SweepSection& s) { DescribeSweep(a, s); }));
  return text;
}

}  // namespace repmon::experiments
