// `repmon score` through the program, on a fleet small enough to count by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "process.hpp"

namespace repmon::testing {
namespace {

// Two streams, rows interleaved as a monitor's output of two robots would not be but a user's
// merged table may be. X: faulty from its execution 3, alarms on 1 (healthy) and 4; Y: healthy,
// an alarm on 2.
constexpr const char* kTable =
    "robot,execution,distance_to_reference,increment,cusum,alarm,result\n"
    "X,0,0,,0,0,OK\n"
    "Y,0,0,,0,0,OK\n"
    "X,1,0.1,0.2,0.5,1,OK\n"
    "Y,1,0.1,0.1,0.1,0,OK\n"
    "X,2,0.1,0.1,0.1,0,OK\n"
    "Y,2,0.2,0.5,0.6,1,OK\n"
    "X,3,0.2,0.3,0.2,0,NOK\n"
    "Y,3,0.1,0.2,0,0,OK\n"
    "X,4,0.3,0.4,0.9,1,NOK\n"
    "X,5,0.3,0.2,0.3,0,NOK\n";

TEST(ScoreCommand, EveryFigureOfAHandCountedFleet) {
  ScratchDir dir("score_hand");
  const auto input = dir.Write("monitored.csv", kTable);
  const ProcessResult r =
      RunRepmon({"score", "--input", input.string(), "--stream-column", "robot", "--label-column",
                 "result", "--fault-values", "NOK", "--within", "1", "--output",
                 (dir / "streams.csv").string(), "--summary", (dir / "score.json").string(),
                 "--executions", (dir / "executions.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each execution as scored, its position counted within its stream.
  EXPECT_EQ(ReadFile(dir / "executions.csv"),
            "robot,position,faulty,alarm,cusum\n"
            "X,0,0,0,0\nY,0,0,0,0\nX,1,0,1,0.5\nY,1,0,0,0.1\nX,2,0,0,0.1\nY,2,0,1,0.6\n"
            "X,3,1,0,0.2\nY,3,0,0,0\nX,4,1,1,0.9\nX,5,1,0,0.3\n");
  EXPECT_EQ(ReadFile(dir / "streams.csv"),
            "robot,executions,healthy,faulty,false_alarms,false_alarms_per_1000,first_fault,"
            "first_alarm,delay,detected_within,alarmed_by_first_fault\n"
            "X,6,3,3,1,333.3333333333333,3,1,1,1,1\n"
            "Y,4,4,0,1,250,,2,,0,0\n");
  const auto summary = nlohmann::json::parse(ReadFile(dir / "score.json"));
  const auto& fleet = summary["fleet"];
  EXPECT_EQ(fleet["streams"], 2);
  EXPECT_EQ(fleet["healthy_executions"], 7);
  EXPECT_EQ(fleet["false_alarms"], 2);
  EXPECT_DOUBLE_EQ(fleet["false_alarms_per_1000"].get<double>(), 2000.0 / 7.0);
  EXPECT_EQ(fleet["faulty_streams"], 1);
  EXPECT_EQ(fleet["detected_within"], 1);
  EXPECT_EQ(fleet["alarmed_by_first_fault"], 1);
  EXPECT_EQ(fleet["healthy_streams_that_alarmed"], 1);
  EXPECT_EQ(fleet["delay"]["median"], 1.0);
  // ROC areas over executions, P(faulty > healthy) + P(tie) / 2 counted pair by pair:
  // CUSUM, faulty {0.2, 0.9, 0.3} against healthy {0, 0.5, 0.1, 0, 0.1, 0.6, 0}: 17 of 21;
  // increment (the first executions have none), {0.3, 0.4, 0.2} against {0.2, 0.1, 0.1, 0.5,
  // 0.2}: 4 + 4 + (2 + 2/2) = 11 of 15.
  EXPECT_DOUBLE_EQ(summary["auc"]["cusum"].get<double>(), 17.0 / 21.0);
  EXPECT_EQ(summary["auc"]["statistic"], "increment");
  EXPECT_DOUBLE_EQ(summary["auc"]["statistic_auc"].get<double>(), 11.0 / 15.0);
  // A numeric rule on a label gives the same as the text rule it amounts to.
  const auto numbered = dir.Write("numbered.csv", [] {
    std::string text = kTable;
    for (std::size_t at; (at = text.find(",NOK")) != std::string::npos;) text.replace(at, 4, ",1");
    for (std::size_t at; (at = text.find(",OK")) != std::string::npos;) text.replace(at, 3, ",0");
    return text;
  }());
  const ProcessResult by_number =
      RunRepmon({"score", "--input", numbered.string(), "--stream-column", "robot", "--fault-if",
                 "result>=0.5", "--within", "1"});
  ASSERT_EQ(by_number.exit_code, 0) << by_number.err;
  EXPECT_EQ(by_number.out, ReadFile(dir / "streams.csv"));
}

TEST(ScoreCommand, BadRulesAndTablesAreRefusedInOneLine) {
  ScratchDir dir("score_bad");
  const auto input = dir.Write("monitored.csv", kTable);
  const std::vector<std::vector<std::string>> cases = {
      {"--fault-if", "state>=1"},      // no such column
      {"--fault-if", "result>=high"},  // not a number
      {"--fault-if", "result>=1"},     // labels are not numbers
      {"--label-column", "result"},    // values missing
      {},                              // no rule at all
      {"--label-column", "result", "--fault-values", "NOK", "--within", "-1"},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args = {"score", "--input", input.string(), "--output",
                                     (dir / "out.csv").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = RunRepmon(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
  }
  const auto bad_flag = dir.Write("flag.csv", "execution,cusum,alarm,result\n0,0,yes,OK\n");
  const ProcessResult r = RunRepmon(
      {"score", "--input", bad_flag.string(), "--label-column", "result", "--fault-values", "NOK"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("flag.csv:2: column 'alarm': expected an alarm flag 0 or 1"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace repmon::testing
