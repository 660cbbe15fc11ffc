#pragma once
// Reading and writing the plain CSV tables repmon's commands take and give.

#include <Eigen/Core>
#include <filesystem>
#include <istream>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>
#include "repmon/error.hpp"
#include "repmon/experiments/file_io.hpp"

namespace repmon::experiments {

/// A CSV file read as text: one header row, then data rows; blank lines and lines starting with
/// '#' are skipped. Cells may be quoted as RFC 4180 has it (what CsvCell writes reads back).
struct CsvTable {
  std::string source;  ///< file name, for error messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line_numbers;  ///< 1-based line of each row in the file

  /// The file and line of row `row`, for an error about it.
  ErrorPlace PlaceOf(std::size_t row) const {
    return ErrorPlace{source, static_cast<long>(line_numbers[row]), 0, {}, {}};
  }

  /// Index of the column `name`; throws InputError naming the file and the columns present.
  std::size_t ColumnIndex(const std::string& name) const;
  /// The first column whose first data cell parses as a number.
  std::size_t FirstNumericColumn() const;
  /// Every cell of `column` as a finite number; throws InputError naming file, line and column.
  Eigen::VectorXd NumericColumn(std::size_t column) const;
  /// Every cell of `column` as text.
  std::vector<std::string> TextColumn(std::size_t column) const;
};

/// Reads `path` (a regular file of at most kMaxCsvFileBytes); throws InputError when it cannot be
/// opened, is empty, has no data rows, or a row has a different number of cells from the header.
CsvTable ReadCsv(const std::filesystem::path& path);
/// The same from a stream; `source` names it in messages.
CsvTable ParseCsv(std::istream& in, const std::string& source);

/// The column named `name`, or the first numeric one when `name` is empty.
Eigen::VectorXd ReadNumericColumn(const CsvTable& table, const std::string& name);

/// A JSON value as one CSV cell: numbers shortest round-trip, strings bare, anything else as
/// compact JSON; quoted (RFC 4180) when ReadCsv would otherwise read it differently.
std::string CsvCell(const nlohmann::json& value);

/// Shortest text that reads back as the same double ("%.17g" trimmed by to_chars).
std::string FormatNumber(double value);

}  // namespace repmon::experiments
