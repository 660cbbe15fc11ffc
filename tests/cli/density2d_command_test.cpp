// repmon density, distance and monitor with two columns (a,b): 2-D estimates of a CSV's pairs of
// columns, against the library, and the flags that belong to one dimension only.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "process.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/pipeline.hpp"

namespace repmon::testing {
namespace {

using experiments::FormatNumber;

// Columns torque,speed with a missing torque in row 3 (which --missing skip leaves out).
std::string PairsCsv(Eigen::VectorXd& x, Eigen::VectorXd& y) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> normal(0.0, 1.0);
  x.resize(800);
  y.resize(800);
  std::ostringstream csv;
  csv << "torque,speed\n";
  for (Eigen::Index k = 0; k < 800; ++k) {
    y(k) = 50.0 * normal(rng);
    x(k) = 0.01 * y(k) + 0.2 * normal(rng);
    csv << FormatNumber(x(k)) << ',' << FormatNumber(y(k)) << '\n';
    if (k == 2) csv << "NA," << FormatNumber(y(k)) << '\n';
  }
  return csv.str();
}

TEST(DensityCommand2D, WritesTheLibrarysEstimateOfThePairs) {
  ScratchDir dir("density2d");
  Eigen::VectorXd x, y;
  const auto input = dir.Write("in.csv", PairsCsv(x, y));
  const ProcessResult r =
      RunRepmon({"density", "--input", input.string(), "--column", "torque,speed", "--grid-size",
                 "40", "--missing", "skip", "--output", (dir / "out.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const monitor::Bandwidth2D h = monitor::ScottBandwidth2D(x, y);
  monitor::Density2DOptions options;
  options.bandwidth = h;
  const monitor::DensityEstimate2D expected =
      monitor::EstimateDensity2D(x, y, monitor::CoveringGrid2D(x, y, h, 40), options);
  const auto table = experiments::ReadCsv(dir / "out.csv");
  ASSERT_EQ(table.header, (std::vector<std::string>{"x", "y", "density"}));
  ASSERT_EQ(table.RowCount(), 1600u);
  const Eigen::VectorXd px = table.NumericColumn(0), py = table.NumericColumn(1),
                        density = table.NumericColumn(2);
  for (Eigen::Index i = 0; i < 40; ++i) {
    for (Eigen::Index j = 0; j < 40; ++j) {
      const Eigen::Index row = i * 40 + j;
      ASSERT_EQ(px(row), expected.grid.x.Point(i));
      ASSERT_EQ(py(row), expected.grid.y.Point(j));
      ASSERT_EQ(density(row), expected.density(i, j)) << i << "," << j;
    }
  }
  EXPECT_NE(r.err.find("800 pairs"), std::string::npos) << r.err;
}

TEST(DensityCommand2D, FlagsOfTheOtherDimensionAreRefused) {
  ScratchDir dir("density2d_flags");
  Eigen::VectorXd x, y;
  const auto input = dir.Write("in.csv", PairsCsv(x, y));
  const std::string in = input.string();
  for (const auto& [args, expected] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--column", "torque,speed", "--range", "0:1"}, "--range: a range is for one column"},
           {{"--column", "torque,speed", "--grid-size", "auto"}, "--grid-size: auto is for one"},
           {{"--column", "torque,speed", "--bandwidth", "silverman"}, "--bandwidth: two columns"},
           {{"--column", "torque", "--bandwidths", "0.1,2"}, "--bandwidths: two bandwidths need"},
           {{"--column", "torque,speed", "--bandwidths", "0.1"}, "expected two positive"},
           {{"--column", "torque,speed,x"}, "--column: expected one column or two"}}) {
    std::vector<std::string> command{
        "density", "--input", in, "--missing", "skip", "--output", (dir / "out.csv").string()};
    command.insert(command.end(), args.begin(), args.end());
    const ProcessResult r = RunRepmon(command);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
  }
}

// repmon distance --column a,b: the library's 2-D distance on one grid covering both files.
TEST(DistanceCommand2D, GivesTheLibrarysDistanceOnASharedGrid) {
  ScratchDir dir("distance2d");
  Eigen::VectorXd x, y;
  const auto a = dir.Write("a.csv", PairsCsv(x, y));
  std::ostringstream shifted;
  shifted << "torque,speed\n";
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    shifted << FormatNumber(x(k) + 0.3) << ',' << FormatNumber(y(k)) << '\n';
  }
  const auto b = dir.Write("b.csv", shifted.str());
  const ProcessResult r =
      RunRepmon({"distance", "--input", a.string(), "--reference", b.string(), "--column",
                 "torque,speed", "--missing", "skip", "--grid-size", "64"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  const std::vector<monitor::PairedSamples> sets = {{x, y}, {(x.array() + 0.3).matrix(), y}};
  const auto estimates = monitor::EstimateOnSharedGrid2D(sets, {}, 64);
  EXPECT_EQ(json["value"].get<double>(), monitor::Distance2D(estimates[0], estimates[1]));
  EXPECT_GT(json["value"].get<double>(), 0.1);
  EXPECT_EQ(json["grid_size"], nlohmann::json::array({64, 64}));

  const ProcessResult w1 =
      RunRepmon({"distance", "--input", a.string(), "--reference", b.string(), "--column",
                 "torque,speed", "--missing", "skip", "--metric", "wasserstein"});
  EXPECT_EQ(w1.exit_code, 2) << w1.err;
  EXPECT_NE(w1.err.find("--metric: needs a CDF"), std::string::npos) << w1.err;
}

// A long log of 12 executions of (torque, speed) pairs; from execution 8 on the torque grows with
// the speed (a viscous friction rising), the speed distribution unchanged.
std::string PairedLogCsv(std::vector<monitor::PairedSamples>& executions) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream csv;
  csv << "run,tau,dphi\n";
  for (int j = 0; j < 12; ++j) {
    const double viscous = j < 8 ? 0.01 : 0.01 + 0.004 * (j - 7);
    monitor::PairedSamples s{Eigen::VectorXd(500), Eigen::VectorXd(500)};
    for (Eigen::Index k = 0; k < 500; ++k) {
      s.y(k) = 40.0 * normal(rng);
      s.x(k) = viscous * s.y(k) + 0.1 * normal(rng);
      csv << j << ',' << FormatNumber(s.x(k)) << ',' << FormatNumber(s.y(k)) << '\n';
    }
    executions.push_back(s);
  }
  return csv.str();
}

TEST(MonitorCommand2D, GivesTheLibrarysPipelineOnThePairs) {
  ScratchDir dir("monitor2d");
  std::vector<monitor::PairedSamples> executions;
  const auto input = dir.Write("log.csv", PairedLogCsv(executions));
  const ProcessResult r =
      RunRepmon({"monitor", "--input", input.string(), "--value-column", "tau,dphi",
                 "--group-column", "run", "--grid-size", "64", "--threshold", "0.05", "--output",
                 (dir / "out.csv").string(), "--summary", (dir / "summary.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  monitor::PipelineOptions options;
  options.grid.grid_size = 64;
  options.threshold = 0.05;
  const monitor::PipelineResult expected = monitor::MonitorExecutions2D(executions, options);
  const auto table = experiments::ReadCsv(dir / "out.csv");
  ASSERT_EQ(table.RowCount(), 12u);
  const Eigen::VectorXd distance = table.NumericColumn(table.ColumnIndex("distance_to_reference"));
  const Eigen::VectorXd cusum = table.NumericColumn(table.ColumnIndex("cusum"));
  for (Eigen::Index j = 0; j < 12; ++j) {
    EXPECT_EQ(distance(j), expected.distance_to_reference(j)) << j;
    if (j > 0) {
      EXPECT_EQ(cusum(j), expected.cusum.statistic(j - 1)) << j;
    }
  }
  // The change starts at execution 8: no alarm before it, one after.
  const Eigen::VectorXd alarm = table.NumericColumn(table.ColumnIndex("alarm"));
  EXPECT_EQ(alarm.head(8).sum(), 0.0);
  EXPECT_GT(alarm.tail(4).sum(), 0.0);
  const auto summary = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  EXPECT_EQ(summary["value_columns"], (nlohmann::json{"tau", "dphi"}));
  EXPECT_EQ(summary["grid"]["size"], 64);
  EXPECT_EQ(summary["grid_y"]["size"], 64);
  EXPECT_EQ(summary["grid_y"]["lower"].get<double>(), expected.tasks[0].grid_y->lower);
}

TEST(MonitorCommand2D, FlagsA2DEstimateCannotTakeAreRefused) {
  ScratchDir dir("monitor2d_flags");
  std::vector<monitor::PairedSamples> executions;
  const auto input = dir.Write("log.csv", PairedLogCsv(executions));
  const std::vector<std::string> base = {
      "monitor",        "--input", input.string(), "--value-column",        "tau,dphi",
      "--group-column", "run",     "--output",     (dir / "o.csv").string()};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--speed-column", "dphi"}, "--speed-column: two value columns take no weighting"},
      {{"--weighting", "sech-tanh"}, "--weighting: two value columns take no weighting"},
      {{"--state", (dir / "s.json").string()}, "--state: online monitoring keeps 1-D"},
      {{"--bandwidth", "sj"}, "--bandwidth: two columns take the normal reference rule"},
      {{"--grid-size", "auto"}, "--grid-size: auto is for one column"},
      {{"--metric", "wasserstein"}, "--metric: wasserstein needs a CDF"},
  };
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = RunRepmon(args);
    EXPECT_EQ(r.exit_code, 2) << extra[0];
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.csv")) << extra[0];
    EXPECT_FALSE(std::filesystem::exists(dir / "s.json")) << extra[0];
  }
}

}  // namespace
}  // namespace repmon::testing
