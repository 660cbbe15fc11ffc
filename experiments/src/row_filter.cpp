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

std::size_t RowFilter::MatchingValue(std::string_view cell) const {
  double number = 0.0;
  const bool numeric = ParseCellNumber(cell, number);
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (cell == values[k]) return k;
    double wanted = 0.0;
    if (numeric && ParseCellNumber(values[k], wanted) && number == wanted) return k;
  }
  return values.size();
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

RowSelection::RowSelection(std::vector<RowFilter> filters) : filters_(std::move(filters)) {
  for (const RowFilter& f : filters_) occurred_.emplace_back(f.values.size(), false);
}

CsvTable RowSelection::Keep(CsvTable table) {
  if (filters_.empty()) {
    kept_ += table.RowCount();
    return table;
  }
  std::vector<std::size_t> columns;
  for (const RowFilter& f : filters_) columns.push_back(table.ColumnIndex(f.column));
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < table.RowCount(); ++r) {
    bool keep = true;
    for (std::size_t f = 0; f < filters_.size(); ++f) {
      const std::size_t value = filters_[f].MatchingValue(table.Cell(r, columns[f]));
      keep = keep && value < filters_[f].values.size();
      if (value < filters_[f].values.size()) occurred_[f][value] = true;
    }
    if (keep) rows.push_back(r);
  }
  kept_ += rows.size();
  return rows.size() == table.RowCount() ? table : table.SelectRows(rows);
}

void RowSelection::CheckEveryValueOccurred(const std::string& source) const {
  for (std::size_t f = 0; f < filters_.size(); ++f) {
    for (std::size_t k = 0; k < filters_[f].values.size(); ++k) {
      if (occurred_[f][k]) continue;
      throw InputError("no row has '" + EchoText(filters_[f].values[k]) + "' in column '" +
                           EchoText(filters_[f].column) + "' (a misspelt value?)",
                       ErrorPlace{source, 0, 0, {}, "--where"});
    }
  }
  if (kept_ == 0) {
    throw InputError("no row matches every --where condition", ErrorPlace::File(source));
  }
}

CsvTable KeepMatchingRows(CsvTable table, const std::vector<RowFilter>& filters) {
  RowSelection selection(filters);
  const std::string source = table.source;
  CsvTable kept = selection.Keep(std::move(table));
  selection.CheckEveryValueOccurred(source);
  return kept;
}

}  // namespace repmon::experiments
