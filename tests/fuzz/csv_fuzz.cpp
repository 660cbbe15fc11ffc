// The CSV reader on arbitrary bytes: every column as numbers and as text, and the first numeric
// column, as the data commands use them.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    const repmon::experiments::CsvTable table = repmon::experiments::ParseCsv(in, "fuzz.csv");
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      table.TextColumn(c);
      repmon::fuzz::ExpectOnlyInputErrors([&] { table.NumericColumn(c); });
    }
    repmon::experiments::ReadNumericColumn(table, "");
  });
  return 0;
}
