// The sweep plan (cartesian order, ranges, seeds, nested paths) and the case journal (durable
// records, torn tails, damage).

#include "repmon/experiments/sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/case_journal.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/sim_config.hpp"

namespace repmon::experiments {
namespace {

SweepPlan Plan(const std::string& text) {
  return ParseSweepPlan(nlohmann::json::parse(text), "test.json");
}

TEST(SweepPlan, CasesAreTheCartesianProductWithTheFirstParameterSlowest) {
  const SweepPlan plan = Plan(R"({"study": "pd-wear", "seed": 7, "sweep": {"parameters": [
      {"path": "/a", "values": [1, 2]}, {"path": "/b/c", "values": ["x", "y", "z"]}]}})");
  ASSERT_EQ(plan.CaseCount(), 6);
  for (long k = 0; k < 6; ++k) {
    const auto values = plan.ValuesOf(k);
    EXPECT_EQ(values[0], k / 3 + 1);
    EXPECT_EQ(values[1], std::string(1, static_cast<char>('x' + k % 3)));
    const nlohmann::json config = plan.ConfigOf(k);
    EXPECT_EQ(config["a"], values[0]);
    EXPECT_EQ(config["b"]["c"], values[1]);  // intermediate objects are created
    EXPECT_EQ(config["seed"], ExecutionSeed(7, k));
    EXPECT_FALSE(config.contains("sweep"));
  }
}

TEST(SweepPlan, RangesAreEvenlySpacedWithBothEndsExact) {
  const SweepPlan plan = Plan(R"({"sweep": {"parameters": [
      {"path": "/x", "range": {"start": 0.1, "stop": 0.7, "count": 7}}]}})");
  ASSERT_EQ(plan.CaseCount(), 7);
  for (long k = 0; k < 7; ++k) {
    EXPECT_NEAR(plan.ValuesOf(k)[0].get<double>(), 0.1 + 0.1 * static_cast<double>(k), 1e-15);
  }
  EXPECT_EQ(plan.ValuesOf(0)[0].get<double>(), 0.1);
  EXPECT_EQ(plan.ValuesOf(6)[0].get<double>(), 0.7);
}

TEST(SweepPlan, IntegerRangesGiveIntegersSoTheyCanSweepSeeds) {
  const SweepPlan plan = Plan(R"({"sweep": {"parameters": [
      {"path": "/seed", "range": {"start": 10, "stop": 40, "count": 4}}]}})");
  for (long k = 0; k < 4; ++k) {
    EXPECT_TRUE(plan.ValuesOf(k)[0].is_number_integer()) << k;
    EXPECT_EQ(plan.SeedOf(k), static_cast<std::uint64_t>(10 + 10 * k));
  }
  // A step that is not whole keeps every value a double, even the integral ends.
  const SweepPlan halves = Plan(R"({"sweep": {"parameters": [
      {"path": "/x", "range": {"start": 0, "stop": 1, "count": 3}}]}})");
  EXPECT_TRUE(halves.ValuesOf(0)[0].is_number_float());
  EXPECT_EQ(halves.ValuesOf(1)[0].get<double>(), 0.5);
}

TEST(SweepPlan, SeedsAreCommonOrSweptWhenAskedFor) {
  const SweepPlan common = Plan(R"({"seed": 5, "sweep": {"common_random_numbers": true,
      "parameters": [{"path": "/x", "values": [1, 2, 3]}]}})");
  for (long k = 0; k < 3; ++k) EXPECT_EQ(common.SeedOf(k), 5u);
  const SweepPlan swept =
      Plan(R"({"sweep": {"parameters": [{"path": "/seed", "values": [11, 12]}]}})");
  EXPECT_EQ(swept.SeedOf(0), 11u);
  EXPECT_EQ(swept.ConfigOf(1)["seed"], 12);
  const SweepPlan defaulted = Plan(R"({"sweep": {"parameters": [{"path": "/x", "values": [1]}]}})");
  EXPECT_EQ(defaulted.SeedOf(0), ExecutionSeed(2012, 0));
}

TEST(SweepPlan, CsvCellsQuoteWhatWouldBreakTheRow) {
  EXPECT_EQ(CsvCell(nlohmann::json(0.25)), "0.25");
  EXPECT_EQ(CsvCell(nlohmann::json(3)), "3");
  EXPECT_EQ(CsvCell(nlohmann::json("normal")), "normal");
  EXPECT_EQ(CsvCell(nlohmann::json::parse("[1,2]")), "\"[1,2]\"");
  EXPECT_EQ(CsvCell(nlohmann::json("say \"hi\", twice")), "\"say \"\"hi\"\", twice\"");
  EXPECT_EQ(SweepColumnName("/simulation/disturbances/torque_noise"),
            "simulation.disturbances.torque_noise");
}

TEST(CaseJournal, ChecksumIsFnv1a64) {
  // Published test vectors of 64-bit FNV-1a.
  EXPECT_EQ(JournalChecksum(""), "cbf29ce484222325");
  EXPECT_EQ(JournalChecksum("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(JournalChecksum("foobar"), "85944171f73967e8");
}

class JournalFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device seed;
    path_ = std::filesystem::temp_directory_path() / ("repmon_journal_" + std::to_string(seed()));
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string Content() const {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }
  std::filesystem::path path_;
};

TEST_F(JournalFile, RecordsSurviveReopening) {
  {
    CaseJournal journal(path_);
    EXPECT_TRUE(journal.records().empty());
    journal.Append(R"({"case":0})");
    journal.Append(R"({"case":1})");
  }
  CaseJournal reopened(path_);
  ASSERT_EQ(reopened.records().size(), 2u);
  EXPECT_EQ(reopened.records()[1], R"({"case":1})");
  EXPECT_EQ(reopened.discarded_bytes(), 0u);
  EXPECT_THROW(reopened.Append("two\nlines"), repmon::InternalError);
}

TEST_F(JournalFile, ATornLastRecordIsCutOff) {
  { CaseJournal(path_).Append(R"({"case":0})"); }
  const std::string good = Content();
  for (const std::string& torn :
       {std::string(R"({"case":1,"se)"),                           // no newline
        std::string(R"({"case":1})") + "\t0123456789abcdef\n"}) {  // bad sum
    { std::ofstream(path_, std::ios::app | std::ios::binary) << torn; }
    {
      CaseJournal journal(path_);
      EXPECT_EQ(journal.records().size(), 1u);
      EXPECT_EQ(journal.discarded_bytes(), torn.size());
    }
    EXPECT_EQ(Content(), good) << "the file is cut back to its last good record";
  }
}

TEST_F(JournalFile, DamageBeforeTheLastRecordIsAnError) {
  {
    CaseJournal journal(path_);
    journal.Append(R"({"case":0})");
    journal.Append(R"({"case":1})");
  }
  std::string text = Content();
  text[3] = 'X';  // inside the first record
  { std::ofstream(path_, std::ios::binary | std::ios::trunc) << text; }
  EXPECT_THROW(CaseJournal journal(path_), InputError);
}

}  // namespace
}  // namespace repmon::experiments
