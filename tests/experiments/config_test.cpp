// The config descriptions: every shipped config parses, its resolved config parses back to the
// same struct (written out the same), the generated key tables are those of docs/configs.md, and
// the checks of the description fire with the key named.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/config_docs.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/experiments/study_config.hpp"
#include "repmon/experiments/sweep.hpp"
#include "test_paths.hpp"

namespace repmon::experiments {
namespace {

const std::filesystem::path kConfigs =
    std::filesystem::path(repmon::testing::kSourceDir) / "configs";

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::filesystem::path> StudyConfigs() {
  std::vector<std::filesystem::path> paths;
  for (const auto& folder : {kConfigs, kConfigs / "quick", kConfigs / "sweeps"}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() == ".json" && entry.path().stem() != "simulate-tasks") {
        paths.push_back(entry.path());
      }
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

StudyConfig ParseStudy(const nlohmann::json& json, const std::filesystem::path& dir) {
  return ParseStudyConfig(json, "test.json", dir);
}

TEST(ConfigDescriptions, EveryShippedStudyConfigRoundTripsThroughItsResolvedConfig) {
  const auto paths = StudyConfigs();
  ASSERT_GE(paths.size(), 13u);
  for (const auto& path : paths) {
    nlohmann::json json = ReadJsonFile(path);
    if (HasSweep(json)) json = ParseSweepPlan(json, path.string()).ConfigOf(0);
    const StudyConfig first = ParseStudy(json, path.parent_path());
    const nlohmann::ordered_json resolved = ResolvedConfig(first);
    const StudyConfig second =
        ParseStudy(nlohmann::json::parse(resolved.dump()), path.parent_path());
    EXPECT_EQ(ResolvedConfig(second).dump(), resolved.dump()) << path;
    EXPECT_EQ(StudyName(second), json["study"].get<std::string>()) << path;
  }
}

TEST(ConfigDescriptions, ResolvedConfigHoldsWhatWasParsed) {
  const nlohmann::json json = nlohmann::json::parse(R"({
      "study": "pd-wear", "task": "tasks/stop-and-go.json", "runs_per_class": 7,
      "fault_wear": [10, 20], "delta_t": 5, "density": {"bandwidth": "sj", "grid_size": 256},
      "simulation": {"disturbances": {"torque_noise": 0.05}, "output_rate": 500}})");
  const StudyConfig config = ParseStudy(json, kConfigs);
  const auto& c = std::get<DetectionConfig>(config);
  EXPECT_FALSE(c.over_temperature);
  EXPECT_EQ(c.design.runs_per_class, 7);
  EXPECT_EQ(c.fault_wear_points, (std::vector<double>{10, 20}));
  EXPECT_EQ(c.delta_t, 5.0);
  EXPECT_EQ(c.design.task.task.name, "stop-and-go");
  EXPECT_EQ(c.common.density.grid_size, 256);
  EXPECT_EQ(c.common.density.options.bandwidth.rule, monitor::BandwidthRule::kSheatherJones);
  EXPECT_EQ(c.common.simulation.setup.disturbances.torque_noise, 0.05);
  EXPECT_EQ(c.common.simulation.setup.output_decimation, 4);
  const nlohmann::ordered_json resolved = ResolvedConfig(config);
  EXPECT_EQ(resolved["study"], "pd-wear");
  EXPECT_EQ(resolved["fault_wear"], nlohmann::ordered_json({10.0, 20.0}));
  EXPECT_EQ(resolved["density"]["bandwidth"], "sj");
  EXPECT_EQ(resolved["simulation"]["disturbances"]["torque_noise"], 0.05);
  EXPECT_FALSE(resolved.contains("delta_t_points"));
  // Every default is written: the plant's second joint with its own gear ratio.
  EXPECT_EQ(resolved["simulation"]["plant"]["joints"][1]["gear"]["ratio"], 60.0);
}

// Without a "task" key a study runs the default task file, relative to the config's folder.
TEST(ConfigDescriptions, AnAbsentTaskIsTheDefaultTaskFile) {
  const StudyConfig config = ParseStudy(nlohmann::json::parse(R"({"study": "weights"})"), kConfigs);
  const auto& c = std::get<WeightsConfig>(config);
  EXPECT_EQ(c.design.task.path, kDefaultStudyTask);
  EXPECT_EQ(c.design.task.task.name, "pick-and-place");
  EXPECT_FALSE(c.design.task.task.moves.empty());
}

TEST(ConfigDescriptions, SimulateConfigRoundTrips) {
  const auto path = kConfigs / "simulate-tasks.json";
  const SimulateConfig first = LoadSimulateConfig(path);
  const auto describe = [](auto& a, SimulateConfig& c) { DescribeSimulate(a, c); };
  const nlohmann::ordered_json resolved = WriteConfig(first, describe);
  const SimulateConfig second =
      ParseSimulateConfig(nlohmann::json::parse(resolved.dump()), "resolved.json", kConfigs);
  EXPECT_EQ(WriteConfig(second, describe).dump(), resolved.dump());
  EXPECT_EQ(second.tasks.size(), first.tasks.size());
  EXPECT_EQ(second.executions, first.executions);
}

// A ramp is linear in the execution index from its start (first execution) to its end (last).
TEST(ConfigDescriptions, ARampRunsFromStartToEnd) {
  const nlohmann::json j = nlohmann::json::parse(
      R"({"tasks": ["tasks/pick-and-place.json"], "executions": 5,
          "temperature": {"mode": "ramp", "start": 30, "end": 50},
          "wear": {"mode": "ramp", "start": 10, "end": 0}})");
  const SimulateConfig c = ParseSimulateConfig(j, "ramp.json", kConfigs);
  const double expected_temperature[] = {30, 35, 40, 45, 50};
  for (long k = 0; k < 5; ++k) {
    const sim::ExecutionConditions conditions = ConditionsOf(c, k);
    EXPECT_DOUBLE_EQ(conditions.temperature, expected_temperature[k]) << k;
    EXPECT_DOUBLE_EQ(conditions.wear(0), 10.0 - 2.5 * static_cast<double>(k)) << k;
  }
  nlohmann::json missing_end = j;
  missing_end["temperature"].erase("end");
  EXPECT_THROW(ParseSimulateConfig(missing_end, "ramp.json", kConfigs), InputError);
}

// A temperature profile: the warm-up and the day sampled at each execution's start.
TEST(ConfigDescriptions, ATemperatureProfileIsSampledAtEachExecutionsStart) {
  const nlohmann::json j = nlohmann::json::parse(
      R"({"tasks": ["tasks/pick-and-place.json"], "executions": 4,
          "temperature": {"mode": "profile", "ambient": 20, "warmup_rise": 10,
                          "warmup_time_constant": 600, "daily_amplitude": 2,
                          "start_time": 0, "peak_time": 0, "cycle_time": 300}})");
  const SimulateConfig c = ParseSimulateConfig(j, "profile.json", kConfigs);
  for (long k = 0; k < 4; ++k) {
    const double t = 300.0 * static_cast<double>(k);
    const double expected = 20.0 + 10.0 * (1.0 - std::exp(-t / 600.0)) +
                            2.0 * std::cos(2.0 * std::numbers::pi * t / 86400.0);
    EXPECT_NEAR(ConditionsOf(c, k).temperature, expected, 1e-12) << k;
  }
  nlohmann::json bad = j;
  bad["temperature"]["cycle_time"] = 0;
  EXPECT_THROW(ParseSimulateConfig(bad, "profile.json", kConfigs), InputError);
  nlohmann::json wear_key = j;
  wear_key["temperature"]["jm"] = 3;  // Eq. 9's keys belong to a wear profile
  EXPECT_THROW(ParseSimulateConfig(wear_key, "profile.json", kConfigs), InputError);
}

void ExpectRejected(const std::string& text, const std::string& fragment) {
  try {
    ParseStudy(nlohmann::json::parse(text), kConfigs);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.where().file, "test.json");
  }
}

TEST(ConfigDescriptions, ChecksNameTheKey) {
  ExpectRejected(R"({"study": "weights", "runs_per_class": 1})",
                 "/runs_per_class: expected at least 2");
  ExpectRejected(R"({"study": "pd-wear", "pf": 1})", "/pf: expected a probability in (0, 1)");
  ExpectRejected(R"({"study": "pd-temperature", "delta_t": []})",
                 "/delta_t: expected at least one value");
  ExpectRejected(R"({"study": "wear-test", "executions": 5})",
                 "/executions: expected more executions");
  ExpectRejected(R"({"study": "wear-test", "final_wear": 9, "wear_profile": {}})",
                 "/final_wear: give either");
  ExpectRejected(R"({"study": "wear-test", "wear_profile": {"b": 0}})", "/wear_profile/b:");
  ExpectRejected(R"({"study": "wear-test", "data": "cooked"})",
                 "/data: expected raw or weighted, found 'cooked'");
  ExpectRejected(R"({"study": "wear-test", "density": {"bandwidth": "wide"}})",
                 "/density/bandwidth: expected normal");
  ExpectRejected(R"({"study": "wear-test", "density": {"grid_size": 2}})",
                 "/density/grid_size: expected 3 to 1048576 points");
  ExpectRejected(R"({"study": "wear-test", "monitored_joint": 3})",
                 "/monitored_joint: expected 1 or 2");
  ExpectRejected(R"({"study": "wear-test", "simulation": {"output_rate": 3}})",
                 "/simulation/output_rate: expected a rate");
  ExpectRejected(R"({"study": "wear-test", "simulation": {"plant": {"joints": [{}]}}})",
                 "/simulation/plant/joints: expected 2 entries");
  ExpectRejected(
      R"({"study": "wear-test", "simulation": {"plant": {"joints": [{}, {"gear": {"ratio": -1}}]}}})",
      "/simulation/plant/joints/1/gear:");
  ExpectRejected(R"({"study": "wear-test", "simulation": {"integrator": {"method": "rk4"}}})",
                 "/simulation/integrator/method: expected erk, adams or bdf");
  ExpectRejected(
      R"({"study": "wear-test", "simulation": {"plant": {"joints": [{}, {"gear": {"stiffness_high": 58000}}]}}})",
      "/simulation/integrator: the fixed step of 0.5 ms is unstable for this plant: joint 2's gear "
      "spring");
  ExpectRejected(R"({"study": "wear-test", "simulation": {"integrator": {"steps_per_sample": 0}}})",
                 "/simulation/integrator/steps_per_sample:");
  ExpectRejected(R"({"study": "mixed-tasks", "tasks": ["tasks/pick-and-place.json"]})",
                 "/tasks: expected an array of at least 2 task files");
  ExpectRejected(R"({"study": "multivariate", "grid_size_2d": 4096})",
                 "/grid_size_2d: expected 3 to 2048 points per axis");
  ExpectRejected(R"({"study": "multivariate", "over_wear": {"fault_wear": []}})",
                 "/over_wear/fault_wear: expected at least one value");
  ExpectRejected(R"({"study": "multivariate", "isolation": {"runs_per_class": 2}})",
                 "/isolation/runs_per_class: expected at least 3");
  ExpectRejected(R"({"study": "multivariate", "delta_t": [0, 5]})", "/delta_t: unknown key");
  ExpectRejected(R"({"study": "alarms", "commissioning": 10})", "fewer speed bins");
  ExpectRejected(R"({"study": "alarms", "earliest_onset": 60})", "onset after the commissioning");
  ExpectRejected(R"({"study": "alarms", "horizon": 401})", "earliest_onset + horizon");
  ExpectRejected(R"({"study": "alarms", "arl": [1]})", "expected 2 to 10^7");
  ExpectRejected(R"({"study": "alarms", "temperature_profile": {"cycle_time": 0}})",
                 "positive cycle time");
  ExpectRejected(R"({"study": "benchmark", "speed_bins": 0})",
                 "/speed_bins: expected 1 to 100 bins");
  ExpectRejected(R"({"study": "benchmark", "over_temperature": {"fault_wear": -1}})",
                 "/over_temperature/fault_wear:");
  ExpectRejected(R"({"study": "weights", "colour": "blue"})", "/colour: unknown key");
  ExpectRejected(R"({"study": "weights", "density": {"colour": 1}})",
                 "/density/colour: unknown key");
  ExpectRejected(R"({"seed": 1})", "/study: required");
  ExpectRejected(R"({"study": "wear-test", "executions": 18446744073709551615})",
                 "/executions: expected an integer up to 9223372036854775807");
  ExpectRejected(R"({"study": "wear-test", "executions": 1e3})",
                 "/executions: expected an integer, found the number 1000.0");
}

// docs/configs.md holds the tables `repmon config-docs` prints, between two marker lines.
TEST(ConfigDocs, DocsConfigsMdHoldsTheGeneratedTables) {
  const std::string doc =
      ReadText(std::filesystem::path(repmon::testing::kSourceDir) / "docs/configs.md");
  const std::string begin = "<!-- generated by `repmon config-docs`: begin -->\n";
  const std::string end = "<!-- generated by `repmon config-docs`: end -->";
  const auto from = doc.find(begin);
  const auto to = doc.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  std::string expected = "\n";
  expected.append(ConfigKeyTables());
  EXPECT_EQ(doc.substr(from + begin.size(), to - from - begin.size()), expected)
      << "regenerate with: repmon config-docs";
}

// Every row of a key that sets how many executions a study plans names the limit it meets after
// parsing (the controller rate's row, kMaxControllerSamples, likewise).
TEST(ConfigDocs, KeysThatSizeTheWorkNameTheLimitTheyMeetAfterParsing) {
  const std::string tables = ConfigKeyTables();
  const std::vector<std::pair<std::string, std::string>> keys{
      {"`executions`", "kMaxPlannedExecutions"},
      {"`executions_per_task`", "kMaxPlannedExecutions"},
      {"`nominal_runs`", "kMaxPlannedExecutions"},
      {"`runs_per_class`", "kMaxPlannedExecutions"},
      {"`isolation.runs_per_class`", "kMaxPlannedExecutions"},
      {"`sequences`", "kMaxPlannedExecutions"},
      {"`horizon`", "kMaxPlannedExecutions"},
      {"`controller.sample_rate`", "kMaxControllerSamples"}};
  for (const auto& [key, limit] : keys) {
    int rows = 0;
    for (std::size_t at = tables.find("| " + key + " |"); at != std::string::npos;
         at = tables.find("| " + key + " |", at + 1)) {
      const std::string row = tables.substr(at, tables.find('\n', at) - at);
      EXPECT_NE(row.find(limit), std::string::npos) << row;
      ++rows;
    }
    EXPECT_GT(rows, 0) << key;
  }
}

TEST(ConfigDocs, EveryStudyKeyIsListed) {
  const std::string tables = ConfigKeyTables();
  for (const char* key :
       {"`runs_per_class`", "`pf`", "`confidence`", "`nominal_executions`", "`mixes`",
        "`speed_bins`", "`plant.joints[1].friction.coulomb_temperature_rate` | `0.0025`",
        "`disturbances.disturbance_sd` | `0.01`", "`density.grid_size` | `1024`"}) {
    EXPECT_NE(tables.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace repmon::experiments
