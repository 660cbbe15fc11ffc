// Sweeps under mpirun (built with REPMON_WITH_MPI): two ranks give the same bytes as one process,
// and bad input ends every rank instead of leaving them waiting.

#include <gtest/gtest.h>

#include <filesystem>

#include "process.hpp"
#include "test_paths.hpp"

namespace repmon::testing {
namespace {

const char* kShortTask = R"({"name": "short", "start": [0.2, -0.3], "initial_dwell": 0.1,
  "moves": [{"target": [0.9, -1.0], "dwell": 0.2}, {"target": [0.2, -0.3], "dwell": 0.1}]})";

// A 4 x 3 grid whose third wear gain fails, so that failures cross ranks too.
const char* kSweep = R"({"study": "pd-temperature", "task": "task.json", "runs_per_class": 3,
  "delta_t": [25], "simulation": {"plant": {"joints": [{}, {}]}},
  "sweep": {"parameters": [{"path": "/fault_wear", "values": [10, 20, 30, 40]},
    {"path": "/simulation/plant/joints/0/friction/wear_gain", "values": [0.09, 0.05, 1e6]}]}})";

ProcessResult MpiRun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"-np", std::to_string(ranks), "--oversubscribe",
                                  "--allow-run-as-root", RepmonProgram()};
  all.insert(all.end(), args.begin(), args.end());
  return RunProcess(kMpiExec, all);
}

TEST(MpiSweep, TwoRanksGiveTheBytesOfOneProcess) {
  ScratchDir dir("mpi_sweep");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("sweep.json", kSweep);
  const auto single = dir / "single";
  const ProcessResult one =
      RunRepmon({"run", config.string(), "--out", single.string(), "--threads", "1"});
  ASSERT_EQ(one.exit_code, 3) << one.err;  // the failing cases
  const auto spread = dir / "spread";
  const ProcessResult two =
      MpiRun(2, {"run", config.string(), "--out", spread.string(), "--threads", "1"});
  ASSERT_EQ(two.exit_code, 3) << two.err;
  EXPECT_EQ(ReadFile(spread / "cases.csv"), ReadFile(single / "cases.csv"));
  EXPECT_EQ(ReadFile(spread / "summary.json"), ReadFile(single / "summary.json"));
  for (const auto& entry : std::filesystem::directory_iterator(single / "cases")) {
    const auto name = entry.path().filename();
    EXPECT_EQ(ReadFile(spread / "cases" / name / "summary.json"),
              ReadFile(entry.path() / "summary.json"))
        << name;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / ".spread.partial"));
}

TEST(MpiSweep, BadInputEndsEveryRank) {
  ScratchDir dir("mpi_bad");
  dir.Write("task.json", kShortTask);
  const auto config = dir.Write("bad.json", R"({"study": "pd-temperature", "task": "task.json",
    "sweep": {"parameters": [{"path": "/pf", "values": [0.01, 2]}]}})");
  const ProcessResult r = MpiRun(2, {"run", config.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.json: /pf"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));

  // A bad sweep section, which every rank reads: reported once, by rank 0.
  const auto section = dir.Write("section.json", R"({"study": "pd-temperature", "task": "task.json",
    "sweep": {"parameters": []}})");
  const ProcessResult s = MpiRun(2, {"run", section.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(s.exit_code, 2) << s.err;
  const auto first = s.err.find("repmon: error: ");
  ASSERT_NE(first, std::string::npos) << s.err;
  EXPECT_EQ(s.err.find("repmon: error: ", first + 1), std::string::npos) << s.err;
}

}  // namespace
}  // namespace repmon::testing
