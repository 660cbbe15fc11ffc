// repmon run on configs with a "sweep" section: the plan, replaying one case, resuming after
// SIGKILL, stopping on SIGTERM, failure isolation and strict sweep sections.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "repmon/experiments/sim_config.hpp"

namespace repmon::testing {
namespace {

// A few milliseconds of simulation per execution; a pd-temperature case with 3 runs per class is
// 7 executions (6 planned and the pilot).
const char* kShortTask = R"({"name": "short", "start": [0.2, -0.3], "initial_dwell": 0.1,
  "moves": [{"target": [0.9, -1.0], "dwell": 0.2}, {"target": [0.2, -0.3], "dwell": 0.1}]})";

std::string SweepConfig(const std::string& sweep, const std::string& extra = "") {
  return R"({"study": "pd-temperature", "task": "task.json", "runs_per_class": 3, "delta_t": [25])" +
         extra + R"(, "sweep": )" + sweep + "}";
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

int CompleteRecords(const std::filesystem::path& journal) {
  const std::string text = ReadFile(journal);
  int count = 0;
  for (char c : text) count += c == '\n';
  return count;
}

// Waits (up to two minutes) until the journal holds at least `records` complete records. It
// looks every 10 ms: a short case takes about as long, and a test that kills the sweep wants to
// do so soon after the records it waited for.
bool WaitForRecords(const std::filesystem::path& journal, int records) {
  for (int i = 0; i < 12000; ++i) {
    if (std::filesystem::exists(journal) && CompleteRecords(journal) >= records) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

const char* kGrid2x3 = R"({"parameters": [
    {"path": "/fault_wear", "values": [10, 40]},
    {"path": "/density/bandwidth", "values": ["normal", "silverman", "scott"]}]})";

TEST(SweepCommand, TwoByThreeGridPlansSixCasesAndCaseKReplaysItsRow) {
  ScratchDir dir("sweep_grid");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("sweep.json", SweepConfig(kGrid2x3));

  const ProcessResult plan = RunRepmon({"run", config.string(), "--list-cases"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto planned = Lines(plan.out);
  ASSERT_EQ(planned.size(), 7u);
  EXPECT_EQ(planned[0], "case,fault_wear,density.bandwidth,seed");
  const std::vector<std::string> wear = {"10", "10", "10", "40", "40", "40"};
  const std::vector<std::string> bandwidth = {"normal", "silverman", "scott"};
  for (int k = 0; k < 6; ++k) {
    const auto cells = Cells(planned[static_cast<std::size_t>(k + 1)]);
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells[0], std::to_string(k));
    EXPECT_EQ(cells[1], wear[static_cast<std::size_t>(k)]);  // first parameter slowest
    EXPECT_EQ(cells[2], bandwidth[static_cast<std::size_t>(k % 3)]);
    EXPECT_EQ(cells[3], std::to_string(experiments::ExecutionSeed(2012, k)));  // (master, case)
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "results")) << "--list-cases writes nothing";

  const auto out = dir / "out";
  const ProcessResult full =
      RunRepmon({"run", config.string(), "--out", out.string(), "--threads", "2"});
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto rows = Lines(ReadFile(out / "cases.csv"));
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0],
            "case,fault_wear,density.bandwidth,seed,status,pd_raw,pd_weighted,auc_raw,auc_weighted,"
            "message");
  for (int k = 0; k < 6; ++k) {
    const auto& row = rows[static_cast<std::size_t>(k + 1)];
    EXPECT_EQ(row.rfind(planned[static_cast<std::size_t>(k + 1)] + ",ok,", 0), 0u) << row;
    // Each case's folder holds a complete config that reproduces it on its own.
    const auto resolved =
        nlohmann::json::parse(ReadFile(out / "cases" / std::to_string(k) / "config.resolved.json"));
    EXPECT_EQ(std::to_string(resolved["seed"].get<std::uint64_t>()), Cells(row)[3]);
    EXPECT_EQ(resolved["density"]["bandwidth"], bandwidth[static_cast<std::size_t>(k % 3)]);
  }
  const auto summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary["cases"], 6);
  EXPECT_EQ(summary["failed"], 0);

  const auto replay = dir / "case4";
  const ProcessResult one =
      RunRepmon({"run", config.string(), "--case", "4", "--out", replay.string()});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto replayed = Lines(ReadFile(replay / "cases.csv"));
  ASSERT_EQ(replayed.size(), 2u);
  EXPECT_EQ(replayed[0], rows[0]);
  EXPECT_EQ(replayed[1], rows[5]);
  EXPECT_EQ(ReadFile(replay / "summary.json"), ReadFile(out / "cases" / "4" / "summary.json"));

  EXPECT_TRUE(std::filesystem::exists(out / "sweep.png")) << "figure from scripts/plot_sweep.py";

  // One thread gives the same bytes as two.
  const auto serial = dir / "serial";
  ASSERT_EQ(RunRepmon({"run", config.string(), "--out", serial.string(), "--threads", "1",
                       "--no-figures"})
                .exit_code,
            0);
  EXPECT_FALSE(std::filesystem::exists(serial / "sweep.png"));
  EXPECT_EQ(ReadFile(serial / "cases.csv"), ReadFile(out / "cases.csv"));
  EXPECT_EQ(ReadFile(serial / "summary.json"), ReadFile(out / "summary.json"));
}

const char* kTenCases =
    R"({"parameters": [{"path": "/fault_wear", "range": {"start": 5, "stop": 50, "count": 10}}]})";

TEST(SweepCommand, ASweptSeedIsItsOwnSeedColumn) {
  ScratchDir dir("sweep_seed_column");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write(
      "sweep.json",
      SweepConfig(
          R"({"parameters": [{"path": "/seed", "range": {"start": 7, "stop": 9, "count": 3}}]})"));
  const ProcessResult plan = RunRepmon({"run", config.string(), "--list-cases"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_EQ(plan.out, "case,seed\n0,7\n1,8\n2,9\n");
}

// The studies beyond the paper tabulate their key figures too: each detector's mean Pd and AUC
// per design (benchmark), each signal's Pd per point and the isolation accuracies (multivariate),
// each monitor's false-alarm rate, detected share, median delay and isolation (alarms). One test
// per study, so that ctest spreads them over the cores.
struct StudyFigures {
  std::string study;
  std::string config;
  std::vector<std::string> columns;
};

void PrintTo(const StudyFigures& s, std::ostream* os) {
  *os << s.study;
}

class KeyFiguresAsColumns : public ::testing::TestWithParam<StudyFigures> {};

TEST_P(KeyFiguresAsColumns, OfStudiesBeyondThePaper) {
  ScratchDir dir("sweep_new_studies_" + GetParam().study);
  dir.Write("task.json", kShortTask);
  const auto path = dir.Write("sweep.json", GetParam().config);
  const auto out = dir / "out";
  const ProcessResult r =
      RunRepmon({"run", path.string(), "--out", out.string(), "--threads", "2", "--no-figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(ReadFile(out / "cases.csv"));
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> header = Cells(lines[0]);
  for (const std::string& column : GetParam().columns) {
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  }
  EXPECT_EQ(Cells(lines[1])[2], "ok");
}

const std::string kTwoSeeds = R"("sweep": {"parameters": [{"path": "/seed", "values": [1, 2]}]})";
const std::string kSmallDesigns =
    R"("task": "task.json", "runs_per_class": 3, "over_temperature": {"delta_t": [0]},
       "over_wear": {"fault_wear": [35]}, )" +
    kTwoSeeds;

INSTANTIATE_TEST_SUITE_P(
    Studies, KeyFiguresAsColumns,
    ::testing::Values(
        StudyFigures{"benchmark",
                     R"({"study": "benchmark", )" + kSmallDesigns + "}",
                     {"mean_pd_hellinger_weighted@temperature", "mean_auc_friction_fit@wear",
                      "mean_pd_sample_energy_raw@wear"}},
        StudyFigures{
            "multivariate",
            R"({"study": "multivariate", "isolation": {"runs_per_class": 3}, )" + kSmallDesigns +
                "}",
            {"pd_torque_speed@dt=0", "pd_two_joints@wc=35", "isolation_accuracy_nearest_class"}},
        StudyFigures{"alarms",
                     R"({"study": "alarms", "task": "task.json", "sequences": 1, "executions": 40,
                         "commissioning": 8, "speed_bins": 3, "earliest_onset": 15,
                         "horizon": 10, "fault_sizes": [50], "arl": [20], "arl_states": 100, )" +
                         kTwoSeeds + "}",
                     {"false_alarms_per_1000_hellinger_weighted_consecutive@20",
                      "median_delay_speed_binned_mean_reference_step@20",
                      "detected_hellinger_raw_consecutive_profile_calibrated@20",
                      "isolated_tv_weighted_reference_calibrated@20"}}),
    [](const ::testing::TestParamInfo<StudyFigures>& case_info) { return case_info.param.study; });

// Ten cases of which the last seven are slow (201 executions each, a few tenths of a second
// here): a sweep killed once three cases are journalled has seconds of work left, so even a much
// faster machine cannot finish it between the journal's poll and the kill.
const char* kTenCasesSlowAfterThree =
    R"({"parameters": [{"path": "/runs_per_class", "values": [3, 3, 3, 100, 100, 100, 100, 100, 100, 100]}]})";

TEST(SweepCommand, KilledSweepResumesToTheSameResultsWithoutRecomputingFinishedCases) {
  ScratchDir dir("sweep_kill");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("sweep.json", SweepConfig(kTenCasesSlowAfterThree));
  const auto reference = dir / "reference";
  ASSERT_EQ(
      RunRepmon({"run", config.string(), "--out", reference.string(), "--threads", "1"}).exit_code,
      0);
  const auto timing_rows = Lines(ReadFile(reference / "timings.csv"));
  ASSERT_EQ(timing_rows.size(), 11u);

  const auto out = dir / "out";
  const auto journal = dir / ".out.partial" / "cases.journal";
  {
    StartedProcess run(RepmonProgram(),
                       {"run", config.string(), "--out", out.string(), "--threads", "1"});
    ASSERT_TRUE(WaitForRecords(journal, 3));
    run.Signal(SIGKILL);
    EXPECT_EQ(run.Wait().exit_code, 128 + SIGKILL);
  }
  ASSERT_FALSE(std::filesystem::exists(out)) << "a killed sweep leaves no results folder";
  const int kept = CompleteRecords(journal);
  ASSERT_GE(kept, 3);
  ASSERT_LT(kept, 10) << "the sweep finished before it was killed; make its cases slower";
  // A torn record, as a kill in the middle of a write leaves it, is cut off and its case rerun.
  { std::ofstream(journal, std::ios::app) << R"({"case":9,"seed":1,"sta)"; }

  const ProcessResult resumed =
      RunRepmon({"run", config.string(), "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("torn"), std::string::npos) << resumed.err;
  EXPECT_EQ(ReadFile(out / "cases.csv"), ReadFile(reference / "cases.csv"));
  EXPECT_EQ(ReadFile(out / "summary.json"), ReadFile(reference / "summary.json"));
  // Only the unfinished cases ran again: their executions, counted by the runner, add up to
  // what the reference run spent on those same cases.
  const auto timings = nlohmann::json::parse(ReadFile(out / "timings.json"));
  EXPECT_EQ(timings["cases_resumed"], kept);
  EXPECT_EQ(timings["cases_run"], 10 - kept);
  // One thread runs the cases in order, so the first `kept` cases are the finished ones.
  long expected_executions = 0;
  for (std::size_t k = 1 + static_cast<std::size_t>(kept); k < timing_rows.size(); ++k) {
    expected_executions += std::stol(Cells(timing_rows[k])[2]);
  }
  EXPECT_EQ(timings["executions"].get<long>(), expected_executions);
  EXPECT_FALSE(std::filesystem::exists(dir / ".out.partial"));
}

// The largest file a reference run wrote for each case, in case order.
std::vector<std::uintmax_t> LargestFilePerCase(const std::filesystem::path& cases, int count) {
  std::vector<std::uintmax_t> largest(static_cast<std::size_t>(count), 0);
  for (int k = 0; k < count; ++k) {
    for (const auto& entry :
         std::filesystem::recursive_directory_iterator(cases / std::to_string(k))) {
      if (entry.is_regular_file()) {
        largest[static_cast<std::size_t>(k)] =
            std::max(largest[static_cast<std::size_t>(k)], entry.file_size());
      }
    }
  }
  return largest;
}

// A write that fails mid-sweep (a file-size limit stands in for a full disk: the first case
// with a file larger than every earlier case's cannot be written) stops the sweep with exit 5 and
// the system's reason; the finished cases stay journalled, and the same command run again with
// room to write resumes them to the results of an undisturbed run.
TEST(SweepCommand, AFailedWriteStopsTheSweepWhichResumesWhenThereIsRoom) {
  ScratchDir dir("sweep_full_disk");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("sweep.json", SweepConfig(kTenCases));
  const auto reference = dir / "reference";
  const std::vector<std::string> common = {"--threads", "1", "--no-figures"};
  std::vector<std::string> args = {"run", config.string(), "--out", reference.string()};
  args.insert(args.end(), common.begin(), common.end());
  ASSERT_EQ(RunRepmon(args).exit_code, 0);
  const std::vector<std::uintmax_t> largest = LargestFilePerCase(reference / "cases", 10);
  int failing = 1;  // one thread runs the cases in order
  std::uintmax_t limit = largest[0];
  while (failing < 10 && largest[static_cast<std::size_t>(failing)] <= limit) {
    limit = std::max(limit, largest[static_cast<std::size_t>(failing++)]);
  }
  ASSERT_LT(failing, 10) << "no case writes a larger file than the ones before it";

  const auto out = dir / "out";
  args = {"run", config.string(), "--out", out.string()};
  args.insert(args.end(), common.begin(), common.end());
  const ProcessResult stopped = RunRepmonWithFileSizeLimit(args, limit);
  EXPECT_EQ(stopped.exit_code, 5) << stopped.err;
  EXPECT_NE(stopped.err.find("File too large"), std::string::npos) << stopped.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(CompleteRecords(dir / ".out.partial" / "cases.journal"), failing);

  const ProcessResult resumed = RunRepmon(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadFile(out / "cases.csv"), ReadFile(reference / "cases.csv"));
  EXPECT_EQ(ReadFile(out / "summary.json"), ReadFile(reference / "summary.json"));
  EXPECT_EQ(nlohmann::json::parse(ReadFile(out / "timings.json"))["cases_resumed"], failing);
}

TEST(SweepCommand, SigtermStopsTheSweepKeepingFinishedCases) {
  ScratchDir dir("sweep_term");
  dir.Write("task.json", kShortTask);
  // Forty cases of 61-139 executions: seconds of work on two threads.
  const std::string sweep =
      R"({"parameters": [{"path": "/runs_per_class", "range": {"start": 30, "stop": 69, "count": 40}}]})";
  const auto config = dir.Write("sweep.json", SweepConfig(sweep));
  const auto out = dir / "out";
  const auto journal = dir / ".out.partial" / "cases.journal";
  StartedProcess run(RepmonProgram(),
                     {"run", config.string(), "--out", out.string(), "--threads", "2"});
  ASSERT_TRUE(WaitForRecords(journal, 2));
  run.Signal(SIGTERM);
  const ProcessResult stopped = run.Wait();
  // Forty cases take far longer than it takes to get here: an exit of 143 means it stopped early.
  EXPECT_EQ(stopped.exit_code, 128 + SIGTERM) << stopped.err;
  EXPECT_NE(stopped.err.find("run the same command again"), std::string::npos) << stopped.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const int kept = CompleteRecords(journal);
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, 40);

  // The unfinished folder belongs to this config: another one may not resume it.
  const auto other = dir.Write("other.json", SweepConfig(sweep, R"(, "pf": 0.05)"));
  const ProcessResult refused = RunRepmon({"run", other.string(), "--out", out.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("different config"), std::string::npos) << refused.err;
}

TEST(SweepCommand, FailingCasesAreRecordedAndTheOthersComplete) {
  ScratchDir dir("sweep_fail");
  dir.Write("task.json", kShortTask);
  // An absurd wear gain makes the worn executions too stiff for CVODE (see SimulateCommand).
  const auto config = dir.Write(
      "sweep.json",
      SweepConfig(
          R"({"parameters": [{"path": "/simulation/plant/joints/0/friction/wear_gain", "values": [0.09, 1e6, 0.05]}]})",
          R"(, "simulation": {"plant": {"joints": [{}, {}]}, "integrator": {"method": "adams"}})"));
  const auto out = dir / "out";
  const ProcessResult r = RunRepmon({"run", config.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto rows = Lines(ReadFile(out / "cases.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(Cells(rows[1])[3], "ok");
  EXPECT_EQ(Cells(rows[2])[3], "failed");
  EXPECT_NE(rows[2].find("CV_TOO_MUCH_WORK"), std::string::npos) << rows[2];
  EXPECT_EQ(Cells(rows[3])[3], "ok");
  EXPECT_NE(Cells(rows[3])[4], "") << "the cases after a failure still have their figures";
  const auto summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_EQ(summary["succeeded"], 2);
  EXPECT_EQ(summary["failures"][0]["case"], 1);
  EXPECT_TRUE(std::filesystem::exists(out / "cases" / "0" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(out / "cases" / "1"));
}

TEST(SweepCommand, CaseFlagsNeedASweepAndACaseOfIt) {
  ScratchDir dir("sweep_flags");
  dir.Write("task.json", kShortTask);
  const auto plain = dir.Write("plain.json", R"({"study": "pd-temperature", "task": "task.json"})");
  const ProcessResult no_sweep = RunRepmon({"run", plain.string(), "--case", "0"});
  EXPECT_EQ(no_sweep.exit_code, 2);
  EXPECT_NE(no_sweep.err.find("need a config with a \"sweep\" section"), std::string::npos)
      << no_sweep.err;
  const auto config = dir.Write("sweep.json", SweepConfig(kGrid2x3));
  const ProcessResult beyond = RunRepmon({"run", config.string(), "--case", "6"});
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("--case: expected a case in [0, 5], found 6"), std::string::npos)
      << beyond.err;
  EXPECT_EQ(RunRepmon({"run", config.string(), "--case", "-1"}).exit_code, 2);
}

struct BadSweep {
  std::string name;
  std::string config;
  std::string message;  ///< part of the one error line
};
void PrintTo(const BadSweep& bad, std::ostream* os) {
  *os << bad.name;
}

class BadSweepConfig : public ::testing::TestWithParam<BadSweep> {};

TEST_P(BadSweepConfig, IsRejectedBeforeAnythingRuns) {
  ScratchDir dir("sweep_bad");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("sweep.json", GetParam().config);
  const auto out = dir / "out";
  const ProcessResult r = RunRepmon({"run", config.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("sweep.json: " + GetParam().message), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / ".out.partial"));
}

INSTANTIATE_TEST_SUITE_P(
    SweepCommand, BadSweepConfig,
    ::testing::Values(
        BadSweep{"unknown_key",
                 SweepConfig(R"({"parameters": [{"path": "/pf", "values": [0.01]}], "grid": 1})"),
                 "/sweep/grid: unknown key"},
        BadSweep{"no_parameters", SweepConfig(R"({"parameters": []})"),
                 "/sweep/parameters: expected at least one"},
        BadSweep{"empty_values", SweepConfig(R"({"parameters": [{"path": "/pf", "values": []}]})"),
                 "/sweep/parameters/0/values: expected a non-empty array"},
        BadSweep{
            "values_and_range",
            SweepConfig(
                R"({"parameters": [{"path": "/pf", "values": [0.1], "range": {"start": 0, "stop": 1}}]})"),
            "/sweep/parameters/0/values: give either"},
        BadSweep{"not_a_pointer",
                 SweepConfig(R"({"parameters": [{"path": "pf", "values": [0.1]}]})"),
                 "/sweep/parameters/0/path: expected a JSON pointer"},
        BadSweep{"study_swept",
                 SweepConfig(R"({"parameters": [{"path": "/study", "values": ["weights"]}]})"),
                 "/sweep/parameters/0/path: '/study' cannot be swept"},
        BadSweep{
            "swept_twice",
            SweepConfig(
                R"({"parameters": [{"path": "/pf", "values": [0.1]}, {"path": "/pf", "values": [0.2]}]})"),
            "/sweep/parameters/1/path: '/pf' is swept twice"},
        // Found by config_fuzz: a path inside another swept path.
        BadSweep{
            "nested_paths",
            SweepConfig(
                R"({"parameters": [{"path": "/a", "values": [1]}, {"path": "/a/b", "values": [2]}]})"),
            "/sweep/parameters/1/path: '/a/b' lies inside the swept '/a'"},
        // Found by config_fuzz: an index below a missing level would create a huge array.
        BadSweep{
            "index_creates_array",
            SweepConfig(R"({"parameters": [{"path": "/simulation/6666666/x", "values": [1]}]})"),
            "/sweep/parameters/0/path: '/simulation/6666666/x' would create an array"},
        BadSweep{"index_beyond_array",
                 SweepConfig(R"({"parameters": [{"path": "/delta_t/5", "values": [1]}]})"),
                 "/sweep/parameters/0/path: '/delta_t/5' names an array element the config does "
                 "not have"},
        BadSweep{"unknown_swept_key",
                 SweepConfig(R"({"parameters": [{"path": "/nosuch", "values": [1]}]})"),
                 "/nosuch: unknown key (in sweep case 0: /nosuch=1)"},
        BadSweep{"one_bad_case",
                 SweepConfig(R"({"parameters": [{"path": "/pf", "values": [0.01, 1.5]}]})"),
                 "/pf: expected a probability in (0, 1) (in sweep case 1: /pf=1.5)"}),
    [](const auto& test) { return test.param.name; });

}  // namespace
}  // namespace repmon::testing
