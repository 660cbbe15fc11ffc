#include "repmon/experiments/csv.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <system_error>

#include "repmon/error.hpp"

namespace repmon::experiments {
namespace {

/// One record's cells (RFC 4180: a quoted cell may hold commas, doubled quotes and line
/// breaks). Reads further lines from `in` while a quote is open; `line_number` follows them.
/// Unquoted cells are trimmed of spaces and tabs.
std::vector<std::string> SplitRecord(std::string line, std::istream& in, std::size_t& line_number,
                                     const std::string& source) {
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
  auto finish_cell = [&]() {
    if (!was_quoted) {
      const auto first = cell.find_first_not_of(" \t");
      const auto last = cell.find_last_not_of(" \t");
      cell = first == std::string::npos ? std::string() : cell.substr(first, last - first + 1);
    }
    cells.push_back(std::move(cell));
    cell.clear();
    was_quoted = false;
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
    } else if (c == '"' && cell.find_first_not_of(" \t") == std::string::npos && !was_quoted) {
      quoted = was_quoted = true;
      quote_line = line_number;
      quote_column = i + 1;
      cell.clear();
    } else if (c == ',') {
      finish_cell();
    } else if (was_quoted && c != ' ' && c != '\t') {
      fail("text after a closing quote", line_number, i + 1);
    } else if (!was_quoted) {
      cell += c;
    }
    ++i;
  }
  finish_cell();
  return cells;
}

/// A cell as it may be quoted in a message: at most 80 characters.
std::string Echo(const std::string& cell) {
  return cell.size() <= 80 ? cell : cell.substr(0, 77) + "...";
}

/// Column names must be unique, or a name would pick one column silently.
void CheckHeader(const std::vector<std::string>& header, const std::string& source,
                 std::size_t line) {
  std::set<std::string> names;
  for (const std::string& name : header) {
    if (!names.insert(name).second) {
      throw InputError("column '" + Echo(name) + "' appears twice in the header",
                       ErrorPlace{source, static_cast<long>(line), 0, {}, {}});
    }
  }
}

/// A decimal number as strtod reads one, whole cell: an optional sign, digits with an optional
/// point and exponent. (from_chars takes no '+'; one is allowed here, but not "+-1".)
bool ParseDouble(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && (*begin == '-' || *begin == '+')) return false;
  }
  auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end && begin != end;
}

}  // namespace

std::size_t CsvTable::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  std::string present;
  for (const auto& h : header) present += (present.empty() ? "" : ", ") + h;
  throw InputError(source + ": no column '" + name + "' (columns: " + present + ")");
}

std::size_t CsvTable::FirstNumericColumn() const {
  // Decided on the first data row, so that a bad cell further down is reported by its place
  // rather than hiding the column.
  double value = 0.0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (ParseDouble(rows.front()[c], value)) return c;
  }
  throw InputError(source + ": no numeric column; name one with --column");
}

Eigen::VectorXd CsvTable::NumericColumn(std::size_t column) const {
  Eigen::VectorXd values(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double value = 0.0;
    const std::string& cell = rows[r][column];
    if (!ParseDouble(cell, value)) {
      throw InputError(source + ":" + std::to_string(line_numbers[r]) + ": column '" +
                       header[column] + "': expected a number, found '" + Echo(cell) + "'");
    }
    if (!std::isfinite(value)) {
      throw InputError(source + ":" + std::to_string(line_numbers[r]) + ": column '" +
                       header[column] + "': expected a finite number, found '" + Echo(cell) + "'");
    }
    values(static_cast<Eigen::Index>(r)) = value;
  }
  return values;
}

std::vector<std::string> CsvTable::TextColumn(std::size_t column) const {
  std::vector<std::string> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(row[column]);
  return values;
}

CsvTable ParseCsv(std::istream& in, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::size_t record_line = line_number;
    auto cells = SplitRecord(line, in, line_number, table.source);
    if (table.header.empty()) {
      table.header = std::move(cells);
      CheckHeader(table.header, table.source, record_line);
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw InputError(table.source + ":" + std::to_string(record_line) + ": expected " +
                       std::to_string(table.header.size()) + " cells as in the header, found " +
                       std::to_string(cells.size()));
    }
    table.rows.push_back(std::move(cells));
    table.line_numbers.push_back(record_line);
  }
  if (table.header.empty()) throw InputError(table.source + ": the file is empty");
  if (table.rows.empty())
    throw InputError(table.source + ": the file has a header but no data rows");
  return table;
}

CsvTable ReadCsv(const std::filesystem::path& path) {
  CheckInputFile(path, kMaxCsvFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the file", ErrorPlace::File(path.string()));
  return ParseCsv(in, path.string());
}

Eigen::VectorXd ReadNumericColumn(const CsvTable& table, const std::string& name) {
  return table.NumericColumn(name.empty() ? table.FirstNumericColumn() : table.ColumnIndex(name));
}

std::string FormatNumber(double value) {
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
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

}  // namespace repmon::experiments
