// The CSV reader on arbitrary bytes: every column as numbers and as text, and the first numeric
// column, as the data commands use them; the first byte picks the delimiter, and the table is
// read a second time keeping only its first column.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using repmon::experiments::CsvDelimiter;
  using repmon::experiments::CsvReadOptions;
  if (size == 0) return 0;
  const CsvDelimiter delimiters[] = {CsvDelimiter::kAuto, CsvDelimiter::kComma,
                                     CsvDelimiter::kSemicolon, CsvDelimiter::kTab};
  const CsvDelimiter delimiter = delimiters[data[0] % 4];
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    std::istringstream in(text);
    const repmon::experiments::CsvTable table =
        repmon::experiments::ParseCsv(in, "fuzz.csv", CsvReadOptions{{}, delimiter});
    std::istringstream again(text);
    const repmon::experiments::CsvTable first = repmon::experiments::ParseCsv(
        again, "fuzz.csv", CsvReadOptions{{table.header.front()}, delimiter});
    first.TextColumn(0);
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      table.TextColumn(c);
      repmon::fuzz::ExpectOnlyInputErrors([&] { table.NumericColumn(c); });
    }
    repmon::experiments::ReadNumericColumn(table, "");
  });
  return 0;
}
