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

  bool Matches(std::string_view cell) const { return MatchingValue(cell) < values.size(); }
  /// The index in `values` of the value `cell` equals, or values.size() when none.
  std::size_t MatchingValue(std::string_view cell) const;
};

/// "COL=V1,V2,..." (InputError naming --where for a missing '=', column or value).
RowFilter ParseRowFilter(const std::string& text);

/// The columns the filters read.
std::vector<std::string> FilterColumns(const std::vector<RowFilter>& filters);

/// The --where filters of a run, applied to its log whole or block by block. Besides the rows
/// that meet every filter it notes which values occur in their columns at all, so that a value
/// no row has (a typo, a phase the log lacks) is refused rather than silently matching nothing.
class RowSelection {
 public:
  explicit RowSelection(std::vector<RowFilter> filters);

  /// The rows of `table` that meet every filter (all of them when there are none), perhaps
  /// none; InputError naming the file when a filter's column is missing.
  CsvTable Keep(CsvTable table);
  /// Once every row has gone through Keep: InputError naming `source` and the flag for a value
  /// that occurs on no row, or when no row was kept.
  void CheckEveryValueOccurred(const std::string& source) const;

 private:
  std::vector<RowFilter> filters_;
  std::vector<std::vector<bool>> occurred_;  ///< per filter, per value
  std::size_t kept_ = 0;
};

/// The rows of `table` that meet every filter, checked as RowSelection does for a whole log.
CsvTable KeepMatchingRows(CsvTable table, const std::vector<RowFilter>& filters);

}  // namespace repmon::experiments
