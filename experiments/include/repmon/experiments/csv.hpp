#pragma once
// Reading and writing the plain CSV tables repmon's commands take and give.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/file_io.hpp"

namespace repmon::experiments {

/// What separates the cells of a record. kAuto picks, from the header line, whichever of
/// ',' ';' and tab occurs most often outside quotes (',' when none does).
enum class CsvDelimiter { kAuto, kComma, kSemicolon, kTab };

/// "auto", ",", ";" or "tab" (also "comma", "semicolon"); InputError otherwise.
CsvDelimiter ParseCsvDelimiter(const std::string& text);
/// The delimiter's name as ParseCsvDelimiter takes it ("," for kComma).
std::string ToString(CsvDelimiter delimiter);

/// What a numeric column does with a missing cell: empty, or NA, N/A, NaN, null or None (in any
/// case), as spreadsheets, R and pandas write one.
enum class MissingCells {
  kError,  ///< InputError naming the cell
  kNaN,    ///< read as NaN, for the caller to leave out (`--missing skip`)
};

/// "error" or "skip" (kNaN); InputError otherwise.
MissingCells ParseMissingCells(const std::string& text);
std::string ToString(MissingCells missing);

/// Whether `cell` is one of the spellings of a missing value above.
bool IsMissingCell(std::string_view cell);

struct CsvReadOptions {
  /// Only these columns keep their text (each must be in the header); empty keeps every column.
  /// A log's other columns are checked for their count of cells but not stored, so that memory
  /// follows the columns a command needs, not the file.
  std::vector<std::string> columns;
  CsvDelimiter delimiter = CsvDelimiter::kComma;
};

struct TableColumn;

/// A CSV file read as text: one header row, then data rows; blank lines and lines starting with
/// '#' are skipped. Cells may be quoted as RFC 4180 has it (what CsvCell writes reads back).
/// Each kept column's cells are stored end to end in one string (about the file's bytes for that
/// column plus 4 bytes a cell), not as one string object per cell.
class CsvTable {
 public:
  std::string source;                             ///< file name, for error messages
  std::vector<std::string> header;                ///< every column's name, kept or not
  CsvDelimiter delimiter = CsvDelimiter::kComma;  ///< as used (kAuto resolved)

  std::size_t RowCount() const { return line_numbers_.size(); }
  /// 1-based line of row `row` in a CSV file (its first line when a quoted cell spans several);
  /// in a table read from columns (HDF5, MAT, npy), the 1-based row.
  std::size_t LineOf(std::size_t row) const { return line_numbers_[row]; }
  /// "line N" in a CSV file, "row N" in a table read from columns, for a message about row `row`.
  std::string RowName(std::size_t row) const {
    return (from_columns_ ? "row " : "line ") + std::to_string(line_numbers_[row]);
  }
  /// The file and line (or row) of row `row`, for an error about it.
  ErrorPlace PlaceOf(std::size_t row) const {
    if (from_columns_) return ErrorPlace{source, 0, 0, {}, RowName(row)};
    return ErrorPlace{source, static_cast<long>(line_numbers_[row]), 0, {}, {}};
  }
  /// Whether `column`'s text was kept (CsvReadOptions::columns).
  bool IsKept(std::size_t column) const { return columns_[column].kept; }
  /// One cell of a kept column, valid as long as the table.
  std::string_view Cell(std::size_t row, std::size_t column) const;
  /// Every kept cell of row `row` (unkept columns empty), for small tables and tests.
  std::vector<std::string> Row(std::size_t row) const;

  /// Index of the column `name`; throws InputError naming the file and the columns present.
  std::size_t ColumnIndex(const std::string& name) const;
  /// The first kept column whose first data cell parses as a number.
  std::size_t FirstNumericColumn() const;
  /// The column `name`, or FirstNumericColumn() when `name` is empty (the --column default).
  std::size_t ColumnOrFirstNumeric(const std::string& name) const {
    return name.empty() ? FirstNumericColumn() : ColumnIndex(name);
  }
  /// Every cell of `column` as a finite number; throws InputError naming file, line and column
  /// (missing cells too, unless `missing` is kNaN).
  Eigen::VectorXd NumericColumn(std::size_t column,
                                MissingCells missing = MissingCells::kError) const;
  /// Every cell of `column` as text.
  std::vector<std::string> TextColumn(std::size_t column) const;
  /// The table of rows `rows` only (increasing), each keeping its line for messages.
  CsvTable SelectRows(const std::vector<std::size_t>& rows) const;

 private:
  friend class CsvTableBuilder;
  friend CsvTable TableFromColumns(std::string source, std::vector<TableColumn> columns,
                                   const CsvReadOptions& options, std::size_t first_row);
  struct ColumnText {
    bool kept = true;
    /// The cells end to end, and where each ends. A floating-point column of a columnar file
    /// has them made from `numbers` when a cell is first asked for (most such columns are only
    /// read as numbers): `pending` until then, under `made` (Cell may be called from threads).
    mutable std::string text;
    mutable std::vector<std::uint32_t> ends;
    /// A numeric column read from a columnar file: its values as stored (NaN where missing),
    /// read by NumericColumn without parsing the text.
    std::vector<double> numbers;
    bool pending = false;
    bool integers = false;  ///< pending text written as integers
    std::unique_ptr<std::once_flag> made = std::make_unique<std::once_flag>();

    ColumnText() = default;
    ColumnText(ColumnText&&) = default;
    ColumnText& operator=(ColumnText&&) = default;
    /// A copy has its own flag; text already made is copied, not made again.
    ColumnText(const ColumnText& other)
        : kept(other.kept),
          text(other.text),
          ends(other.ends),
          numbers(other.numbers),
          pending(other.pending && other.ends.empty() && !other.numbers.empty()),
          integers(other.integers) {}
    ColumnText& operator=(const ColumnText& other) {
      if (this != &other) *this = ColumnText(other);
      return *this;
    }
    void MakeText(const std::string& file, const std::string& name) const;
  };
  Eigen::VectorXd StoredNumbers(std::size_t column, MissingCells missing) const;

  std::vector<ColumnText> columns_;
  std::vector<std::uint32_t> line_numbers_;
  bool from_columns_ = false;
};

/// One column of a table stored by columns (HDF5, MAT, npy), read whole.
struct TableColumn {
  std::string name;
  bool numeric = true;
  std::vector<double> numbers;  ///< a numeric column's values (NaN for a missing one)
  /// A numeric column's cells as text when the file stores integers (exact beyond 2^53), or a
  /// text column's cells; empty for a floating-point column, whose text is its shortest
  /// round-trip form.
  std::vector<std::string> texts;
  /// Every number an integer (its cell written as one, as a CSV holds it, not as a double).
  bool integers = false;
  std::size_t size() const { return numeric ? numbers.size() : texts.size(); }

  /// Appends an integer: its double, and its exact text only once some value is beyond 2^53
  /// (then for every row), so that a column of small integers keeps no strings.
  void AppendInteger(std::int64_t value);
  void AppendUnsigned(std::uint64_t value);
  /// AppendInteger (AppendUnsigned) of each of `count` values in turn, a run of small ones at once.
  void AppendIntegers(const std::int64_t* values, std::size_t count);
  void AppendUnsigneds(const std::uint64_t* values, std::size_t count);
};

/// The table of `columns` as ReadCsv would give it for the same cells, numbers written as
/// FormatNumber writes them (so that a command's output is the same whichever file it read).
/// Only the columns of `options.columns` (all when empty) are kept; the columns must have equal
/// lengths and unique names, and at least one row (InputError naming `source` otherwise). The
/// rows are named from `first_row` on (a block of a larger table starts further down).
CsvTable TableFromColumns(std::string source, std::vector<TableColumn> columns,
                          const CsvReadOptions& options, std::size_t first_row = 1);

/// InputError: `source` has no column `name`, listing the `columns` it has.
[[noreturn]] void ThrowNoColumn(const std::string& source, const std::string& name,
                                const std::vector<std::string>& columns);

/// Reads `path` (a regular file of at most kMaxCsvFileBytes); throws InputError when it cannot be
/// opened, is empty, has no data rows, lacks a requested column, or a row has a different number
/// of cells from the header.
CsvTable ReadCsv(const std::filesystem::path& path, const CsvReadOptions& options = {});
/// The same from a stream; `source` names it in messages.
CsvTable ParseCsv(std::istream& in, const std::string& source, const CsvReadOptions& options = {});

/// A CSV stream read a block of rows at a time, so that a command's memory can follow a block
/// rather than the file: ParseCsv is one block of every row. Each block is a table of its own
/// with the file's header, its rows keeping their lines for messages.
class CsvBlockReader {
 public:
  /// Reads the header from `in`, which must outlive the reader (InputError for a file without
  /// one).
  CsvBlockReader(std::istream& in, std::string source, CsvReadOptions options);
  /// The next rows, at most `max_rows` (none once the file is read).
  CsvTable Next(std::size_t max_rows);
  bool AtEnd() const { return at_end_; }
  /// The header and the delimiter as used, without rows.
  const CsvTable& Layout() const { return layout_; }

 private:
  /// The next line that is neither blank nor a comment; false at the end of the stream.
  bool ReadLine(std::string& line);

  std::istream& in_;
  CsvReadOptions options_;
  CsvTable layout_;
  std::size_t line_number_ = 0;
  std::uintmax_t bytes_ = 0;
  bool at_end_ = false;
};

/// The column named `name`, or the first numeric one when `name` is empty.
Eigen::VectorXd ReadNumericColumn(const CsvTable& table, const std::string& name);

/// A JSON value as one CSV cell: numbers shortest round-trip, strings bare, anything else as
/// compact JSON; quoted (RFC 4180) when ReadCsv would otherwise read it differently.
std::string CsvCell(const nlohmann::json& value);

/// `text` with every byte that is not part of printable UTF-8 (a control character, a binary
/// file's header, a terminal escape) shown as \xNN, so that a message never sends such bytes to
/// a terminal. Tabs stay.
std::string PrintableText(std::string_view text);
/// Appends `point` as UTF-8; false for a surrogate or a value beyond U+10FFFF.
bool AppendUtf8(char32_t point, std::string& text);

/// Text from the input as a message may quote it: PrintableText, at most 80 characters (a 10 MB
/// cell is not echoed whole).
std::string EchoText(std::string_view text);

/// Shortest text that reads back as the same double (std::to_chars).
std::string FormatNumber(double value);

}  // namespace repmon::experiments
