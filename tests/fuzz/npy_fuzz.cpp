// The .npy column reader on arbitrary bytes (the seeds are columns `repmon simulate --format npy`
// writes; mutations make cut-off, mis-typed and mis-shaped arrays and odd headers).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "repmon/experiments/table_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    std::vector<repmon::experiments::TableColumn> columns;
    columns.push_back(repmon::experiments::ParseNpyColumn(bytes, "x", "fuzz.npy"));
    const repmon::experiments::CsvTable table =
        repmon::experiments::TableFromColumns("fuzz", std::move(columns), {});
    table.TextColumn(0);
    repmon::fuzz::ExpectOnlyInputErrors([&] { table.NumericColumn(0); });
  });
  return 0;
}
