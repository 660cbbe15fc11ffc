#include "repmon/experiments/study_config.hpp"

#include <algorithm>
#include <set>

#include "repmon/monitor/bandwidth.hpp"

namespace repmon::experiments {
namespace {

enum class StudyKind {
  kWearTest,
  kMixedTasks,
  kWeights,
  kPdTemperature,
  kPdWear,
  kMultivariate,
  kBenchmark,
  kAlarms,
  kInControl
};

TextCodec<StudyKind> StudyNames() {
  return NamedValues<StudyKind>({{StudyKind::kWearTest, "wear-test"},
                                 {StudyKind::kMixedTasks, "mixed-tasks"},
                                 {StudyKind::kWeights, "weights"},
                                 {StudyKind::kPdTemperature, "pd-temperature"},
                                 {StudyKind::kPdWear, "pd-wear"},
                                 {StudyKind::kMultivariate, "multivariate"},
                                 {StudyKind::kBenchmark, "benchmark"},
                                 {StudyKind::kAlarms, "alarms"},
                                 {StudyKind::kInControl, "in-control"}});
}

/// Calls `f(describe)` with the description of `config`'s study, for any archive.
template <typename F>
void WithDescription(StudyConfig& config, F&& f) {
  std::visit(
      [&](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, WearTestConfig>) {
          f(c, [](auto& a, WearTestConfig& x) { DescribeWearTest(a, x); });
        } else if constexpr (std::is_same_v<C, MixedTasksConfig>) {
          f(c, [](auto& a, MixedTasksConfig& x) { DescribeMixedTasks(a, x); });
        } else if constexpr (std::is_same_v<C, WeightsConfig>) {
          f(c, [](auto& a, WeightsConfig& x) { DescribeWeights(a, x); });
        } else if constexpr (std::is_same_v<C, DetectionConfig>) {
          f(c, [](auto& a, DetectionConfig& x) { DescribeDetection(a, x); });
        } else if constexpr (std::is_same_v<C, MultivariateConfig>) {
          f(c, [](auto& a, MultivariateConfig& x) { DescribeMultivariate(a, x); });
        } else if constexpr (std::is_same_v<C, BenchmarkConfig>) {
          f(c, [](auto& a, BenchmarkConfig& x) { DescribeBenchmark(a, x); });
        } else if constexpr (std::is_same_v<C, AlarmsConfig>) {
          f(c, [](auto& a, AlarmsConfig& x) { DescribeAlarms(a, x); });
        } else {
          f(c, [](auto& a, InControlConfig& x) { DescribeInControl(a, x); });
        }
      },
      config);
}

StudyConfig DefaultConfigOf(StudyKind kind) {
  switch (kind) {
    case StudyKind::kWearTest:
      return WearTestConfig{};
    case StudyKind::kMixedTasks:
      return MixedTasksConfig{};
    case StudyKind::kWeights:
      return WeightsConfig{};
    case StudyKind::kMultivariate:
      // (in place: GCC 12 warns of an uninitialised string when a temporary is moved in)
      return StudyConfig(std::in_place_type<MultivariateConfig>);
    case StudyKind::kBenchmark:
      return StudyConfig(std::in_place_type<BenchmarkConfig>);
    case StudyKind::kAlarms:
      return StudyConfig(std::in_place_type<AlarmsConfig>);
    case StudyKind::kInControl:
      return StudyConfig(std::in_place_type<InControlConfig>);
    case StudyKind::kPdTemperature:
    case StudyKind::kPdWear:
      break;
  }
  DetectionConfig detection;
  detection.over_temperature = kind == StudyKind::kPdTemperature;
  return detection;
}

}  // namespace

TextCodec<monitor::ArlMethod> ArlMethodNames() {
  return NamedValues<monitor::ArlMethod>({{monitor::ArlMethod::kResampled, "resampled"},
                                          {monitor::ArlMethod::kGamma, "gamma"},
                                          {monitor::ArlMethod::kEmpirical, "empirical"},
                                          {monitor::ArlMethod::kGaussian, "gaussian"}});
}

TextCodec<MonitoredData> MonitoredDataNames() {
  return NamedValues<MonitoredData>(
      {{MonitoredData::kRaw, "raw"}, {MonitoredData::kWeighted, "weighted"}});
}

TextCodec<monitor::BandwidthSpec> BandwidthNames() {
  return {[](const std::string& text) { return monitor::ParseBandwidth(text); },
          [](const monitor::BandwidthSpec& spec) { return spec.ToString(); }};
}

TextCodec<monitor::DensityMethod> DensityMethodNames() {
  return {[](const std::string& text) { return monitor::ParseDensityMethod(text); },
          [](const monitor::DensityMethod& method) { return monitor::ToString(method); }};
}

double WearTestConfig::WearOf(long j) const {
  if (j < nominal_executions) return 0.0;
  if (final_wear) {
    return *final_wear * static_cast<double>(j - nominal_executions + 1) /
           static_cast<double>(executions - nominal_executions);
  }
  return wear_profile.value_or(DefaultProfile())(static_cast<double>(j));
}

sim::WearProfile WearTestConfig::DefaultProfile() const {
  const double midpoint =
      static_cast<double>(nominal_executions + (executions - nominal_executions) / 3);
  return sim::WearProfile{0.0, 50.0, midpoint, 1.0};
}

std::vector<double> Figure6TemperatureSpreads() {
  return {0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50};
}

std::vector<double> Figure6FaultSizes() {
  return {5, 10, 15, 20, 25, 30, 35, 40, 45, 50};
}

std::vector<std::pair<double, double>> DetectionConfig::Points() const {
  std::vector<std::pair<double, double>> points;
  for (double dt : delta_t_points) {
    if (over_temperature) points.emplace_back(dt, fault_wear);
  }
  for (double wear : fault_wear_points) {
    if (!over_temperature) points.emplace_back(delta_t, wear);
  }
  return points;
}

std::vector<std::pair<double, double>> Figure6Designs::TemperaturePoints() const {
  std::vector<std::pair<double, double>> points;
  for (double dt : temperature_delta_t) points.emplace_back(dt, temperature_fault_wear);
  return points;
}

double Figure6Designs::LargestSpread() const {
  double largest = wear_delta_t;
  for (const double dt : temperature_delta_t) largest = std::max(largest, dt);
  return largest;
}

std::vector<std::pair<double, double>> Figure6Designs::WearPoints() const {
  std::vector<std::pair<double, double>> points;
  for (double wear : wear_fault_wear) points.emplace_back(wear_delta_t, wear);
  return points;
}

StudyConfig ParseStudyConfig(const nlohmann::json& json, const std::string& source,
                             const std::filesystem::path& config_dir) {
  ConfigReader reader(JsonObject(json, source), config_dir);
  StudyKind kind = StudyKind::kWearTest;
  reader.Check(reader.Has("study"), "study", "required string is missing");
  reader.TextField("study", kind, "", StudyNames());
  StudyConfig config = DefaultConfigOf(kind);
  WithDescription(config, [&](auto& c, auto describe) { describe(reader, c); });
  reader.Finish({});
  return config;
}

std::string StudyName(const StudyConfig& config) {
  return std::visit(
      [](const auto& c) -> std::string {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, WearTestConfig>) return "wear-test";
        if constexpr (std::is_same_v<C, MixedTasksConfig>) return "mixed-tasks";
        if constexpr (std::is_same_v<C, WeightsConfig>) return "weights";
        if constexpr (std::is_same_v<C, DetectionConfig>) {
          return c.over_temperature ? "pd-temperature" : "pd-wear";
        }
        if constexpr (std::is_same_v<C, MultivariateConfig>) return "multivariate";
        if constexpr (std::is_same_v<C, BenchmarkConfig>) return "benchmark";
        if constexpr (std::is_same_v<C, AlarmsConfig>) return "alarms";
        if constexpr (std::is_same_v<C, InControlConfig>) return "in-control";
      },
      config);
}

nlohmann::ordered_json ResolvedConfig(const StudyConfig& config) {
  nlohmann::ordered_json out = {{"study", StudyName(config)}};
  StudyConfig copy = config;
  WithDescription(copy, [&](auto& c, auto describe) {
    ConfigWriter writer(out);
    describe(writer, c);
  });
  return out;
}

std::vector<ConfigKey> CommonKeys() {
  return ListConfig(CommonConfig{}, [](auto& a, CommonConfig& c) { DescribeCommon(a, c); });
}

std::vector<ConfigKey> StudyKeys(const std::string& study) {
  StudyConfig config = DefaultConfigOf(StudyNames().parse(study));
  std::vector<ConfigKey> keys;
  WithDescription(config, [&](auto& c, auto describe) {
    ConfigLister lister(keys);
    describe(lister, c);
  });
  std::set<std::string> common;
  for (const ConfigKey& k : CommonKeys()) common.insert(k.key);
  std::erase_if(keys, [&](const ConfigKey& k) { return common.count(k.key) > 0; });
  return keys;
}

}  // namespace repmon::experiments
