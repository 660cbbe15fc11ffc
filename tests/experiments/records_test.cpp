// CSV both ways (what CsvCell writes, ReadCsv reads), the error family's places, case records
// through JSON, and the study plan's limits.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "repmon/error.hpp"
#include "repmon/experiments/case_record.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/experiments/sweep.hpp"

namespace repmon::experiments {
namespace {

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("repmon_records_test_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(Csv, ReadsBackWhatCsvCellWrites) {
  const std::vector<nlohmann::json> values = {
      "plain",      "a,b",      "say \"hi\"",
      "two\nlines", " padded ", 1.5,
      42,           "",         nlohmann::json::array({1, 2})};
  std::string header, row;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) {
      header.append(",");
      row.append(",");
    }
    header.append("c").append(std::to_string(i));
    row.append(CsvCell(values[i]));
  }
  const auto path = WriteTemp("roundtrip.csv", header + "\n" + row + "\nlast,,,,,,,,\n");
  const CsvTable table = ReadCsv(path);
  ASSERT_EQ(table.RowCount(), 2u);
  const std::vector<std::string> expected = {"plain", "a,b", "say \"hi\"", "two\nlines", " padded ",
                                             "1.5",   "42",  "",           "[1,2]"};
  EXPECT_EQ(table.Row(0), expected);
  EXPECT_EQ(table.LineOf(0), 2u);
  EXPECT_EQ(table.LineOf(1), 4u);  // the quoted line break took line 3
  std::filesystem::remove(path);
}

TEST(Csv, UnquotedCellsAreTrimmedAndQuotedOnesKept) {
  const auto path = WriteTemp("trim.csv", "a,b\n  1 , \" 2 \" \n");
  const CsvTable table = ReadCsv(path);
  EXPECT_EQ(table.Row(0), (std::vector<std::string>{"1", " 2 "}));
  std::filesystem::remove(path);
}

TEST(Csv, AnOpenQuoteOrTextAfterAClosingQuoteIsAnError) {
  for (const std::string text : {"a\n\"open\n", "a\n\"x\"y\n"}) {
    const auto path = WriteTemp("bad.csv", text);
    try {
      ReadCsv(path);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, path.string());
      EXPECT_EQ(e.where().line, 2);
      EXPECT_GT(e.where().column, 0);
    }
    std::filesystem::remove(path);
  }
}

// Numbers are read as strtod reads a whole decimal cell: signs once, no hex, no words.
TEST(Csv, NumbersAreReadAsStrtodReadsThem) {
  const auto path = WriteTemp("numbers.csv", "x\n+1.5\n-2\n.5\n1e3\n1.\n");
  const Eigen::VectorXd x = ReadNumericColumn(ReadCsv(path), "x");
  ASSERT_EQ(x.size(), 5);
  EXPECT_EQ(x(0), 1.5);
  EXPECT_EQ(x(1), -2.0);
  EXPECT_EQ(x(2), 0.5);
  EXPECT_EQ(x(3), 1000.0);
  EXPECT_EQ(x(4), 1.0);
  for (const char* bad : {"+-1", "--1", "1,5x", "0x10", "inf", "nan", "1e400", "one"}) {
    const auto file = WriteTemp("bad_number.csv", std::string("x\n\"") + bad + "\"\n");
    EXPECT_THROW(ReadNumericColumn(ReadCsv(file), "x"), InputError) << bad;
  }
  std::filesystem::remove(path);
}

// The same table written with each delimiter reads the same, told or detected.
TEST(Csv, SemicolonsAndTabsReadAsCommas) {
  const std::string comma = "id,x,note\na,1.5,\"p;q\"\nb,-2,\"r\ts\"\n";
  const CsvTable expected = ReadCsv(WriteTemp("comma.csv", comma));
  for (const auto& [separator, delimiter] :
       {std::pair{';', CsvDelimiter::kSemicolon}, std::pair{'\t', CsvDelimiter::kTab}}) {
    std::string text = comma;
    bool quoted = false;
    for (char& c : text) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) c = separator;
    }
    const auto path = WriteTemp("delimited.csv", text);
    for (const CsvDelimiter given : {delimiter, CsvDelimiter::kAuto}) {
      const CsvTable table = ReadCsv(path, CsvReadOptions{{}, given});
      EXPECT_EQ(table.delimiter, delimiter);
      EXPECT_EQ(table.header, expected.header);
      ASSERT_EQ(table.RowCount(), 2u);
      EXPECT_EQ(table.Row(0), expected.Row(0)) << separator;
      EXPECT_EQ(table.Row(1), expected.Row(1)) << separator;
    }
    // Told the wrong delimiter, the header is one column.
    EXPECT_EQ(ReadCsv(path, CsvReadOptions{{}, CsvDelimiter::kComma}).header.size(), 1u);
    std::filesystem::remove(path);
  }
  EXPECT_EQ(ParseCsvDelimiter(";"), CsvDelimiter::kSemicolon);
  EXPECT_EQ(ParseCsvDelimiter(ToString(CsvDelimiter::kTab)), CsvDelimiter::kTab);
  EXPECT_THROW(ParseCsvDelimiter("|"), InputError);
}

// Reading only some columns keeps their cells exactly; the others still count their cells.
TEST(Csv, KeptColumnsReadAsInTheWholeTable) {
  const auto path = WriteTemp("kept.csv", "a,b,c\n1,\"x,y\",3\n4,\"multi\nline\",6\n 7 ,8,9\n");
  const CsvTable whole = ReadCsv(path);
  const CsvTable some = ReadCsv(path, CsvReadOptions{{"c", "a"}, CsvDelimiter::kComma});
  EXPECT_TRUE(some.IsKept(0));
  EXPECT_FALSE(some.IsKept(1));
  ASSERT_EQ(some.RowCount(), whole.RowCount());
  for (std::size_t r = 0; r < whole.RowCount(); ++r) {
    EXPECT_EQ(some.Cell(r, 0), whole.Cell(r, 0));
    EXPECT_EQ(some.Cell(r, 2), whole.Cell(r, 2));
    EXPECT_EQ(some.LineOf(r), whole.LineOf(r));
  }
  EXPECT_EQ(whole.Cell(1, 1), "multi\nline");
  EXPECT_EQ(some.LineOf(2), 5u);
  EXPECT_THROW(some.Cell(0, 1), InternalError);
  EXPECT_THROW(ReadCsv(path, CsvReadOptions{{"d"}, CsvDelimiter::kComma}), InputError);
  const auto ragged = WriteTemp("ragged.csv", "a,b\n1,2\n3\n");
  try {
    ReadCsv(ragged, CsvReadOptions{{"a"}, CsvDelimiter::kComma});
    ADD_FAILURE() << "a short row in an unkept column was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: expected 2 cells"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  std::filesystem::remove(ragged);
}

TEST(ErrorFamily, WhatComposesThePlaceAndTheMessage) {
  const InputError e("expected a number", ErrorPlace{"data.csv", 4, 7, "", "tau1"});
  EXPECT_EQ(std::string(e.what()), "data.csv:4:7: tau1: expected a number");
  EXPECT_EQ(e.message(), "expected a number");
  EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
  const InputError pointer("unknown key", ErrorPlace::Pointer("study.json", "/density/x"));
  EXPECT_EQ(std::string(pointer.what()), "study.json: /density/x: unknown key");
  EXPECT_EQ(std::string(InputError("bare").what()), "bare");
}

TEST(ErrorFamily, InFillsOnlyWhatIsUnknown) {
  const InputError inner("no spread", ErrorPlace::Parameter("bandwidth"));
  const InputError placed = inner.In(ErrorPlace::File("log.csv"));
  EXPECT_EQ(std::string(placed.what()), "log.csv: bandwidth: no spread");
  const InputError kept = placed.In(ErrorPlace::File("other.csv"));
  EXPECT_EQ(kept.where().file, "log.csv");
  const SolverError solver("CV_TOO_MUCH_WORK");
  EXPECT_EQ(solver.kind(), ErrorKind::kSolverFailure);
  EXPECT_EQ(solver.In(ErrorPlace::Parameter("execution 3")).where().parameter, "execution 3");
}

TEST(CaseRecord, RoundTripsThroughJsonWithNonFiniteFiguresAsNull) {
  CaseRecord record;
  record.case_index = 12;
  record.seed = 18446744073709551615ull;
  record.status = CaseStatus::kFailed;
  record.message = "pd-wear: execution 3 failed: CV_TOO_MUCH_WORK";
  record.figures = {{"pd_raw", 0.25}, {"spearman", std::nan("")}, {"big", 1e300}};
  record.seconds = 0.1 + 0.2;
  record.executions = 401;
  const nlohmann::ordered_json json = record;
  EXPECT_TRUE(json["figures"]["spearman"].is_null());
  const CaseRecord back = nlohmann::ordered_json::parse(json.dump()).get<CaseRecord>();
  EXPECT_EQ(back.case_index, 12);
  EXPECT_EQ(back.seed, record.seed);
  EXPECT_FALSE(back.ok());
  EXPECT_EQ(back.message, record.message);
  ASSERT_EQ(back.figures.size(), 3u);
  EXPECT_EQ(back.figures[0].name, "pd_raw");
  EXPECT_EQ(back.figures[0].value, 0.25);
  EXPECT_TRUE(std::isnan(back.figures[1].value));
  EXPECT_EQ(back.figures[2].value, 1e300);
  EXPECT_EQ(back.seconds, record.seconds);  // shortest round-trip text
  EXPECT_EQ(back.executions, 401);
  EXPECT_THROW(nlohmann::ordered_json::parse(R"({"case": 1})").get<CaseRecord>(), InputError);
}

TEST(RandomStreams, NoStreamIdIsAnExecutionIndexOrAnotherStream) {
  EXPECT_GE(kMixStream, static_cast<std::uint64_t>(kMaxPlannedExecutions));
  EXPECT_GE(kPilotStream, static_cast<std::uint64_t>(kMaxPlannedExecutions));
  EXPECT_TRUE(kMixStream < kPilotStream || kMixStream >= kPilotStream + kMaxPilotTasks);
}

}  // namespace
}  // namespace repmon::experiments
