// repmon simulate end to end: outputs, reproducibility across runs and thread counts, solver
// failures as statuses, and strict configs.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>

#include "process.hpp"
#include "repmon/experiments/csv.hpp"

namespace repmon::testing {
namespace {

const char* kShortTask = R"({"name": "short", "start": [0.2, -0.3], "initial_dwell": 0.1,
  "moves": [{"target": [0.5, -0.6], "dwell": 0.1}, {"target": [0.2, -0.3], "dwell": 0.1}]})";

std::string Config(const std::string& extra) {
  return R"({"tasks": ["task.json"], "executions": 4, "seed": 9,
             "temperature": {"mode": "uniform", "low": 30, "high": 70},
             "wear": {"mode": "profile", "w0": 0, "wf": 50, "jm": 2, "b": 1})" +
         extra + "}";
}

TEST(SimulateCommand, WritesTheLongFormatTableAndTheSummary) {
  ScratchDir dir("simulate");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("config.json", Config(""));
  const ProcessResult r = RunRepmon({"simulate", config.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto table = experiments::ReadCsv(dir / "out" / "executions.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"execution", "task", "temperature", "wear", "t",
                                                    "q_ref1", "q_ref2", "phi1", "phi2", "dphi1",
                                                    "dphi2", "tau1", "tau2", "q1", "q2"}));
  const auto summary = nlohmann::json::parse(ReadFile(dir / "out" / "executions.json"));
  ASSERT_EQ(summary.size(), 4u);
  for (const auto& e : summary) {
    EXPECT_EQ(e["status"], "ok");
    EXPECT_GE(e["temperature"].get<double>(), 30.0);
    EXPECT_LE(e["temperature"].get<double>(), 70.0);
    EXPECT_GT(e["solver"]["steps"].get<long>(), 0);
  }
  // Eq. 9 with w0 = 0, wf = 50, jm = 2, b = 1: w_2 = 25, and w_0 = 25 (1 - 2/3).
  EXPECT_DOUBLE_EQ(summary[2]["wear"].get<double>(), 25.0);
  EXPECT_NEAR(summary[0]["wear"].get<double>(), 25.0 * (1.0 - 2.0 / 3.0), 1e-12);
  // The table feeds repmon monitor directly.
  const ProcessResult m =
      RunRepmon({"monitor", "--input", (dir / "out" / "executions.csv").string(), "--value-column",
                 "tau1", "--group-column", "execution", "--nominal", "3"});
  EXPECT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(CountLines(m.out), 1 + 4);  // header, one row per execution
}

TEST(SimulateCommand, SameSeedSameBytesWhateverTheThreadCount) {
  ScratchDir dir("simulate_repro");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("config.json", Config(""));
  std::string other_text = Config("");
  other_text.replace(other_text.find("\"seed\": 9"), 9, "\"seed\": 10");
  const auto other = dir.Write("other.json", other_text);
  ASSERT_EQ(
      RunRepmon({"simulate", config.string(), "--out", (dir / "a").string(), "--threads", "1"})
          .exit_code,
      0);
  ASSERT_EQ(
      RunRepmon({"simulate", config.string(), "--out", (dir / "b").string(), "--threads", "1"})
          .exit_code,
      0);
  ASSERT_EQ(
      RunRepmon({"simulate", config.string(), "--out", (dir / "c").string(), "--threads", "2"})
          .exit_code,
      0);
  ASSERT_EQ(RunRepmon({"simulate", other.string(), "--out", (dir / "d").string()}).exit_code, 0);
  const std::string a = ReadFile(dir / "a" / "executions.csv");
  EXPECT_EQ(a, ReadFile(dir / "b" / "executions.csv"));
  EXPECT_EQ(a, ReadFile(dir / "c" / "executions.csv"));
  EXPECT_NE(a, ReadFile(dir / "d" / "executions.csv"));
}

// --columns writes the named columns, in the order named, with the cells of the full table.
TEST(SimulateCommand, ColumnsWritesTheNamedColumnsOfTheFullTable) {
  ScratchDir dir("simulate_columns");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("config.json", Config(""));
  ASSERT_EQ(RunRepmon({"simulate", config.string(), "--out", (dir / "all").string()}).exit_code, 0);
  const ProcessResult r = RunRepmon({"simulate", config.string(), "--out", (dir / "some").string(),
                                     "--columns", "tau2,execution,t"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto all = experiments::ReadCsv(dir / "all" / "executions.csv");
  const auto some = experiments::ReadCsv(dir / "some" / "executions.csv");
  EXPECT_EQ(some.header, (std::vector<std::string>{"tau2", "execution", "t"}));
  ASSERT_EQ(some.RowCount(), all.RowCount());
  const std::size_t tau2 = all.ColumnIndex("tau2"), execution = all.ColumnIndex("execution"),
                    t = all.ColumnIndex("t");
  for (std::size_t row = 0; row < all.RowCount(); ++row) {
    ASSERT_EQ(some.Row(row), (std::vector<std::string>{std::string(all.Cell(row, tau2)),
                                                       std::string(all.Cell(row, execution)),
                                                       std::string(all.Cell(row, t))}))
        << row;
  }
}

// A bad --columns or --format is refused before anything runs: one line, exit 2, no folder.
TEST(SimulateCommand, BadColumnsOrFormatAreRefusedBeforeRunning) {
  ScratchDir dir("simulate_bad_columns");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("config.json", Config(""));
  for (const auto& [flag, value, expected] :
       {std::tuple<std::string, std::string, std::string>{"--columns", "t,torque",
                                                          "unknown column 'torque'"},
        {"--columns", "t,t", "the column 't' is named twice"},
        {"--columns", ",", "expected at least one column"},
        {"--format", "parquet", "expected csv or npy"}}) {
    const ProcessResult r =
        RunRepmon({"simulate", config.string(), "--out", (dir / "out").string(), flag, value});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flag + ": " + expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  }
}

TEST(SimulateCommand, ASolverFailureIsRecordedAndTheRestComplete) {
  ScratchDir dir("simulate_fail");
  dir.Write("task.json", kShortTask);
  // An absurd wear gain makes the friction of the worn executions far too stiff for CVODE; the
  // wear profile (a near step with b = 50) leaves executions 0 and 1 unworn.
  const auto config = dir.Write("config.json", R"({"tasks": ["task.json"], "executions": 4,
    "integrator": {"method": "adams"},
    "wear": {"mode": "profile", "w0": 0, "wf": 50, "jm": 2.5, "b": 50},
    "plant": {"joints": [{"friction": {"wear_gain": 1e6}}, {}]}})");
  const ProcessResult r = RunRepmon({"simulate", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("2 of 4 executions failed"), std::string::npos) << r.err;
  const auto summary = nlohmann::json::parse(ReadFile(dir / "out" / "executions.json"));
  ASSERT_EQ(summary.size(), 4u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(summary[j]["status"], j < 2 ? "ok" : "failed") << j;
    if (j >= 2) {
      EXPECT_NE(summary[j]["message"].get<std::string>().find("CV_"), std::string::npos)
          << summary[j]["message"];
    }
  }
  const auto table = experiments::ReadCsv(dir / "out" / "executions.csv");
  EXPECT_EQ(table.Row(0)[0], "0");
  EXPECT_EQ(table.Row(table.RowCount() - 1)[0], "1");  // the failed executions leave no rows
}

struct BadConfig {
  std::string name;
  std::string config;
  std::string fragment;
};

void PrintTo(const BadConfig& c, std::ostream* os) {
  *os << c.name;
}

class SimulateBadConfig : public ::testing::TestWithParam<BadConfig> {};

TEST_P(SimulateBadConfig, OneLineNamingFileAndPathExitTwoNoFolder) {
  ScratchDir dir("simulate_bad");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("config.json", GetParam().config);
  const ProcessResult r = RunRepmon({"simulate", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("config.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().fragment), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".out.partial"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimulateBadConfig,
    ::testing::Values(
        BadConfig{"unknown_key", R"({"tasks": ["task.json"], "executoins": 3})",
                  "/executoins: unknown key"},
        BadConfig{"wrong_type", R"({"tasks": ["task.json"], "executions": "3"})",
                  "/executions: expected an integer"},
        BadConfig{"out_of_range",
                  R"({"tasks": ["task.json"], "plant": {"joints": [{"gear": {"ratio": -1}}, {}]}})",
                  "/plant/joints/0/gear"},
        BadConfig{"nested_unknown", R"({"tasks": ["task.json"], "integrator": {"rtol": 1e-3}})",
                  "/integrator/rtol: unknown key"},
        BadConfig{"zero_tolerance",
                  R"({"tasks": ["task.json"], "integrator": {"speed_tolerance": 0}})",
                  "/integrator/speed_tolerance: expected a value > 0"},
        BadConfig{"bad_mode", R"({"tasks": ["task.json"], "wear": {"mode": "sometimes"}})",
                  "/wear/mode"},
        BadConfig{"syntax", R"({"tasks": ["task.json"],)", "invalid JSON"},
        BadConfig{"no_tasks", R"({"executions": 2})", "/tasks"}),
    [](const ::testing::TestParamInfo<BadConfig>& case_info) { return case_info.param.name; });

TEST(SimulateCommand, BadTaskFileNamesTheTaskFile) {
  ScratchDir dir("simulate_bad_task");
  dir.Write("task.json", R"({"name": "x", "moves": [{"target": [0.1], "dwell": 0}]})");
  const auto config = dir.Write("config.json", R"({"tasks": ["task.json"]})");
  const ProcessResult r = RunRepmon({"simulate", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  // The task file, the line and column of the key, and its pointer.
  EXPECT_NE(r.err.find("task.json:1:26: /moves/0/target: expected 2 numbers"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace repmon::testing

namespace repmon::testing {
namespace {

TEST(FrictionCommand, WritesTheModelsCurves) {
  ScratchDir dir("friction");
  const ProcessResult r = RunRepmon({"friction", "--output", (dir / "f.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto table = experiments::ReadCsv(dir / "f.csv");
  ASSERT_EQ(table.header,
            (std::vector<std::string>{"speed", "wear", "temperature", "load", "friction"}));
  double fresh = 0.0, worn = 0.0;
  for (std::size_t k = 0; k < table.RowCount(); ++k) {
    const std::vector<std::string> row = table.Row(k);
    if (row[0] == "25" && row[2] == "30" && row[3] == "0.3") {
      if (row[1] == "0") fresh = std::stod(row[4]);
      if (row[1] == "35") worn = std::stod(row[4]);
    }
  }
  // DESIGN section 3: w = 35 adds 15 to 40 % at 25 rad/s.
  EXPECT_GT(worn / fresh, 1.15);
  EXPECT_LT(worn / fresh, 1.40);
}

}  // namespace
}  // namespace repmon::testing
