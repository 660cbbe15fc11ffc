#include "repmon/experiments/csv.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>

#include "repmon/error.hpp"
#include "repmon/experiments/shortest_double.hpp"
#include "repmon/experiments/table_blocks.hpp"
#include "table_columns.hpp"

namespace repmon::experiments {
namespace {

/// One record's cells (RFC 4180: a quoted cell may hold separators, doubled quotes and line
/// breaks). Reads further lines from `in` while a quote is open; `line_number` follows them.
/// Unquoted cells are trimmed of spaces and tabs (but not of a tab that separates).
std::vector<std::string> SplitRecord(std::string line, std::istream& in, std::size_t& line_number,
                                     const std::string& source, char separator) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;      // inside quotes
  bool was_quoted = false;  // this cell began with a quote
  std::size_t i = 0;
  std::size_t quote_line = 0, quote_column = 0;  // where the open quote began
  const auto fail = [&](const std::string& message, std::size_t at_line, std::size_t at_column) {
    throw InputError(
        message,
        ErrorPlace{source, static_cast<long>(at_line), static_cast<long>(at_column), {}, {}});
  };
  const auto blank = [separator](char c) { return (c == ' ' || c == '\t') && c != separator; };
  auto finish_cell = [&]() {
    if (!was_quoted) {
      std::size_t first = 0, last = cell.size();
      while (first < last && blank(cell[first])) ++first;
      while (last > first && blank(cell[last - 1])) --last;
      cell = cell.substr(first, last - first);
    }
    cells.push_back(std::move(cell));
    cell.clear();
    was_quoted = false;
  };
  const auto only_blanks = [&]() {
    for (char c : cell) {
      if (!blank(c)) return false;
    }
    return true;
  };
  while (true) {
    if (i == line.size()) {
      if (!quoted) break;
      std::string next;
      if (!std::getline(in, next)) fail("a quoted cell is not closed", quote_line, quote_column);
      ++line_number;
      if (!next.empty() && next.back() == '\r') next.pop_back();
      cell += '\n';
      line = std::move(next);
      i = 0;
      continue;
    }
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"' && !was_quoted && only_blanks()) {
      quoted = was_quoted = true;
      quote_line = line_number;
      quote_column = i + 1;
      cell.clear();
    } else if (c == separator) {
      finish_cell();
    } else if (was_quoted && !blank(c)) {
      fail("text after a closing quote", line_number, i + 1);
    } else if (!was_quoted) {
      cell += c;
    }
    ++i;
  }
  finish_cell();
  return cells;
}

/// Column names must be unique, or a name would pick one column silently.
void CheckHeader(const std::vector<std::string>& header, const std::string& source,
                 std::size_t line) {
  std::set<std::string> names;
  for (const std::string& name : header) {
    if (!names.insert(name).second) {
      throw InputError("column '" + EchoText(name) + "' appears twice in the header",
                       ErrorPlace{source, static_cast<long>(line), 0, {}, {}});
    }
  }
}

/// A decimal number as strtod reads one, whole cell: an optional sign, digits with an optional
/// point and exponent. (from_chars takes no '+'; one is allowed here, but not "+-1".)
bool ParseDouble(std::string_view text, double& value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && (*begin == '-' || *begin == '+')) return false;
  }
  auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && begin != end;
}

char SeparatorOf(CsvDelimiter delimiter) {
  switch (delimiter) {
    case CsvDelimiter::kSemicolon:
      return ';';
    case CsvDelimiter::kTab:
      return '\t';
    default:
      return ',';
  }
}

/// The delimiter that occurs most often outside quotes in the header line (',' on a tie or none).
CsvDelimiter DetectDelimiter(std::string_view header_line) {
  std::size_t commas = 0, semicolons = 0, tabs = 0;
  bool quoted = false;
  for (char c : header_line) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    commas += c == ',';
    semicolons += c == ';';
    tabs += c == '\t';
  }
  if (semicolons > commas && semicolons >= tabs) return CsvDelimiter::kSemicolon;
  if (tabs > commas && tabs > semicolons) return CsvDelimiter::kTab;
  return CsvDelimiter::kComma;
}

/// Splits a line without quotes at `separator` into views, trimmed of blanks.
void SplitPlainLine(std::string_view line, char separator, std::vector<std::string_view>& cells) {
  cells.clear();
  const auto trimmed = [separator](std::string_view cell) {
    const auto blank = [separator](char c) { return (c == ' ' || c == '\t') && c != separator; };
    while (!cell.empty() && blank(cell.front())) cell.remove_prefix(1);
    while (!cell.empty() && blank(cell.back())) cell.remove_suffix(1);
    return cell;
  };
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    if (end == std::string_view::npos) {
      cells.push_back(trimmed(line.substr(start)));
      return;
    }
    cells.push_back(trimmed(line.substr(start, end - start)));
    start = end + 1;
  }
}

}  // namespace

/// Fills a CsvTable record by record; the only code that touches its storage.
class CsvTableBuilder {
 public:
  CsvTableBuilder(CsvTable& table, const CsvReadOptions& options)
      : table_(table), options_(options) {}

  void SetHeader(std::vector<std::string> header, std::size_t line) {
    CheckHeader(header, table_.source, line);
    table_.header = std::move(header);
    table_.columns_.assign(table_.header.size(), {});
    if (options_.columns.empty()) return;
    for (auto& column : table_.columns_) column.kept = false;
    for (const std::string& name : options_.columns) {
      table_.columns_[table_.ColumnIndex(name)].kept = true;
    }
  }

  template <typename Cells>
  void AddRow(const Cells& cells, std::size_t line) {
    if (cells.size() != table_.header.size()) {
      throw InputError(table_.source + ":" + std::to_string(line) + ": expected " +
                       std::to_string(table_.header.size()) + " cells as in the header, found " +
                       std::to_string(cells.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      CsvTable::ColumnText& column = table_.columns_[c];
      if (!column.kept) continue;
      column.text.append(cells[c]);
      column.ends.push_back(Narrow(column.text.size(), line));
    }
    table_.line_numbers_.push_back(Narrow(line, line));
  }

 private:
  /// Offsets and line numbers are 32-bit; kMaxCsvFileBytes keeps them so, checked all the same.
  std::uint32_t Narrow(std::size_t value, std::size_t line) const {
    if (value > UINT32_MAX) {
      throw InputError("the file is too large to read (more than 4 GiB in one column)",
                       ErrorPlace{table_.source, static_cast<long>(line), 0, {}, {}});
    }
    return static_cast<std::uint32_t>(value);
  }

  CsvTable& table_;
  const CsvReadOptions& options_;
};

CsvDelimiter ParseCsvDelimiter(const std::string& text) {
  if (text == "auto") return CsvDelimiter::kAuto;
  if (text == "," || text == "comma") return CsvDelimiter::kComma;
  if (text == ";" || text == "semicolon") return CsvDelimiter::kSemicolon;
  if (text == "tab" || text == "\t") return CsvDelimiter::kTab;
  throw InputError("expected auto, ',', ';' or tab, found '" + EchoText(text) + "'");
}

std::string ToString(CsvDelimiter delimiter) {
  switch (delimiter) {
    case CsvDelimiter::kAuto:
      return "auto";
    case CsvDelimiter::kSemicolon:
      return ";";
    case CsvDelimiter::kTab:
      return "tab";
    case CsvDelimiter::kComma:
      break;
  }
  return ",";
}

std::string_view CsvTable::Cell(std::size_t row, std::size_t column) const {
  const ColumnText& text = columns_[column];
  if (!text.kept) {
    throw InternalError("CSV column '" + header[column] + "' was read without its text");
  }
  if (text.pending) std::call_once(*text.made, [&] { text.MakeText(source, header[column]); });
  const std::size_t begin = row == 0 ? 0 : text.ends[row - 1];
  return std::string_view(text.text).substr(begin, text.ends[row] - begin);
}

void CsvTable::ColumnText::MakeText(const std::string& file, const std::string& name) const {
  text.reserve(numbers.size() * 8);
  ends.reserve(numbers.size());
  for (const double value : numbers) {
    char buffer[kShortestDoubleRoom];
    if (integers) {  // exact: AppendInteger keeps texts for any value beyond 2^53
      text.append(buffer,
                  std::to_chars(buffer, buffer + sizeof buffer, static_cast<long long>(value)).ptr);
    } else if (!std::isnan(value)) {
      text.append(buffer, WriteShortestDouble(buffer, value));
    }
    if (text.size() > UINT32_MAX) {
      throw InputError("column '" + EchoText(name) + "' has more than 4 GiB of text",
                       ErrorPlace::File(file));
    }
    ends.push_back(static_cast<std::uint32_t>(text.size()));
  }
}

CsvTable CsvTable::SelectRows(const std::vector<std::size_t>& rows) const {
  CsvTable out;
  out.source = source;
  out.header = header;
  out.delimiter = delimiter;
  out.columns_.resize(columns_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    out.columns_[c].kept = columns_[c].kept;
    if (!columns_[c].kept) continue;
    if (!columns_[c].numbers.empty()) {
      for (const std::size_t r : rows) out.columns_[c].numbers.push_back(columns_[c].numbers[r]);
    }
    if (columns_[c].pending) {  // its text made from the selected numbers when asked for
      out.columns_[c].pending = true;
      out.columns_[c].integers = columns_[c].integers;
      continue;
    }
    for (const std::size_t r : rows) {
      out.columns_[c].text += Cell(r, c);
      out.columns_[c].ends.push_back(static_cast<std::uint32_t>(out.columns_[c].text.size()));
    }
  }
  for (const std::size_t r : rows) out.line_numbers_.push_back(line_numbers_[r]);
  out.from_columns_ = from_columns_;
  return out;
}

std::vector<std::string> CsvTable::Row(std::size_t row) const {
  std::vector<std::string> cells(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (columns_[c].kept) cells[c] = std::string(Cell(row, c));
  }
  return cells;
}

std::size_t CsvTable::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ThrowNoColumn(source, name, header);
}

void ThrowNoColumn(const std::string& source, const std::string& name,
                   const std::vector<std::string>& columns) {
  std::string present;
  for (const auto& column : columns) present += (present.empty() ? "" : ", ") + column;
  throw InputError(source + ": no column '" + EchoText(name) + "' (columns: " + EchoText(present) +
                   ")");
}

std::size_t CsvTable::FirstNumericColumn() const {
  // Decided on the first data row, so that a bad cell further down is reported by its place
  // rather than hiding the column.
  double value = 0.0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (IsKept(c) && ParseDouble(Cell(0, c), value)) return c;
  }
  throw InputError(source + ": no numeric column; name one with --column");
}

MissingCells ParseMissingCells(const std::string& text) {
  if (text == "error") return MissingCells::kError;
  if (text == "skip") return MissingCells::kNaN;
  throw InputError("expected error or skip, found '" + EchoText(text) + "'");
}

std::string ToString(MissingCells missing) {
  return missing == MissingCells::kNaN ? "skip" : "error";
}

bool IsMissingCell(std::string_view cell) {
  std::string lower(cell);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower.empty() || lower == "na" || lower == "n/a" || lower == "nan" || lower == "null" ||
         lower == "none";
}

Eigen::VectorXd CsvTable::NumericColumn(std::size_t column, MissingCells missing) const {
  if (!columns_[column].numbers.empty()) return StoredNumbers(column, missing);
  Eigen::VectorXd values(static_cast<Eigen::Index>(RowCount()));
  for (std::size_t r = 0; r < RowCount(); ++r) {
    double value = 0.0;
    const std::string_view cell = Cell(r, column);
    if (missing == MissingCells::kNaN && cell.size() <= 4 && IsMissingCell(cell)) {
      values(static_cast<Eigen::Index>(r)) = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (!ParseDouble(cell, value)) {
      throw InputError(
          "column '" + header[column] + "': expected a number, found '" + EchoText(cell) + "'",
          PlaceOf(r));
    }
    if (!std::isfinite(value)) {
      throw InputError("column '" + header[column] + "': expected a finite number, found '" +
                           EchoText(cell) + "'",
                       PlaceOf(r));
    }
    values(static_cast<Eigen::Index>(r)) = value;
  }
  return values;
}

Eigen::VectorXd CsvTable::StoredNumbers(std::size_t column, MissingCells missing) const {
  const std::vector<double>& numbers = columns_[column].numbers;
  Eigen::VectorXd values(static_cast<Eigen::Index>(numbers.size()));
  for (std::size_t r = 0; r < numbers.size(); ++r) {
    const double value = numbers[r];
    if (std::isnan(value) && missing == MissingCells::kError) {
      throw InputError("column '" + header[column] + "': a missing value (NaN)", PlaceOf(r));
    }
    if (std::isinf(value)) {
      throw InputError(
          "column '" + header[column] + "': expected a finite number, found " + FormatNumber(value),
          PlaceOf(r));
    }
    values(static_cast<Eigen::Index>(r)) = value;
  }
  return values;
}

std::vector<std::string> CsvTable::TextColumn(std::size_t column) const {
  std::vector<std::string> values;
  values.reserve(RowCount());
  for (std::size_t r = 0; r < RowCount(); ++r) values.emplace_back(Cell(r, column));
  return values;
}

CsvBlockReader::CsvBlockReader(std::istream& in, std::string source, CsvReadOptions options)
    : in_(in), options_(std::move(options)) {
  layout_.source = std::move(source);
  layout_.delimiter = options_.delimiter;
  std::string line;
  if (!ReadLine(line)) throw InputError(layout_.source + ": the file is empty");
  if (layout_.delimiter == CsvDelimiter::kAuto) layout_.delimiter = DetectDelimiter(line);
  const std::size_t record_line = line_number_;
  CsvTableBuilder builder(layout_, options_);
  builder.SetHeader(
      SplitRecord(line, in_, line_number_, layout_.source, SeparatorOf(layout_.delimiter)),
      record_line);
}

bool CsvBlockReader::ReadLine(std::string& line) {
  while (std::getline(in_, line)) {
    ++line_number_;
    bytes_ += line.size() + 1;
    if (bytes_ > kMaxCsvFileBytes) {  // a file that said it was smaller, as /proc's do
      throw InputError("the file has more than the " + std::to_string(kMaxCsvFileBytes) +
                           " bytes repmon reads (docs/limits.md)",
                       ErrorPlace::File(layout_.source));
    }
    if (line_number_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] != '#') return true;
  }
  if (in_.bad()) {
    throw InputError("cannot read the file (" + std::string(std::strerror(errno)) + ")",
                     ErrorPlace::File(layout_.source));
  }
  at_end_ = true;
  return false;
}

CsvTable CsvBlockReader::Next(std::size_t max_rows) {
  CsvTable table = layout_;  // the header and which columns keep their text, no rows
  CsvTableBuilder builder(table, options_);
  const char separator = SeparatorOf(table.delimiter);
  std::string line;
  std::vector<std::string_view> plain_cells;
  while (table.RowCount() < max_rows && !at_end_ && ReadLine(line)) {
    const std::size_t record_line = line_number_;
    if (line.find('"') == std::string::npos) {
      SplitPlainLine(line, separator, plain_cells);  // the common case, without copies
      builder.AddRow(plain_cells, record_line);
    } else {
      builder.AddRow(SplitRecord(line, in_, line_number_, table.source, separator), record_line);
    }
  }
  return table;
}

CsvTable ParseCsv(std::istream& in, const std::string& source, const CsvReadOptions& options) {
  CsvBlockReader reader(in, source, options);
  CsvTable table = reader.Next(std::numeric_limits<std::size_t>::max());
  if (table.RowCount() == 0)
    throw InputError(table.source + ": the file has a header but no data rows");
  return table;
}

CsvTable ReadCsv(const std::filesystem::path& path, const CsvReadOptions& options) {
  CheckInputFile(path, kMaxCsvFileBytes);
  CsvTable table = OpenCsvBlocks(path, options)->Next(std::numeric_limits<std::size_t>::max());
  if (table.RowCount() == 0)
    throw InputError(table.source + ": the file has a header but no data rows");
  return table;
}

Eigen::VectorXd ReadNumericColumn(const CsvTable& table, const std::string& name) {
  return table.NumericColumn(table.ColumnOrFirstNumeric(name));
}

std::string FormatNumber(double value) {
  char buffer[kShortestDoubleRoom];
  return std::string(buffer, WriteShortestDouble(buffer, value));
}

std::string CsvCell(const nlohmann::json& value) {
  std::string text;
  if (value.is_number()) {
    text = value.is_number_integer() ? value.dump() : FormatNumber(value.get<double>());
  } else if (value.is_string()) {
    text = value.get<std::string>();
  } else {
    text = value.dump();
  }
  // Quoted when it holds a separator, a quote or a line break, or begins or ends with a space
  // (a reader trims unquoted cells).
  const bool padded = !text.empty() && (std::isspace(static_cast<unsigned char>(text.front())) ||
                                        std::isspace(static_cast<unsigned char>(text.back())));
  if (!padded && text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

namespace {

/// The length of the valid UTF-8 sequence at text[i] (of a printable character), or 0.
std::size_t PrintableUtf8Length(std::string_view text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  if (lead < 0x80) return (lead >= 0x20 && lead != 0x7F) || lead == '\t' ? 1 : 0;
  const std::size_t length = lead >= 0xC2 && lead < 0xE0   ? 2
                             : lead >= 0xE0 && lead < 0xF0 ? 3
                             : lead >= 0xF0 && lead < 0xF5 ? 4
                                                           : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  const auto second = static_cast<unsigned char>(text[i + 1]);
  if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second >= 0xA0) ||
      (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second >= 0x90)) {
    return 0;  // overlong, a surrogate, or beyond U+10FFFF
  }
  return length;
}

}  // namespace

namespace {

/// Each character of `text` as a message shows it, the first `most` of them and one more (to
/// tell whether there were more).
std::vector<std::string> ShownCharacters(std::string_view text, std::size_t most) {
  std::vector<std::string> characters;
  for (std::size_t i = 0; i < text.size() && characters.size() <= most;) {
    if (const std::size_t length = PrintableUtf8Length(text, i); length > 0) {
      characters.emplace_back(text.substr(i, length));
      i += length;
      continue;
    }
    static constexpr char kHex[] = "0123456789abcdef";
    const auto byte = static_cast<unsigned char>(text[i++]);
    characters.push_back(std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0xF]);
  }
  return characters;
}

}  // namespace

std::string PrintableText(std::string_view text) {
  std::string shown;
  for (const std::string& character : ShownCharacters(text, text.size())) shown += character;
  return shown;
}

std::string EchoText(std::string_view text) {
  const std::vector<std::string> characters = ShownCharacters(text, 80);
  const bool cut = characters.size() > 80;
  std::string echo;
  for (std::size_t k = 0; k < (cut ? 77 : characters.size()); ++k) echo += characters[k];
  return cut ? echo + "..." : echo;
}

bool AppendUtf8(char32_t point, std::string& text) {
  if (point > 0x10FFFF || (point >= 0xD800 && point < 0xE000)) return false;
  if (point < 0x80) {
    text += static_cast<char>(point);
  } else if (point < 0x800) {
    text += static_cast<char>(0xC0 | (point >> 6));
    text += static_cast<char>(0x80 | (point & 0x3F));
  } else if (point < 0x10000) {
    text += static_cast<char>(0xE0 | (point >> 12));
    text += static_cast<char>(0x80 | ((point >> 6) & 0x3F));
    text += static_cast<char>(0x80 | (point & 0x3F));
  } else {
    text += static_cast<char>(0xF0 | (point >> 18));
    text += static_cast<char>(0x80 | ((point >> 12) & 0x3F));
    text += static_cast<char>(0x80 | ((point >> 6) & 0x3F));
    text += static_cast<char>(0x80 | (point & 0x3F));
  }
  return true;
}

namespace {

constexpr double kExactIntegers = 9007199254740992.0;  // 2^53

/// Appends an integer to `column`: its double and, once some value is at 2^53 or beyond,
/// every row's exact text. The rows before the first such value are all below it, so their
/// doubles give their texts.
template <typename Integer>
void AppendIntegerTo(TableColumn& column, Integer value) {
  column.integers = true;
  const auto as_double = static_cast<double>(value);
  const bool exact = !column.texts.empty() || std::abs(as_double) >= kExactIntegers;
  if (exact && column.texts.empty()) {
    for (const double earlier : column.numbers) {
      column.texts.push_back(std::to_string(static_cast<long long>(earlier)));
    }
  }
  if (exact) column.texts.push_back(std::to_string(value));
  column.numbers.push_back(as_double);
}

/// AppendIntegerTo of each value; while no text is kept and every value is below 2^53 (the
/// common case: counters, cycle ids), only their doubles, in one pass.
template <typename Integer>
void AppendIntegersTo(TableColumn& column, const Integer* values, std::size_t count) {
  const bool small = column.texts.empty() && std::all_of(values, values + count, [](Integer v) {
                       return std::abs(static_cast<double>(v)) < kExactIntegers;
                     });
  if (!small) {
    for (std::size_t k = 0; k < count; ++k) AppendIntegerTo(column, values[k]);
    return;
  }
  if (count > 0) column.integers = true;
  for (std::size_t k = 0; k < count; ++k) column.numbers.push_back(static_cast<double>(values[k]));
}

}  // namespace

void TableColumn::AppendInteger(std::int64_t value) {
  AppendIntegerTo(*this, value);
}
void TableColumn::AppendUnsigned(std::uint64_t value) {
  AppendIntegerTo(*this, value);
}
void TableColumn::AppendIntegers(const std::int64_t* values, std::size_t count) {
  AppendIntegersTo(*this, values, count);
}
void TableColumn::AppendUnsigneds(const std::uint64_t* values, std::size_t count) {
  AppendIntegersTo(*this, values, count);
}

CsvTable TableFromColumns(std::string source, std::vector<TableColumn> columns,
                          const CsvReadOptions& options, std::size_t first_row) {
  CsvTable table;
  table.source = std::move(source);
  table.from_columns_ = true;
  const ErrorPlace place = ErrorPlace::File(table.source);
  if (columns.empty()) throw InputError("the table has no columns", place);
  std::vector<std::string> names;
  for (const TableColumn& column : columns) names.push_back(column.name);
  CsvTableBuilder(table, options).SetHeader(std::move(names), 0);
  std::vector<std::pair<std::string_view, std::uint64_t>> lengths;
  for (const TableColumn& column : columns) lengths.emplace_back(column.name, column.size());
  const std::size_t rows = CheckColumnLengths(lengths, table.source);
  if (rows > UINT32_MAX - first_row) throw InputError("the table has more than 2^32 rows", place);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    TableColumn& column = columns[c];
    CsvTable::ColumnText& stored = table.columns_[c];
    if (!stored.kept) continue;
    if (column.numeric) stored.numbers = std::move(column.numbers);
    if (column.texts.empty()) {  // made from the numbers when a cell is asked for
      stored.pending = true;
      stored.integers = column.integers;
      continue;
    }
    for (std::size_t r = 0; r < rows; ++r) {
      stored.text += column.texts[r];
      if (stored.text.size() > UINT32_MAX) {
        throw InputError("column '" + EchoText(column.name) + "' has more than 4 GiB of text",
                         place);
      }
      stored.ends.push_back(static_cast<std::uint32_t>(stored.text.size()));
    }
  }
  table.line_numbers_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r)
    table.line_numbers_[r] = static_cast<std::uint32_t>(first_row + r);
  return table;
}

}  // namespace repmon::experiments
