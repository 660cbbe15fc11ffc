#pragma once
// Reading the simulator's configuration from JSON: tasks, plant overrides, controller,
// disturbances, integrator, and what `repmon simulate` should run. Every key has the default of
// the corresponding C++ struct; docs/configs.md lists them.

#include <filesystem>
#include <string>
#include <vector>

#include "repmon/experiments/json_config.hpp"
#include "repmon/sim/simulator.hpp"
#include "repmon/sim/task.hpp"
#include "repmon/sim/wear_profile.hpp"

namespace repmon::experiments {

/// A task file (configs/tasks/*.json).
sim::Task LoadTask(const std::filesystem::path& path);
sim::Task ParseTask(JsonObject object);

/// The wear profile of Eq. 9 from an object with keys w0, wf, jm, b (absent: `defaults`).
sim::WearProfile ParseWearProfile(JsonObject object, const sim::WearProfile& defaults);

/// The "plant", "controller", "disturbances", "integrator" sections over the defaults.
sim::SimulationSetup ParseSimulationSetup(JsonObject& config);

/// How temperature or wear is chosen for each execution.
struct ConditionSpec {
  enum class Mode { kFixed, kUniform, kProfile } mode = Mode::kFixed;
  double value = 0.0;            ///< kFixed
  double low = 0.0, high = 0.0;  ///< kUniform: U[low, high]
  sim::WearProfile profile;      ///< kProfile (wear only): Eq. 9 over the execution index

  static ConditionSpec Fixed(double value) {
    ConditionSpec spec;
    spec.value = value;
    return spec;
  }
};

struct SimulateConfig {
  std::filesystem::path source;
  std::vector<sim::Task> tasks;  ///< executions cycle through them in order
  long executions = 1;
  std::uint64_t seed = 1;
  ConditionSpec temperature = ConditionSpec::Fixed(30.0);
  ConditionSpec wear = ConditionSpec::Fixed(0.0);
  int wear_joint = 1;           ///< 1 or 2: the joint that wears
  double output_rate = 1000.0;  ///< [Hz]; divides the controller rate
  sim::SimulationSetup setup;
};

SimulateConfig LoadSimulateConfig(const std::filesystem::path& path);

/// The conditions of execution `index` under `config` (seeded from the master seed and index).
sim::ExecutionConditions ConditionsOf(const SimulateConfig& config, long index);

/// The per-execution seed used everywhere: from a master seed and an index.
std::uint64_t ExecutionSeed(std::uint64_t master_seed, long index);

}  // namespace repmon::experiments
