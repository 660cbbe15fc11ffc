// repmon weights end to end: on a labelled log written by repmon simulate with the weights
// study's design it finds the study's alpha and beta, its fit chains into monitor
// --weighting-file, and bad input is answered with one line, exit 2 and nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "process.hpp"
#include "repmon/experiments/csv.hpp"
#include "test_paths.hpp"

namespace repmon::testing {
namespace {

const std::string kTask = std::string(kSourceDir) + "/configs/tasks/pick-and-place.json";

// The weights study's design at a 250 Hz output rate: wear 0 against 35, temperature uniform over
// 30-70 °C, 20 executions per class.
std::string ClassConfig(int seed, double wear) {
  return R"({"tasks": [")" + kTask + R"("], "executions": 20, "seed": )" + std::to_string(seed) +
         R"(, "temperature": {"mode": "uniform", "low": 30, "high": 70},
            "wear": {"mode": "fixed", "value": )" +
         std::to_string(wear) + R"(},
            "output_rate": 250})";
}

// Both classes' logs in one file, the execution ids prefixed so that they stay apart.
std::string LabelledLog(ScratchDir& dir) {
  std::string log;
  for (const auto& [name, seed, wear] : {std::tuple{"h", 1, 0.0}, std::tuple{"w", 2, 35.0}}) {
    const auto config = dir.Write(std::string(name) + ".json", ClassConfig(seed, wear));
    const ProcessResult r =
        RunRepmon({"simulate", config.string(), "--out", (dir / name).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::istringstream rows(ReadFile(dir / name / "executions.csv"));
    std::string line;
    std::getline(rows, line);
    if (log.empty()) log = line + "\n";
    while (std::getline(rows, line)) log += name + line + "\n";
  }
  return log;
}

class WeightsCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("weights_command");
    log_ = new std::filesystem::path(dir_->Write("log.csv", LabelledLog(*dir_)));
  }
  static void TearDownTestSuite() {
    delete log_;
    delete dir_;
  }
  static std::vector<std::string> Args(const std::filesystem::path& out) {
    return {"weights", "--input",        log_->string(), "--value-column", "tau1", "--speed-column",
            "dphi1",   "--group-column", "execution",    "--class-column", "wear", "--fault-class",
            "35",      "--output-dir",   out.string()};
  }
  static ScratchDir* dir_;
  static std::filesystem::path* log_;
};
ScratchDir* WeightsCommand::dir_ = nullptr;
std::filesystem::path* WeightsCommand::log_ = nullptr;

TEST_F(WeightsCommand, FindsTheWeightsStudysAlphaAndBetaWithinTheirStandardErrors) {
  const auto out = *dir_ / "fit";
  const ProcessResult r = RunRepmon(Args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fit = nlohmann::json::parse(ReadFile(out / "fit.json"));
  EXPECT_EQ(fit["statistics"], "synchronised");
  EXPECT_EQ(fit["runs"]["fault_free"], 20);
  EXPECT_EQ(fit["runs"]["faulty"], 20);
  EXPECT_TRUE(fit["converged"].get<bool>());

  const auto study_config = dir_->Write(
      "study.json", R"({"study": "weights", "seed": 2014, "task": ")" + kTask +
                        R"(", "runs_per_class": 20, "temperature_low": 30, "delta_t": 40,
                           "fault_wear": 35, "simulation": {"output_rate": 250}})");
  const ProcessResult s = RunRepmon(
      {"run", study_config.string(), "--out", (*dir_ / "study").string(), "--no-figures"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto study = nlohmann::json::parse(ReadFile(*dir_ / "study" / "summary.json"));
  for (const char* p : {"alpha", "beta"}) {
    const double difference = std::abs(fit[p].get<double>() - study[p].get<double>());
    EXPECT_LT(difference, study[std::string(p) + "_stderr"].get<double>())
        << p << ": command " << fit[p] << ", study " << study[p];
  }
  const auto table = experiments::ReadCsv(out / "weights.csv");
  EXPECT_EQ(table.RowCount(), 60u);
  EXPECT_EQ(table.header[0], "bin_center");
}

TEST_F(WeightsCommand, BinnedStatisticsReportSamplesPerClass) {
  const auto out = *dir_ / "binned";
  std::vector<std::string> args = Args(out);
  args.insert(args.end(), {"--statistics", "binned", "--speed-bins", "30"});
  const ProcessResult r = RunRepmon(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fit = nlohmann::json::parse(ReadFile(out / "fit.json"));
  EXPECT_EQ(fit["statistics"], "binned");
  const auto table = experiments::ReadCsv(out / "weights.csv");
  ASSERT_EQ(table.RowCount(), 30u);
  const auto free = table.NumericColumn(table.ColumnIndex("samples_fault_free"));
  const auto faulty = table.NumericColumn(table.ColumnIndex("samples_faulty"));
  const auto both = table.NumericColumn(table.ColumnIndex("samples"));
  EXPECT_TRUE((free + faulty).isApprox(both));
  EXPECT_GT(free.sum(), 0.0);
}

TEST_F(WeightsCommand, ItsFitChainsIntoMonitor) {
  const auto out = *dir_ / "chain";
  ASSERT_EQ(RunRepmon(Args(out)).exit_code, 0);
  const ProcessResult m = RunRepmon({"monitor", "--input", log_->string(), "--value-column", "tau1",
                                     "--group-column", "execution", "--speed-column", "dphi1",
                                     "--weighting-file", (out / "fit.json").string()});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("w19,"), std::string::npos) << "a row per execution";
  // An unconverged or foreign fit file is refused, naming it.
  const auto bad = dir_->Write("bad_fit.json", R"({"weighting": "sech-tanh", "converged": false,
                                                   "alpha": 0.01, "beta": 0.05, "amplitude": 1})");
  const ProcessResult refused =
      RunRepmon({"monitor", "--input", log_->string(), "--value-column", "tau1", "--group-column",
                 "execution", "--speed-column", "dphi1", "--weighting-file", bad.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("bad_fit.json"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("did not converge"), std::string::npos) << refused.err;
}

struct BadWeights {
  std::string name;
  std::vector<std::string> extra;  // flags added to the good command line
  std::string log;                 // empty: the shared log
  std::string fragment;
};

const char* kHeader = "execution,tau1,dphi1,wear\n";

// A small labelled log that `repmon weights` accepts (three executions per class, speeds over
// +-290 rad/s), written directly: the bad flags tried on it fail before any fit, and every test
// process of the suite would otherwise simulate the full design again (ctest runs each alone).
std::string SmallLabelledLog() {
  std::ostringstream log;
  log << kHeader;
  int execution = 0;
  for (const auto& [name, wear] :
       {std::pair{"h0", 0}, {"h1", 0}, {"h2", 0}, {"w0", 35}, {"w1", 35}, {"w2", 35}}) {
    ++execution;
    for (int k = 0; k < 1000; ++k) {
      const double speed = -290.0 + 580.0 * k / 999.0;
      const double noise = 0.01 * ((k * 7919 + execution * 104729) % 13);
      const double torque = (1.0 + wear / 100.0) * std::tanh(speed / 50.0) + noise;
      log << name << ',' << torque << ',' << speed << ',' << wear << '\n';
    }
  }
  return log.str();
}

class WeightsBadInput : public ::testing::TestWithParam<BadWeights> {};

// The small log passes every input check as it stands (its per-bin weights are written; their
// shape need not be a sech-tanh one), so that in the cases below the bad flag is what fails.
TEST(WeightsSmallLog, IsAcceptedAsInput) {
  ScratchDir dir("weights_small_log");
  const auto log = dir.Write("log.csv", SmallLabelledLog());
  const ProcessResult r =
      RunRepmon({"weights", "--input", log.string(), "--value-column", "tau1", "--speed-column",
                 "dphi1", "--group-column", "execution", "--class-column", "wear", "--fault-class",
                 "35", "--output-dir", (dir / "out").string()});
  EXPECT_NE(r.exit_code, 2) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "weights.csv")) << r.err;
}

TEST_P(WeightsBadInput, OneLineExitTwoNothingWritten) {
  const BadWeights& c = GetParam();
  ScratchDir dir("weights_bad_" + c.name);
  const auto out = dir / "out";
  const auto log = dir.Write("log.csv", c.log.empty() ? SmallLabelledLog() : c.log);
  std::vector<std::string> args = {"weights",   "--input",        log.string(), "--value-column",
                                   "tau1",      "--speed-column", "dphi1",      "--group-column",
                                   "execution", "--class-column", "wear",       "--fault-class",
                                   "35",        "--output-dir",   out.string()};
  for (std::size_t k = 0; k + 1 < c.extra.size(); k += 2) {
    const auto at = std::find(args.begin(), args.end(), c.extra[k]);
    if (at != args.end()) {
      *(at + 1) = c.extra[k + 1];
    } else {
      args.insert(args.end(), {c.extra[k], c.extra[k + 1]});
    }
  }
  const ProcessResult r = RunRepmon(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, WeightsBadInput,
    ::testing::Values(
        BadWeights{"one_class",
                   {},
                   std::string(kHeader) + "a,1,5,0\na,2,6,0\nb,1,5,0\nb,2,7,0\n",
                   "the faulty class has 0 execution(s)"},
        BadWeights{"third_class",
                   {},
                   std::string(kHeader) + "a,1,5,0\nb,1,5,35\nc,1,5,17\n",
                   ":4: class column 'wear' has a third value '17'"},
        BadWeights{"class_changes",
                   {},
                   std::string(kHeader) + "a,1,5,0\na,1,5,35\nb,1,5,35\n",
                   ":3: execution 'a' changes class"},
        BadWeights{"nan_speed", {}, std::string(kHeader) + "a,1,5,0\na,1,nan,0\n", ":3"},
        BadWeights{"empty_range",
                   {"--speed-range", "1000:2000"},
                   "",
                   "no speed bin in [1000, 2000) rad/s"},
        BadWeights{"too_few_everywhere",
                   {"--min-samples-per-bin", "100000000"},
                   "",
                   "has 100000000 samples of each class"},
        BadWeights{
            "bad_criterion", {"--criterion", "entropy"}, "", "expected fisher or mean-difference"},
        BadWeights{"bad_range", {"--speed-range", "5:1"}, "", "--speed-range"},
        BadWeights{"missing_column", {"--value-column", "torque"}, "", "torque"}),
    [](const auto& test) { return test.param.name; });

}  // namespace
}  // namespace repmon::testing
