// repmon run on the quick variants of the six studies: the outputs each study writes, the
// fidelity checks that are stable at the quick sizes, determinism across thread counts, and
// strict configs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "process.hpp"
#include "test_paths.hpp"

namespace repmon::testing {
namespace {

std::string QuickConfig(const std::string& study) {
  return std::string(kSourceDir) + "/configs/quick/" + study + ".json";
}

nlohmann::json RunQuick(const ScratchDir& dir, const std::string& study,
                        const std::string& threads = "2") {
  const auto out = dir / study;
  const ProcessResult r =
      RunRepmon({"run", QuickConfig(study), "--out", out.string(), "--threads", threads});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"config.resolved.json", "summary.json", "timings.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << study << ": " << file;
  }
  bool has_csv = false, has_png = false;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    has_csv = has_csv || entry.path().extension() == ".csv";
    has_png = has_png || entry.path().extension() == ".png";
  }
  EXPECT_TRUE(has_csv) << study;
  EXPECT_TRUE(has_png) << study << ": figures from scripts/plot_study.py";
  return nlohmann::json::parse(ReadFile(out / "summary.json"));
}

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k)
      r[order[k]] = (static_cast<double>(i) + static_cast<double>(j)) / 2.0;
    i = j + 1;
  }
  return r;
}

double Spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const auto rx = Ranks(x), ry = Ranks(y);
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / static_cast<double>(rx.size());
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / static_cast<double>(ry.size());
  double c = 0, vx = 0, vy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    c += (rx[i] - mx) * (ry[i] - my);
    vx += (rx[i] - mx) * (rx[i] - mx);
    vy += (ry[i] - my) * (ry[i] - my);
  }
  return c / std::sqrt(vx * vy);
}

const std::string kTask =
    std::string("\"task\": \"") + kSourceDir + "/configs/tasks/pick-and-place.json\"";

TEST(RunCommand, WearTestDistanceRisesAndCusumGrowsOnlyOnceWearRises) {
  ScratchDir dir("run_wear");
  const auto s = RunQuick(dir, "wear-test");
  const auto wear = s["wear"].get<std::vector<double>>();
  const auto distance = s["distance_to_reference"].get<std::vector<double>>();
  const auto cusum = s["cusum"].get<std::vector<double>>();
  EXPECT_GE(Spearman(wear, distance), 0.9);
  EXPECT_NEAR(s["spearman_wear_distance"].get<double>(), Spearman(wear, distance), 1e-12);
  const std::size_t nominal = s["drift"]["nominal_increments"].get<std::size_t>() + 1;
  for (std::size_t j = 0; j < nominal; ++j) EXPECT_EQ(cusum[j], 0.0) << j;
  double after = 0.0;  // the quick config's Eq. 9 profile passes w = 10 just before jm = 9
  for (std::size_t j = nominal; j < cusum.size(); ++j)
    if (wear[j] >= 10.0) after = std::max(after, cusum[j]);
  EXPECT_GT(after, 0.0) << "the CUSUM should respond where the wear accelerates";
}

TEST(RunCommand, WearTestLinearRampReachesFinalWear) {
  ScratchDir dir("run_wear_ramp");
  const auto config = dir.Write("ramp.json", R"({"study": "wear-test", )" + kTask +
                                                 R"(, "executions": 8, "nominal_executions": 3,
      "final_wear": 20})");
  ASSERT_EQ(RunRepmon({"run", config.string(), "--out", (dir / "out").string(), "--no-figures"})
                .exit_code,
            0);
  const auto s = nlohmann::json::parse(ReadFile(dir / "out" / "summary.json"));
  const std::vector<double> expected = {0, 0, 0, 4, 8, 12, 16, 20};
  const auto wear = s["wear"].get<std::vector<double>>();
  ASSERT_EQ(wear.size(), expected.size());
  for (std::size_t j = 0; j < wear.size(); ++j) EXPECT_NEAR(wear[j], expected[j], 1e-12) << j;
}

TEST(RunCommand, MixedTasksEnvelopeRisesOnlyAfterTheTransition) {
  ScratchDir dir("run_mixed");
  const auto s = RunQuick(dir, "mixed-tasks");
  const auto low = s["envelope_min"].get<std::vector<double>>();
  const auto high = s["envelope_max"].get<std::vector<double>>();
  const double jm = 20.0;  // configs/quick/mixed-tasks.json
  // Near 0 before jm - 10 (at most a tenth of the peak after the transition), and every mix's
  // CUSUM above 0 at some index after jm.
  double before = 0.0, peak_after = 0.0, all_after = 0.0;
  for (std::size_t j = 1; j <= high.size(); ++j) {
    const double index = static_cast<double>(j);
    if (index < jm - 10.0) before = std::max(before, high[j - 1]);
    if (index >= jm) {
      peak_after = std::max(peak_after, high[j - 1]);
      all_after = std::max(all_after, low[j - 1]);
    }
  }
  EXPECT_GT(all_after, 0.0);
  EXPECT_LE(before, 0.1 * peak_after) << "before " << before << ", after " << peak_after;
  EXPECT_EQ(s["drift_per_task"].size(), 3u);
}

TEST(RunCommand, WeightsFitPeaksNearThePapersSpeed) {
  ScratchDir dir("run_weights");
  const auto s = RunQuick(dir, "weights");
  EXPECT_NEAR(s["peak_speed"].get<double>() / 24.869, 1.0, 0.3);
  EXPECT_NEAR(s["beta"].get<double>() / 4.55e-2, 1.0, 0.5);
  const double lo = s["half_max_band"][0], hi = s["half_max_band"][1];
  const double iou = std::max(0.0, std::min(hi, 56.967) - std::max(lo, 7.392)) /
                     (std::max(hi, 56.967) - std::min(lo, 7.392));
  EXPECT_GE(iou, 0.7);
  EXPECT_GT(s["alpha_stderr"].get<double>(), 0.0);
}

TEST(RunCommand, WeightingHelpsDetectionAgainstTemperature) {
  ScratchDir dir("run_pd_t");
  const auto s = RunQuick(dir, "pd-temperature");
  const auto dt = s["delta_t"].get<std::vector<double>>();
  double raw_drop = 1e9, weighted_drop = 1e9;
  for (std::size_t p = 0; p < dt.size(); ++p) {
    const double raw = s["pd_raw"][p]["pd"], weighted = s["pd_weighted"][p]["pd"];
    EXPECT_GE(weighted, raw) << "delta_t " << dt[p];
    if (dt[p] == 25.0) {
      EXPECT_GE(weighted, 0.9);
    }
    if (raw < 0.9) raw_drop = std::min(raw_drop, dt[p]);
    if (weighted < 0.9) weighted_drop = std::min(weighted_drop, dt[p]);
  }
  EXPECT_LT(raw_drop, weighted_drop);
}

TEST(RunCommand, WeightingHelpsDetectionOfSmallFaults) {
  ScratchDir dir("run_pd_w");
  const auto s = RunQuick(dir, "pd-wear");
  const auto wear = s["wear"].get<std::vector<double>>();
  for (std::size_t p = 0; p < wear.size(); ++p) {
    const double raw = s["pd_raw"][p]["pd"], weighted = s["pd_weighted"][p]["pd"];
    EXPECT_GE(weighted, raw) << "wc " << wear[p];
    if (wear[p] == 35.0) {
      EXPECT_GE(weighted, 0.9);
    }
  }
}

// Small configs of the detection studies on one seed, with the same temperature design (so that
// the studies plan the same executions) and 6 runs per class: what the bit-for-bit comparisons
// between studies need, at a size the sanitizer builds run in seconds.
std::string SmallDetectionConfig(const std::string& study) {
  const std::string head = "{\"study\": \"" + study + "\", \"seed\": 2012, " + kTask +
                           ", \"runs_per_class\": 6, \"temperature_low\": 30, ";
  if (study == "pd-temperature") return head + R"("delta_t": [0, 25], "fault_wear": 35})";
  const std::string designs = R"("over_temperature": {"delta_t": [0, 25], "fault_wear": 35},
      "over_wear": {"fault_wear": [35], "delta_t": 25})";
  if (study == "benchmark") return head + designs + "}";
  return head + designs + R"(, "grid_size_2d": 64, "isolation": {"runs_per_class": 4}})";
}

nlohmann::json RunSmall(const ScratchDir& dir, const std::string& study,
                        const std::string& threads = "2") {
  const auto config = dir.Write(study + ".json", SmallDetectionConfig(study));
  const auto out = dir / (study + "-" + threads);
  const ProcessResult r = RunRepmon(
      {"run", config.string(), "--out", out.string(), "--threads", threads, "--no-figures"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(ReadFile(out / "summary.json"));
}

// `ours` (a list of {pd, auc}) equals `theirs` bit for bit.
void ExpectSamePerformance(const nlohmann::json& ours, const nlohmann::json& theirs,
                           const std::string& what) {
  ASSERT_EQ(ours.size(), theirs.size()) << what;
  for (std::size_t p = 0; p < ours.size(); ++p) {
    EXPECT_EQ(ours[p]["pd"].get<double>(), theirs[p]["pd"].get<double>()) << what << " " << p;
    EXPECT_EQ(ours[p]["auc"].get<double>(), theirs[p]["auc"].get<double>()) << what << " " << p;
  }
}

// The multivariate study plans the temperature design's executions as pd-temperature does (the
// same indices, seeds and pilot), so its 1-D columns are pd-temperature's to the bit: a check of
// everything but the 2-D signals.
TEST(RunCommand, MultivariateOneDimensionalSignalsArePdTemperatures) {
  ScratchDir dir("run_mv");
  const auto mv = RunSmall(dir, "multivariate");
  const auto pd = RunSmall(dir, "pd-temperature");
  const auto& design = mv["over_temperature"];
  ASSERT_EQ(design["delta_t"], pd["delta_t"]);
  for (const char* signal : {"raw", "weighted"}) {
    ExpectSamePerformance(design[std::string("pd_") + signal], pd[std::string("pd_") + signal],
                          signal);
  }
  // Without a temperature spread the torque signals see the wear (Pd near 1 at delta_t = 0; the
  // two joints' density is the weakest signal, 0.84 at the full size), and each isolation rule
  // accounts for every worn run once.
  for (const char* signal : {"pd_raw", "pd_weighted", "pd_torque_speed"}) {
    EXPECT_GE(design[signal][0]["pd"].get<double>(), 0.9) << signal;
  }
  const long runs = mv["isolation"]["runs_per_class"];
  for (const char* rule : {"marginal_rule", "nearest_class_rule"}) {
    for (const auto& row : mv["isolation"][rule]["confusion"]) {
      EXPECT_EQ(row[0].get<long>() + row[1].get<long>() + row[2].get<long>(), runs) << rule;
    }
  }
}

// The benchmark plans its executions as pd-temperature does too: its Hellinger detectors are the
// paper's, to the bit; every detector is scored at every point and ranked.
TEST(RunCommand, BenchmarkHellingerDetectorsArePdTemperatures) {
  ScratchDir dir("run_bench");
  const auto bench = RunSmall(dir, "benchmark");
  const auto pd = RunSmall(dir, "pd-temperature");
  const auto& design = bench["over_temperature"];
  for (const char* signal : {"raw", "weighted"}) {
    ExpectSamePerformance(design["detectors"][std::string("hellinger_") + signal],
                          pd[std::string("pd_") + signal], signal);
  }
  EXPECT_EQ(bench["families"].size(), 26u);
  for (const char* name : {"over_temperature", "over_wear"}) {
    const auto& d = bench[name];
    EXPECT_EQ(d["ranking"].size(), d["detectors"].size()) << name;
    for (const auto& [detector, points] : d["detectors"].items()) {
      ASSERT_EQ(points.size(),
                d[name == std::string("over_wear") ? "fault_wear" : "delta_t"].size());
      for (const auto& p : points) {
        EXPECT_GE(p["auc"].get<double>(), 0.0) << detector;
        EXPECT_LE(p["auc"].get<double>(), 1.0) << detector;
      }
    }
  }
}

// A small alarms study: one sequence of 60 executions, faults from execution 20 on at most, 15
// executions after each onset, thresholds for an ARL of 20 (so that there are false alarms to
// check). One target and a chain of 100 states: each threshold design solves the chain about
// ten times, and at the default 400 states the sanitizer builds take seconds per design.
nlohmann::json RunSmallAlarms(const ScratchDir& dir, const std::string& fault_sizes,
                              const std::string& threads = "2") {
  const auto config = dir.Write("alarms.json", "{\"study\": \"alarms\", \"seed\": 7, " + kTask +
                                                   R"(, "sequences": 1, "executions": 60,
      "commissioning": 10, "speed_bins": 4, "earliest_onset": 20, "horizon": 15, "arl": [20], "arl_states": 100,
      "fault_profile": {"jm": 5}, "fault_sizes": )" +
                                                   fault_sizes + "}");
  const auto out = dir / ("alarms-" + threads);
  const ProcessResult r = RunRepmon(
      {"run", config.string(), "--out", out.string(), "--threads", threads, "--no-figures"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(ReadFile(out / "summary.json"));
}

/// The rows of a CSV file after its header, each split at its commas.
std::vector<std::vector<std::string>> CsvRows(const std::filesystem::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(ReadFile(path));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> cells(1);
    for (const char ch : line) {
      if (ch == ',') {
        cells.emplace_back();
      } else {
        cells.back() += ch;
      }
    }
    rows.push_back(cells);
  }
  return rows;
}

// A fault of size 0 leaves a fault run's executions those of the fault-free sequence (the same
// seeds and temperatures), so each run's delay on each joint is the time from its onset to the
// sequence's next false alarm on that joint, or none within the horizon, at the designed and at
// the calibrated thresholds: a check of the runs' construction, the CUSUM's state at the onset
// and the bookkeeping of both tables. The calibration gives at most one false alarm per target's
// worth of executions.
TEST(RunCommand, AlarmsOfAFaultOfSizeZeroAreTheFaultFreeSequences) {
  ScratchDir dir("run_alarms");
  const auto s = RunSmallAlarms(dir, "[0]");
  std::map<std::string, std::vector<long>> false_alarms;  // monitor,arl,thresholds,joint -> j
  for (const auto& row : CsvRows(dir / "alarms-2" / "false_alarms.csv")) {
    false_alarms[row[0] + ',' + row[1] + ',' + row[2] + ',' + row[3]].push_back(std::stol(row[5]));
  }
  const auto runs = CsvRows(dir / "alarms-2" / "runs.csv");
  ASSERT_EQ(runs.size(), 8u * 2u * 2u);  // monitors x shapes x thresholds
  long checked_alarms = 0;
  for (const auto& row : runs) {
    const long onset = std::stol(row[4]);
    for (const int joint : {1, 2}) {
      const auto& alarms =
          false_alarms[row[5] + ',' + row[8] + ',' + row[9] + ',' + std::to_string(joint)];
      const auto next = std::lower_bound(alarms.begin(), alarms.end(), onset);
      const std::string expected =
          next != alarms.end() && *next < onset + 15 ? std::to_string(*next - onset) : "";
      EXPECT_EQ(row[static_cast<std::size_t>(9 + joint)], expected)
          << row[5] << " joint " << joint << " arl " << row[8] << " " << row[9];
      checked_alarms += !expected.empty();
    }
  }
  EXPECT_GT(checked_alarms, 0);  // the check saw alarms, not only their absence
  for (const auto& [name, monitor] : s["monitors"].items()) {
    for (const auto& at : monitor["arl"]) {
      const double target = at["arl_target"];
      for (const char* kind : {"designed", "calibrated"}) {
        EXPECT_EQ(at[kind]["in_control"]["steps"].get<long>(), 2 * (60 - 10)) << name;
        long counted = 0;
        for (const auto& [joint, row] : at[kind]["isolation"].items()) {
          for (const auto& [answer, count] : row.items()) counted += count.get<long>();
        }
        EXPECT_EQ(counted, 2) << name;  // each of the two runs named once
      }
      for (const char* joint : {"in_control_joint_1", "in_control_joint_2"}) {
        EXPECT_LE(at["calibrated"][joint]["false_alarms"].get<double>() * target, 50.0) << name;
      }
    }
  }
}

// The in-control study warns, once and before it runs, when the held-out executions give a
// window's CARL fewer than 100 run lengths at the largest target: (sequences - 1) x (executions -
// settle - 1) held-out steps over the target. 1 x 159 steps at ARL 2 is 79 run lengths; at 1 x 209
// steps, 104, and no warning.
TEST(RunCommand, InControlWarnsWhenItsCarlsRestOnFewRunLengths) {
  ScratchDir dir("run_in_control");
  auto config = [&](long executions) {
    return "{\"study\": \"in-control\", " + kTask +
           ", \"sequences\": 2, \"settle\": 90, \"commissioning\": 40, "
           "\"long_commissioning\": 0, \"windows\": 1, \"arl\": [2], \"arl_guarantee\": 0, "
           "\"design_paths\": 200, \"executions\": " +
           std::to_string(executions) + "}";
  };
  const std::string warning = "rests on about ";
  const ProcessResult coarse = RunRepmon({"run", dir.Write("coarse.json", config(250)).string(),
                                          "--out", (dir / "coarse").string(), "--no-figures"});
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  EXPECT_NE(coarse.err.find("warning: a window's CARL at ARL 2 rests on about 79 run lengths"),
            std::string::npos)
      << coarse.err;
  EXPECT_EQ(coarse.err.find(warning), coarse.err.rfind(warning)) << "one line: " << coarse.err;
  const ProcessResult enough = RunRepmon({"run", dir.Write("enough.json", config(300)).string(),
                                          "--out", (dir / "enough").string(), "--no-figures"});
  ASSERT_EQ(enough.exit_code, 0) << enough.err;
  EXPECT_EQ(enough.err.find(warning), std::string::npos) << enough.err;
}

// Each study's summary and every CSV table are the same bytes on one and on two threads. One test
// per study, so that ctest spreads them over the cores (under the sanitizers they are slow).
void ExpectSameOutputs(const std::filesystem::path& one, const std::filesystem::path& two,
                       const std::string& study) {
  EXPECT_EQ(ReadFile(one / "summary.json"), ReadFile(two / "summary.json")) << study;
  for (const auto& entry : std::filesystem::directory_iterator(one)) {
    if (entry.path().extension() != ".csv") continue;
    EXPECT_EQ(ReadFile(entry.path()), ReadFile(two / entry.path().filename()))
        << study << ": " << entry.path().filename();
  }
}

class SameOnOneAndTwoThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(SameOnOneAndTwoThreads, SummaryAndTables) {
  const std::string study = GetParam();
  ScratchDir dir("run_threads_" + study);
  if (study == "weights" || study == "wear-test") {
    for (const std::string threads : {"1", "2"}) {
      ASSERT_EQ(
          RunRepmon({"run", QuickConfig(study), "--out", (dir / (study + "-" + threads)).string(),
                     "--threads", threads, "--no-figures"})
              .exit_code,
          0);
    }
  } else if (study == "alarms") {
    RunSmallAlarms(dir, "[50]", "1");
    RunSmallAlarms(dir, "[50]", "2");
  } else {
    RunSmall(dir, study, "1");
    RunSmall(dir, study, "2");
  }
  ExpectSameOutputs(dir / (study + "-1"), dir / (study + "-2"), study);
}

INSTANTIATE_TEST_SUITE_P(Studies, SameOnOneAndTwoThreads,
                         ::testing::Values("weights", "wear-test", "multivariate", "benchmark",
                                           "alarms"),
                         [](const ::testing::TestParamInfo<std::string>& case_info) {
                           std::string name = case_info.param;
                           std::erase(name, '-');
                           return name;
                         });

struct BadStudy {
  std::string name;
  std::string config;
  std::string fragment;
};

void PrintTo(const BadStudy& c, std::ostream* os) {
  *os << c.name;
}

class RunBadConfig : public ::testing::TestWithParam<BadStudy> {};

TEST_P(RunBadConfig, OneLineNamingFileAndPathExitTwoNoFolder) {
  ScratchDir dir("run_bad");
  const auto config = dir.Write("study.json", GetParam().config);
  const ProcessResult r = RunRepmon({"run", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("study.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().fragment), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u) << "only the config itself";
}

// A solver that fails on a valid config is not bad input: exit 4, the execution and CVODE's flag
// named, nothing written.
TEST(RunCommand, SolverFailureIsItsOwnKindOfError) {
  ScratchDir dir("run_solver");
  const auto config =
      dir.Write("study.json", "{\"study\": \"weights\", " + kTask +
                                  ", \"runs_per_class\": 2, \"simulation\": {\"integrator\": "
                                  "{\"method\": \"adams\", \"max_steps\": 1}}}");
  const ProcessResult r = RunRepmon({"run", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("failed: CVODE failed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// The program draws the figures; without a usable Python it says so and the results stand.
TEST(RunCommand, FiguresAreSkippedWithAClearLineWhenPythonIsMissing) {
  ScratchDir dir("run_no_python");
  ::setenv("REPMON_PYTHON", "/nonexistent/python3", 1);
  const ProcessResult r =
      RunRepmon({"run", QuickConfig("weights"), "--out", (dir / "out").string(), "--threads", "2"});
  ::unsetenv("REPMON_PYTHON");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("figures skipped: no Python at /nonexistent/python3"), std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "weights_by_speed.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "fig5_weights.png"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RunBadConfig,
    ::testing::Values(
        BadStudy{"unknown_key",
                 "{\"study\": \"pd-temperature\", " + kTask + ", \"run_per_class\": 5}",
                 "/run_per_class: unknown key"},
        BadStudy{"wrong_type",
                 "{\"study\": \"weights\", " + kTask + ", \"runs_per_class\": \"many\"}",
                 "/runs_per_class: expected an integer"},
        BadStudy{"pf_out_of_range", "{\"study\": \"pd-wear\", " + kTask + ", \"pf\": 1.5}",
                 "/pf: expected a probability in (0, 1)"},
        BadStudy{"too_few_runs",
                 "{\"study\": \"pd-temperature\", " + kTask + ", \"runs_per_class\": 1}",
                 "/runs_per_class: expected at least 2"},
        BadStudy{"negative_delta_t",
                 "{\"study\": \"pd-temperature\", " + kTask + ", \"delta_t\": [0, -5]}",
                 "/delta_t: expected values >= 0"},
        BadStudy{"unknown_study", "{\"study\": \"pd-pressure\"}", "/study: expected wear-test"},
        BadStudy{
            "two_wear_shapes",
            "{\"study\": \"wear-test\", " + kTask + ", \"final_wear\": 20, \"wear_profile\": {}}",
            "/final_wear: give either final_wear"},
        BadStudy{"nested_unknown",
                 "{\"study\": \"weights\", " + kTask +
                     ", \"simulation\": {\"integrator\": {\"rtol\": 1}}}",
                 "/simulation/integrator/rtol: unknown key"}),
    [](const ::testing::TestParamInfo<BadStudy>& case_info) { return case_info.param.name; });

}  // namespace
}  // namespace repmon::testing
