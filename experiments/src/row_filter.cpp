#include "repmon/experiments/row_filter.hpp"

#include <charconv>
#include <cmath>

#include "repmon/error.hpp"

namespace repmon::experiments {

bool ParseCellNumber(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return false;  // "+-1"
  }
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty() &&
         std::isfinite(value);
}

bool RowFilter::Matches(std::string_view cell) const {
  double number = 0.0;
  const bool numeric = ParseCellNumber(cell, number);
  for (const std::string& value : values) {
    if (cell == value) return true;
    double wanted = 0.0;
    if (numeric && ParseCellNumber(value, wanted) && number == wanted) return true;
  }
  return false;
}

RowFilter ParseRowFilter(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size()) {
    throw InputError("expected COLUMN=VALUE[,VALUE...], got '" + text + "'",
                     ErrorPlace::Parameter("--where"));
  }
  RowFilter filter{text.substr(0, equals), {}};
  std::size_t begin = equals + 1;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string value = text.substr(begin, comma - begin);
    if (value.empty()) {
      throw InputError("an empty value in '" + text + "'", ErrorPlace::Parameter("--where"));
    }
    filter.values.push_back(value);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return filter;
}

std::vector<std::string> FilterColumns(const std::vector<RowFilter>& filters) {
  std::vector<std::string> columns;
  for (const RowFilter& f : filters) columns.push_back(f.column);
  return columns;
}

CsvTable MatchingRows(CsvTable table, const std::vector<RowFilter>& filters) {
  if (filters.empty()) return table;
  std::vector<std::size_t> columns;
  for (const RowFilter& f : filters) columns.push_back(table.ColumnIndex(f.column));
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    bool keep = true;
    for (std::size_t f = 0; f < filters.size() && keep; ++f) {
      keep = filters[f].Matches(table.Cell(r, columns[f]));
    }
    if (keep) rows.push_back(r);
  }
  return rows.size() == table.RowCount() ? table : table.SelectRows(rows);
}

void ThrowNoRowMatches(const std::string& source) {
  throw InputError("no row matches every --where condition", ErrorPlace::File(source));
}

CsvTable KeepMatchingRows(CsvTable table, const std::vector<RowFilter>& filters) {
  CsvTable kept = MatchingRows(std::move(table), filters);
  if (kept.RowCount() == 0) ThrowNoRowMatches(kept.source);
  return kept;
}

}  // namespace repmon::experiments
