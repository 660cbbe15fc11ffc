// One row per class of bad input, through the program as a user meets it: the exit code, one
// line on stderr naming the file and the place, no output left behind, and every file in the
// folder as it was (inputs untouched, nothing else written).

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include "process.hpp"
#include "test_paths.hpp"

namespace repmon::testing {
namespace {

const std::string kTask = std::string(kSourceDir) + "/configs/tasks/pick-and-place.json";
const std::string kCsv = "g,y\na,1\na,2\nb,3\nb,4\nc,5\nc,6\n";

struct BadCase {
  std::string name;
  std::map<std::string, std::string> files;  ///< written into the scratch folder first
  std::vector<std::string> args;             ///< "{dir}" stands for the scratch folder
  int exit_code = 2;
  std::string fragment;  ///< what the error line must say
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

std::string Study(const std::string& keys, const std::string& runs = "2") {
  return "{\"study\": \"weights\", \"task\": \"" + kTask + "\", \"runs_per_class\": " + runs +
         keys + "}";
}

std::map<std::string, std::string> Snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const auto relative = std::filesystem::relative(entry.path(), dir).string();
    files[relative] = entry.is_regular_file() ? ReadFile(entry.path()) : "<not a regular file>";
  }
  return files;
}

class BadInputTable : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInputTable, OneLineTheRightExitNothingWrittenNothingTouched) {
  const BadCase& c = GetParam();
  ScratchDir dir("bad_input_" + c.name);
  for (const auto& [name, content] : c.files) dir.Write(name, content);
  if (c.name == "output_is_a_fifo") {
    ASSERT_EQ(::mkfifo((dir / "out.csv").c_str(), 0644), 0);
  }
  if (c.name == "output_is_a_link") {
    std::filesystem::create_symlink(dir / "data.csv", dir / "out.csv");
  }
  const auto before = Snapshot(dir.path());
  std::vector<std::string> args;
  for (std::string a : c.args) {
    const auto at = a.find("{dir}");
    if (at != std::string::npos) a.replace(at, 5, dir.path().string());
    args.push_back(a);
  }
  const ProcessResult r = RunRepmon(args);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_LE(r.err.size(), 400u) << "echoed input is capped";
  EXPECT_EQ(Snapshot(dir.path()), before) << "inputs untouched, nothing left behind";
}

INSTANTIATE_TEST_SUITE_P(
    Classes, BadInputTable,
    ::testing::Values(
        // User data is never the output.
        BadCase{"output_is_the_input",
                {{"data.csv", kCsv}},
                {"density", "--input", "{dir}/data.csv", "--output", "{dir}/data.csv"},
                2,
                "data.csv: is also an input of this command"},
        BadCase{"monitor_output_is_the_input",
                {{"data.csv", kCsv}},
                {"monitor", "--input", "{dir}/data.csv", "--value-column", "y", "--group-column",
                 "g", "--nominal", "3", "--output", "{dir}/data.csv"},
                2,
                "is also an input"},
        BadCase{"output_is_a_fifo",
                {{"data.csv", kCsv}},
                {"cusum", "--input", "{dir}/data.csv", "--column", "y", "--nominal", "3",
                 "--output", "{dir}/out.csv"},
                2,
                "out.csv: is not a regular file"},
        BadCase{
            "output_is_a_link",
            {{"data.csv", kCsv}},
            {"density", "--input", "{dir}/data.csv", "--column", "y", "--output", "{dir}/out.csv"},
            2,
            "out.csv: is a symbolic link"},
        BadCase{"output_is_a_device",
                {{"data.csv", kCsv}},
                {"density", "--input", "{dir}/data.csv", "--column", "y", "--output", "/dev/null"},
                2,
                "/dev/null: is not a regular file"},
        BadCase{"output_is_a_folder",
                {{"data.csv", kCsv}},
                {"density", "--input", "{dir}/data.csv", "--column", "y", "--output", "{dir}"},
                2,
                "is a folder"},
        // Inputs that are not regular files or are too large are refused before reading.
        BadCase{"input_is_a_device",
                {},
                {"density", "--input", "/dev/zero"},
                2,
                "/dev/zero: is not a regular file"},
        BadCase{"input_is_a_folder", {}, {"density", "--input", "{dir}"}, 2, "is a folder"},
        // A "regular" file that says it has 0 bytes and cannot be read is not called empty.
        BadCase{"input_unreadable",
                {},
                {"density", "--input", "/proc/self/mem"},
                2,
                "/proc/self/mem: cannot read the file (Input/output error)"},
        BadCase{"config_unreadable",
                {},
                {"run", "/proc/self/mem", "--out", "{dir}/out"},
                2,
                "/proc/self/mem: cannot read the file (Input/output error)"},
        BadCase{"config_is_a_device",
                {},
                {"run", "/dev/zero", "--out", "{dir}/out"},
                2,
                "/dev/zero: is not a regular file"},
        // CSV.
        BadCase{"duplicate_header",
                {{"data.csv", "y,y\n1,2\n"}},
                {"density", "--input", "{dir}/data.csv"},
                2,
                "data.csv:1: column 'y' appears twice"},
        BadCase{"huge_cell_echo_capped",
                {{"data.csv", "g,y\na,1\na," + std::string(100000, 'x') + "\n"}},
                {"density", "--input", "{dir}/data.csv", "--column", "y"},
                2,
                "data.csv:3: column 'y': expected a number"},
        BadCase{"open_quote",
                {{"data.csv", "g,y\na,\"1\n"}},
                {"density", "--input", "{dir}/data.csv", "--column", "y"},
                2,
                "data.csv:2:3: a quoted cell is not closed"},
        // JSON.
        BadCase{"json_syntax",
                {{"c.json", "{\n  \"study\": \"weights\",,\n}\n"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:2:22: invalid JSON"},
        BadCase{"json_too_deep",
                {{"c.json", std::string(200, '[') + std::string(200, ']')}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:1:65: nested more than 64 levels deep (kMaxJsonDepth"},
        BadCase{"json_duplicate_key",
                {{"c.json", "{\"study\": \"weights\",\n \"study\": \"pd-wear\"}"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:2:2: key 'study' appears twice"},
        // nlohmann's DOM parser reports an overflow without a place; it is found again.
        BadCase{"json_number_out_of_range",
                {{"c.json", "{\n  \"study\": \"weights\",\n  \"delta_t\": 1e400\n}\n"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:3:14: invalid JSON: number overflow parsing '1e400'"},
        // A size that allocates in proportion: refused with its key before any execution runs.
        BadCase{"weights_speed_bins_beyond_the_limit",
                {{"c.json", Study(",\n  \"speed_bins\": 1000000000")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:2:3: /speed_bins: expected 1 to 100,000 bins (kMaxWorstCaseBins)"},
        BadCase{"json_huge_unknown_key_echo_capped",
                {{"c.json", Study(", \"" + std::string(100000, 'k') + "\": 1")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json: /" + std::string(77, 'k') + "...: unknown key"},
        BadCase{"json_huge_string_echo_capped",
                {{"c.json", Study(", \"delta_t\": \"" + std::string(100000, 's') + "\"")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "/delta_t: expected a number, found a string '" + std::string(77, 's') + "...'"},
        BadCase{"empty_config",
                {{"c.json", "  \n"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json: the file is empty"},
        BadCase{"monitor_groups_not_contiguous",
                {{"data.csv", "g,y\n0,1\n0,2\n1,3\n1,4\n0,5\n0,6\n"}},
                {"monitor", "--input", "{dir}/data.csv", "--value-column", "y", "--group-column",
                 "g", "--nominal", "3"},
                2,
                "data.csv:6: execution '0' appears again after other executions"},
        BadCase{"monitor_wide_id_twice",
                {{"data.csv", "g,s0,s1\n0,1,2\n1,3,4\n0,5,6\n"}},
                {"monitor", "--input", "{dir}/data.csv", "--layout", "wide", "--group-column", "g",
                 "--nominal", "3"},
                2,
                "data.csv:4: execution '0' has a row already (line 2)"},
        BadCase{"monitor_wide_with_speed",
                {{"data.csv", "g,s0,s1\n0,1,2\n1,3,4\n"}},
                {"monitor", "--input", "{dir}/data.csv", "--layout", "wide", "--group-column", "g",
                 "--speed-column", "s0"},
                2,
                "--speed-column: a wide log has no speed per sample"},
        // Sizes checked before allocating.
        BadCase{"huge_grid_flag",
                {{"data.csv", kCsv}},
                {"density", "--input", "{dir}/data.csv", "--grid-size", "1000000000"},
                2,
                "--grid-size"},
        BadCase{"huge_grid_config",
                {{"c.json", Study(", \"density\": {\"grid_size\": 1000000000}")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "/density/grid_size: expected 3 to 1048576 points"},
        BadCase{"huge_runs",
                {{"c.json", Study("", "100000000")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "more than the 700000"},
        BadCase{"huge_rate",
                {{"c.json", "{\"study\": \"wear-test\", \"task\": \"" + kTask +
                                "\",\n\"simulation\": {\"controller\": {\"sample_rate\": 1e9}, "
                                "\"output_rate\": 1e9}}"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                // The line and column of the key, found again in the text.
                "c.json:2:31: /simulation/controller/sample_rate: wear-test: task 'pick-and-place' "
                "lasts 10.7499 s: at 1e+09 Hz that is more than the 2e+08 controller samples "
                "one execution may have (kMaxControllerSamples, docs/limits.md)"},
        BadCase{
            "simulate_huge_rate",
            {{"c.json", "{\"tasks\": [\"" + kTask +
                            "\"],\n\"controller\": {\"sample_rate\": 1e9}, "
                            "\"output_rate\": 1e9}"}},
            {"simulate", "{dir}/c.json", "--out", "{dir}/out"},
            2,
            "c.json:2:16: /controller/sample_rate: task 'pick-and-place' lasts 10.7499 s: at 1e+09 "
            "Hz that is more than the 2e+08 controller samples one execution may have "
            "(kMaxControllerSamples, docs/limits.md)"},
        BadCase{
            "unsigned_wrap",
            {{"c.json", "{\"tasks\": [\"" + kTask + "\"], \"executions\": 18446744073709551615}"}},
            {"simulate", "{dir}/c.json", "--out", "{dir}/out"},
            2,
            "/executions:"},
        BadCase{"simulate_too_many_rows",
                {{"c.json", "{\"tasks\": [\"" + kTask + "\"], \"executions\": 600000}"}},
                {"simulate", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "rows, more than the limit of 2e+07 (--max-rows"},
        // The planned work is checked against the budget the flag sets, which the message names.
        BadCase{"simulate_rows_over_the_flag",
                {{"c.json", "{\"tasks\": [\"" + kTask + "\"], \"executions\": 4}"}},
                {"simulate", "{dir}/c.json", "--out", "{dir}/out", "--max-rows", "100"},
                2,
                "rows, more than the limit of 100 (--max-rows"},
        BadCase{"study_memory_over_the_flag",
                {{"c.json", Study("", "100")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out", "--memory-limit", "0.001"},
                2,
                "more than the memory limit of 0.001 GiB (--memory-limit GIB raises it"},
        // A plan beyond the limit names the file and the keys that set it, and the limit.
        BadCase{"study_plans_too_many_executions",
                {{"c.json", "{\"study\": \"wear-test\", \"task\": \"" + kTask +
                                "\",\n  \"executions\": 100000000}"}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                2,
                "c.json:2:3: /executions, /density/grid_size: wear-test: the config plans 1e+08 "
                "executions, more than the 700000 one study may plan (kMaxPlannedExecutions"},
        // A solver failure is its own kind.
        BadCase{"solver_failure",
                {{"c.json", Study(", \"simulation\": {\"integrator\": {\"method\": \"adams\", "
                                  "\"max_steps\": 1}}")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                4,
                "CVODE failed: CV_TOO_MUCH_WORK at t = "},
        BadCase{"solver_failure_names_the_key",
                {{"c.json", Study(", \"simulation\": {\"integrator\": {\"method\": \"adams\", "
                                  "\"max_steps\": 1}}")}},
                {"run", "{dir}/c.json", "--out", "{dir}/out"},
                4,
                "; raise /simulation/integrator/max_steps"},
        // Flags.
        BadCase{"negative_case",
                {{"c.json", Study("")}},
                {"run", "{dir}/c.json", "--case", "-1"},
                2,
                "--case"},
        BadCase{"nan_drift",
                {{"data.csv", kCsv}},
                {"cusum", "--input", "{dir}/data.csv", "--column", "y", "--drift", "nan"},
                2,
                "--drift"}),
    [](const ::testing::TestParamInfo<BadCase>& row) { return row.param.name; });

}  // namespace
}  // namespace repmon::testing

namespace repmon::testing {
namespace {

std::vector<std::string> FolderEntries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string SimulateConfig(int executions) {
  return "{\"tasks\": [\"" + kTask + "\"], \"executions\": " + std::to_string(executions) + "}";
}

// Two runs into one --out: one writes it, the other is refused with one line; no staging folder
// or lock is left behind.
TEST(OutputFolders, TwoConcurrentRunsIntoOneFolderLeaveOneResult) {
  ScratchDir dir("concurrent_out");
  const auto config = dir.Write("c.json", SimulateConfig(4));
  const std::string out = (dir / "out").string();
  StartedProcess first(RepmonProgram(),
                       {"simulate", config.string(), "--out", out, "--threads", "1"});
  const ProcessResult second = RunRepmon({"simulate", config.string(), "--out", out});
  const ProcessResult first_result = first.Wait();
  EXPECT_EQ((first_result.exit_code == 0) + (second.exit_code == 0), 1)
      << first_result.err << second.err;
  const ProcessResult& refused = first_result.exit_code == 0 ? second : first_result;
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(CountLines(refused.err), 1) << refused.err;
  EXPECT_TRUE(refused.err.find("another repmon run is writing this folder") != std::string::npos ||
              refused.err.find("exists already") != std::string::npos)
      << refused.err;
  EXPECT_EQ(FolderEntries(dir.path()), (std::vector<std::string>{"c.json", "out"}));
}

// SIGTERM sent `after` into repmon with `args`: exit 143 within 2 s, and `dir` holds only
// `inputs` afterwards.
void ExpectStopsOnSigterm(const std::vector<std::string>& args, std::chrono::milliseconds after,
                          const ScratchDir& dir, const std::vector<std::string>& inputs) {
  StartedProcess run(RepmonProgram(), args);
  std::this_thread::sleep_for(after);
  const auto signalled = std::chrono::steady_clock::now();
  run.Signal(SIGTERM);
  const ProcessResult r = run.Wait();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.err;
  EXPECT_LT(seconds, 2.0);
  EXPECT_EQ(FolderEntries(dir.path()), inputs);
}

// SIGTERM during the executions of `repmon simulate`: 1,500 of them are about 10 s on two threads
// here, so the signal at 0.7 s comes well before the end even on a much faster machine.
TEST(OutputFolders, SimulateStopsOnSigtermAndLeavesNothing) {
  ScratchDir dir("simulate_sigterm");
  const auto config = dir.Write("c.json", SimulateConfig(1500));
  ExpectStopsOnSigterm(
      {"simulate", config.string(), "--out", (dir / "out").string(), "--threads", "2"},
      std::chrono::milliseconds(700), dir, {"c.json"});
}

// SIGTERM into `repmon run` of a pd-temperature study of `task_text` with `runs_per_class`.
void ExpectRunStopsOnSigterm(const std::string& name, const std::string& task_text,
                             int runs_per_class, std::chrono::milliseconds after) {
  ScratchDir dir(name);
  dir.Write("task.json", task_text);
  const auto config = dir.Write("c.json", R"({"study": "pd-temperature", "task": "task.json", )"
                                          R"("runs_per_class": )" +
                                              std::to_string(runs_per_class) + "}");
  ExpectStopsOnSigterm(
      {"run", config.string(), "--out", (dir / "out").string(), "--threads", "2", "--no-figures"},
      after, dir, {"c.json", "task.json"});
}

// One long pilot execution (a dwell of 2,000 s: seconds of wall time) is stopped inside it.
TEST(OutputFolders, AStudyStopsOnSigtermInsideItsPilot) {
  const std::string task = R"({"name": "long", "start": [0.2, -0.3], "initial_dwell": 2000,
    "moves": [{"target": [0.5, -0.6], "dwell": 0.1}]})";
  ExpectRunStopsOnSigterm("sigterm_pilot", task, 2, std::chrono::milliseconds(500));
}

// A study's executions (not a sweep): stopped between or inside them.
TEST(OutputFolders, AStudyStopsOnSigtermDuringItsExecutions) {
  ExpectRunStopsOnSigterm("sigterm_study", ReadFile(kTask), 400, std::chrono::milliseconds(1500));
}

// Waits (at most two minutes) until `run` has said `progress` on stderr.
void WaitForProgress(StartedProcess& run, const std::string& progress) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (run.ErrSoFar().find(progress) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_NE(run.ErrSoFar().find(progress), std::string::npos) << run.ErrSoFar();
}

// SIGTERM into `run` once it has said `progress` (and `after` more): exit 143 within 2 s, and
// `dir` holds only `inputs`.
void ExpectStopsOnSigtermAfterProgress(StartedProcess& run, const std::string& progress,
                                       std::chrono::milliseconds after, const ScratchDir& dir,
                                       const std::vector<std::string>& inputs) {
  WaitForProgress(run, progress);
  std::this_thread::sleep_for(after);
  const auto signalled = std::chrono::steady_clock::now();
  run.Signal(SIGTERM);
  const ProcessResult r = run.Wait();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count(),
            2.0);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.err;
  EXPECT_EQ(FolderEntries(dir.path()), inputs);
}

// The pairwise distances of a detection study: 600 runs per class make about 540,000 Hellinger
// distances per signal (seconds of work); SIGTERM once every execution is done.
TEST(OutputFolders, AStudyStopsOnSigtermDuringItsPairwiseDistances) {
  ScratchDir dir("sigterm_pairs");
  dir.Write("task.json", R"({"name": "tiny", "start": [0.2, -0.3], "initial_dwell": 0.02,
    "moves": [{"target": [0.3, -0.4], "dwell": 0.02}]})");
  const auto config = dir.Write("c.json", R"({"study": "pd-temperature", "task": "task.json",
    "runs_per_class": 600, "delta_t": [0]})");
  StartedProcess run(RepmonProgram(), {"run", config.string(), "--out", (dir / "out").string(),
                                       "--threads", "2", "--no-figures"});
  ExpectStopsOnSigtermAfterProgress(run, "1200/1200 executions", std::chrono::milliseconds(100),
                                    dir, {"c.json", "task.json"});
}

// A sweep of 10^7 cases in `dir` (with its task): each is checked before any runs, minutes of
// work. Returns the config's path.
std::filesystem::path WriteLargeSweep(const ScratchDir& dir) {
  dir.Write("task.json", ReadFile(kTask));
  return dir.Write("c.json", R"({"study": "pd-temperature", "task": "task.json",
    "runs_per_class": 3, "delta_t": [25], "sweep": {"parameters": [
      {"path": "/fault_wear", "range": {"start": 0, "stop": 50, "count": 10000000}}]}})");
}

// Planning that sweep: SIGTERM inside.
TEST(OutputFolders, ASweepStopsOnSigtermWhilePlanning) {
  ScratchDir dir("sigterm_planning");
  const auto config = WriteLargeSweep(dir);
  ExpectStopsOnSigterm({"run", config.string(), "--out", (dir / "out").string(), "--no-figures"},
                       std::chrono::milliseconds(1500), dir, {"c.json", "task.json"});
}

// A long phase's first progress line (`progress` in it, with an estimate of the rest) within 10
// s of `started`, then SIGTERM stops the program within a second with exit 143, leaving only
// `left` in `dir`.
void ExpectProgressThenStopWithinASecond(StartedProcess& run,
                                         std::chrono::steady_clock::time_point started,
                                         const std::string& progress, const ScratchDir& dir,
                                         const std::vector<std::string>& left) {
  WaitForProgress(run, progress);
  const double first =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(first, 10.0) << run.ErrSoFar();
  const std::string err = run.ErrSoFar();
  const std::size_t at = err.find(progress);
  const std::string line = err.substr(at, err.find('\n', at) - at);
  EXPECT_NE(line.find(" s left"), std::string::npos) << err;
  const auto signalled = std::chrono::steady_clock::now();
  run.Signal(SIGTERM);
  const ProcessResult r = run.Wait();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count(),
            1.0);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << r.err;
  EXPECT_EQ(FolderEntries(dir.path()), left);
}

// The same run with --quiet (in `args`): after 7 s (past the first line's 5) nothing on stderr
// says `counted`, SIGTERM still stops it with exit 143, and `dir` holds only `left`.
void ExpectQuietUntilStopped(const std::vector<std::string>& args, const std::string& counted,
                             const ScratchDir& dir, const std::vector<std::string>& left) {
  StartedProcess quiet(RepmonProgram(), args);
  std::this_thread::sleep_for(std::chrono::seconds(7));
  quiet.Signal(SIGTERM);
  const ProcessResult q = quiet.Wait();
  EXPECT_EQ(q.exit_code, 128 + SIGTERM) << q.err;
  EXPECT_EQ(q.err.find(counted), std::string::npos) << q.err;
  EXPECT_EQ(FolderEntries(dir.path()), left);
}

// `args` run: its first progress line within 10 s and a stop within a second of SIGTERM
// (ExpectProgressThenStopWithinASecond, `progress`), then run again with --quiet, silent about
// what `counted` (ExpectQuietUntilStopped); each time `dir` keeps only `left`.
void ExpectProgressThenQuiet(std::vector<std::string> args, const std::string& progress,
                             const std::string& counted, const ScratchDir& dir,
                             const std::vector<std::string>& left) {
  const auto started = std::chrono::steady_clock::now();
  StartedProcess run(RepmonProgram(), args);
  ExpectProgressThenStopWithinASecond(run, started, progress, dir, left);
  args.push_back("--quiet");
  ExpectQuietUntilStopped(args, counted, dir, left);
}

// The same plan says it is alive: its first progress line (how many cases are checked, the time
// so far, an estimate of the rest) within 10 s, and it stops within a second of SIGTERM; with
// --quiet it says nothing.
TEST(OutputFolders, ASweepShowsItsPlanningAndStopsWithinASecond) {
  ScratchDir dir("progress_planning");
  const auto config = WriteLargeSweep(dir);
  ExpectProgressThenQuiet({"run", config.string(), "--out", (dir / "out").string(), "--no-figures"},
                          "/10000000 sweep cases checked, ", "sweep cases checked", dir,
                          {"c.json", "task.json"});
}

// One long execution (pick-and-place at a 10 MHz controller rate: 1.07e8 samples, within the
// 2e8 an execution may have, about a minute here): its progress within the execution shows
// within 10 s, with an estimate of the rest, and SIGTERM stops it within a second, leaving
// nothing; with --quiet it says nothing.
TEST(OutputFolders, ALongExecutionShowsItsProgressAndStopsWithinASecond) {
  ScratchDir dir("progress_long_execution");
  const auto config = dir.Write("c.json", "{\"tasks\": [\"" + kTask +
                                              "\"], \"controller\": {\"sample_rate\": 1e7}, "
                                              "\"output_rate\": 1000}");
  ExpectProgressThenQuiet({"simulate", config.string(), "--out", (dir / "out").string()},
                          "/107498659 controller samples, ", "controller samples", dir, {"c.json"});
}

// The mixed-tasks study's random mixes (10^8 of them over 39 steps: a minute of work) show their
// progress within 10 s, with an estimate of the rest, and SIGTERM stops them within a second,
// leaving only the inputs.
TEST(OutputFolders, AStudysMixesShowTheirProgressAndStopWithinASecond) {
  ScratchDir dir("progress_mixes");
  const std::string task = R"({"name": "NAME", "start": [0.2, -0.3], "initial_dwell": 0.1,
    "moves": [{"target": [0.6, -0.7], "dwell": 0.1}, {"target": [0.2, -0.3], "dwell": 0.1}]})";
  for (const std::string name : {"a", "b"}) {
    std::string text = task;
    text.replace(text.find("NAME"), 4, name);
    dir.Write(name + ".json", text);
  }
  const auto config = dir.Write(
      "c.json", R"({"study": "mixed-tasks", "tasks": ["a.json", "b.json"], "nominal_runs": 3,
        "executions_per_task": 40, "wear_profile": {"w0": 0, "wf": 50, "jm": 3, "b": 1},
        "mixes": 100000000})");
  const auto started = std::chrono::steady_clock::now();
  StartedProcess run(RepmonProgram(), {"run", config.string(), "--out", (dir / "out").string(),
                                       "--threads", "2", "--no-figures"});
  ExpectProgressThenStopWithinASecond(run, started, "/100000000 random mixes, ", dir,
                                      {"a.json", "b.json", "c.json"});
}

// A log of 40 executions of 100 samples, uniform on [0, 1) by xorshift (any in-control log).
std::string UniformLog() {
  std::string log = "execution,tau\n";
  std::uint64_t x = 88172645463325252ULL;
  for (int e = 0; e < 40; ++e) {
    for (int i = 0; i < 100; ++i) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      log +=
          std::to_string(e) + "," + std::to_string(static_cast<double>(x >> 11) * 0x1.0p-53) + "\n";
    }
  }
  return log;
}

// A threshold design with its guarantee (10^5 bootstrap replicates at ARL 1,000: an hour of work)
// shows its progress within 10 s, with an estimate of the rest, and SIGTERM stops it within a
// second, writing nothing; with --quiet it says nothing.
TEST(OutputFolders, AThresholdDesignShowsItsProgressAndStopsWithinASecond) {
  ScratchDir dir("progress_design");
  const auto log = dir.Write("log.csv", UniformLog());
  std::vector<std::string> args{"monitor",
                                "--input",
                                log.string(),
                                "--value-column",
                                "tau",
                                "--group-column",
                                "execution",
                                "--nominal",
                                "30",
                                "--arl",
                                "1000",
                                "--arl-guarantee",
                                "0.9",
                                "--bootstrap-replicates",
                                "100000",
                                "--output",
                                (dir / "out.csv").string()};
  ExpectProgressThenQuiet(args, "/100000 bootstrap replicates, ", "bootstrap replicates", dir,
                          {"log.csv"});
}

/// A .npy file of one column (format 1.0, little-endian `descr`), its values' bytes given.
void WriteNpyColumn(const std::filesystem::path& path, const std::string& descr, std::size_t count,
                    const std::string& bytes) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(count) + ",), }";
  dict.append(64 - (10 + dict.size() + 1) % 64, ' ').push_back('\n');
  std::string header("\x93NUMPY\x01\x00", 8);
  header.push_back(static_cast<char>(dict.size() & 0xff));
  header.push_back(static_cast<char>(dict.size() >> 8));
  std::ofstream(path, std::ios::binary) << header << dict << bytes;
}

// A long log read in blocks (600,000 executions of 20 samples as npy columns): its first
// progress line (rows read, time, an estimate of the rest) within 10 s, SIGTERM stops it within
// a second with exit 143 and leaves neither the output nor its staged copy; --quiet says nothing.
TEST(OutputFolders, ALongLogShowsHowFarItIsReadAndStopsWithinASecond) {
  ScratchDir dir("progress_blocks");
  const std::size_t executions = 600000, rows = 20 * executions;
  std::string ids(4 * rows, '\0'), values(4 * rows, '\0');
  std::uint32_t state = 1;
  for (std::size_t r = 0; r < rows; ++r) {
    const auto id = static_cast<std::uint32_t>(r / 20);
    std::memcpy(&ids[4 * r], &id, 4);  // little-endian, as this machine is
    state = state * 1664525u + 1013904223u;
    const float value = static_cast<float>(state >> 8) / 16777216.0f;
    std::memcpy(&values[4 * r], &value, 4);
  }
  std::filesystem::create_directories(dir / "log");
  WriteNpyColumn(dir / "log" / "execution.npy", "<u4", rows, ids);
  WriteNpyColumn(dir / "log" / "value.npy", "<f4", rows, values);
  const std::vector<std::string> args{"monitor",
                                      "--input",
                                      (dir / "log").string(),
                                      "--value-column",
                                      "value",
                                      "--group-column",
                                      "execution",
                                      "--nominal",
                                      "20",
                                      "--threshold",
                                      "0.5",
                                      "--output",
                                      (dir / "out.csv").string()};
  ExpectProgressThenQuiet(args, "/12000000 rows of the log read, ", "rows of the log read", dir,
                          {"log"});
}

// Writing a large result: 48 executions of pick-and-place are a million rows (about 250 MB of
// CSV: formatting and writing take a second or more); SIGTERM once the executions are done.
TEST(OutputFolders, SimulateStopsOnSigtermWhileWriting) {
  ScratchDir dir("sigterm_writing");
  const auto config = dir.Write("c.json", SimulateConfig(48));
  StartedProcess run(RepmonProgram(), {"simulate", config.string(), "--out", (dir / "out").string(),
                                       "--threads", "2"});
  ExpectStopsOnSigtermAfterProgress(run, "48/48 executions", std::chrono::milliseconds(0), dir,
                                    {"c.json"});
}

// A write that fails (here at a file-size limit, as on a full disk) is an I/O error (exit 5)
// naming the system's reason, and leaves no output folder, staging folder or temporary file.
TEST(OutputFolders, AFailedWriteLeavesNothingBehind) {
  ScratchDir dir("simulate_full_disk");
  const auto config = dir.Write("c.json", SimulateConfig(2));
  const ProcessResult r = RunRepmonWithFileSizeLimit(
      {"simulate", config.string(), "--out", (dir / "out").string()}, 8192);
  EXPECT_EQ(r.exit_code, 5) << r.err;
  // After the progress line, one error line with the system's reason.
  const std::string last_line = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
  EXPECT_EQ(last_line.rfind("repmon: error: ", 0), 0u) << r.err;
  EXPECT_NE(last_line.find("executions.csv: writing failed (File too large)"), std::string::npos)
      << r.err;
  EXPECT_EQ(FolderEntries(dir.path()), (std::vector<std::string>{"c.json"}));
}

}  // namespace
}  // namespace repmon::testing
