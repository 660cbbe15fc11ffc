#pragma once
// `--where COL=V1[,V2...]`: the rows of a log that one phase of a cycle, one joint of a wide log
// or one station fills, kept before anything else reads the log.

#include <string>
#include <string_view>
#include <vector>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// A whole cell as a finite number, as the CSV reader reads one (an optional '+', not "+-1").
bool ParseCellNumber(std::string_view text, double& value);

/// One condition: the cell of `column` equals one of `values` (as text, or as numbers when both
/// read as numbers: "2" matches "2.0").
struct RowFilter {
  std::string column;
  std::vector<std::string> values;

  bool Matches(std::string_view cell) const;
};

/// "COL=V1,V2,..." (InputError naming --where for a missing '=', column or value).
RowFilter ParseRowFilter(const std::string& text);

/// The columns the filters read.
std::vector<std::string> FilterColumns(const std::vector<RowFilter>& filters);

/// The rows of `table` that meet every filter (all of them when there are none), perhaps none;
/// InputError naming the file when a column is missing.
CsvTable MatchingRows(CsvTable table, const std::vector<RowFilter>& filters);

/// InputError: no row of `source` meets every --where condition.
[[noreturn]] void ThrowNoRowMatches(const std::string& source);

/// MatchingRows, and InputError naming the file when no row is left.
CsvTable KeepMatchingRows(CsvTable table, const std::vector<RowFilter>& filters);

}  // namespace repmon::experiments
