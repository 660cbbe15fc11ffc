// RunStudy: the typed config names its study.

#include "studies.hpp"

namespace repmon::experiments {

StudyOutcome RunStudy(const StudyConfig& config, const StudyEnvironment& env) {
  return std::visit(
      [&](const auto& c) -> StudyOutcome {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, WearTestConfig>) return studies::RunWearTest(c, env);
        if constexpr (std::is_same_v<C, MixedTasksConfig>) return studies::RunMixedTasks(c, env);
        if constexpr (std::is_same_v<C, WeightsConfig>) return studies::RunWeights(c, env);
        if constexpr (std::is_same_v<C, DetectionConfig>) {
          return studies::RunDetectionSweep(c, env);
        }
        if constexpr (std::is_same_v<C, MultivariateConfig>) {
          return studies::RunMultivariate(c, env);
        }
        if constexpr (std::is_same_v<C, BenchmarkConfig>) return studies::RunBenchmark(c, env);
        if constexpr (std::is_same_v<C, AlarmsConfig>) return studies::RunAlarms(c, env);
        if constexpr (std::is_same_v<C, InControlConfig>) return studies::RunInControl(c, env);
      },
      config);
}

}  // namespace repmon::experiments
