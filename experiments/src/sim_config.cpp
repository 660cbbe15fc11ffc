#include "repmon/experiments/sim_config.hpp"

#include "repmon/experiments/random_streams.hpp"
#include "repmon/random.hpp"

namespace repmon::experiments {

TextCodec<sim::IntegrationMethod> IntegrationMethodNames() {
  return NamedValues<sim::IntegrationMethod>({{sim::IntegrationMethod::kErk, "erk"},
                                              {sim::IntegrationMethod::kAdams, "adams"},
                                              {sim::IntegrationMethod::kBdf, "bdf"}});
}

TextCodec<ConditionSpec::Mode> ConditionModeNames() {
  return NamedValues<ConditionSpec::Mode>({{ConditionSpec::Mode::kFixed, "fixed"},
                                           {ConditionSpec::Mode::kUniform, "uniform"},
                                           {ConditionSpec::Mode::kRamp, "ramp"},
                                           {ConditionSpec::Mode::kProfile, "profile"}});
}

sim::Task LoadTask(const std::filesystem::path& path) {
  return UseJsonFile(path, [&](const nlohmann::json& json) {
    sim::Task task;
    ConfigReader reader(JsonObject(json, path.string()), path.parent_path());
    DescribeTask(reader, task);
    reader.Finish([&](std::string* why) { return task.IsValid(why); });
    return task;
  });
}

SimulateConfig ParseSimulateConfig(const nlohmann::json& json, const std::string& source,
                                   const std::filesystem::path& config_dir) {
  return ReadConfig<SimulateConfig>(json, source, config_dir,
                                    [](auto& a, SimulateConfig& c) { DescribeSimulate(a, c); });
}

SimulateConfig LoadSimulateConfig(const std::filesystem::path& path) {
  return UseJsonFile(path, [&](const nlohmann::json& json) {
    return ParseSimulateConfig(json, path.string(), path.parent_path());
  });
}

std::uint64_t ExecutionSeed(std::uint64_t master_seed, long index) {
  return DeriveSeed(master_seed, static_cast<std::uint64_t>(index));
}

sim::ExecutionConditions ConditionsOf(const SimulateConfig& config, long index) {
  sim::ExecutionConditions conditions;
  conditions.seed = ExecutionSeed(config.seed, index);
  RandomStream draws(DeriveSeed(conditions.seed, kConditionsStream));
  auto pick = [&](const ConditionSpec& spec, ConditionKind kind) {
    switch (spec.mode) {
      case ConditionSpec::Mode::kFixed:
        return spec.value;
      case ConditionSpec::Mode::kUniform:
        return spec.low + (spec.high - spec.low) * draws.Uniform();
      case ConditionSpec::Mode::kRamp:
        return config.executions < 2
                   ? spec.start
                   : spec.start + (spec.end - spec.start) * static_cast<double>(index) /
                                      static_cast<double>(config.executions - 1);
      case ConditionSpec::Mode::kProfile:
        return kind == ConditionKind::kWear ? spec.profile(static_cast<double>(index))
                                            : spec.temperature_profile(static_cast<double>(index));
    }
    return spec.value;
  };
  conditions.temperature = pick(config.temperature, ConditionKind::kTemperature);
  const double wear = pick(config.wear, ConditionKind::kWear);
  conditions.wear = sim::Vector2::Zero();
  conditions.wear(config.wear_joint - 1) = wear;
  return conditions;
}

}  // namespace repmon::experiments
