// The compressed-CSV reader on arbitrary bytes: the input is the file, as a gzip or zstd log
// would arrive (the seeds are real ones; mutations make corrupt, cut-off and odd streams); the
// table read from it is read column by column as the data commands do.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("repmon_compressed_fuzz_" + std::to_string(::getpid()) + ".bin");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    const repmon::experiments::CsvTable table = repmon::experiments::ReadCsv(file);
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      table.TextColumn(c);
      repmon::fuzz::ExpectOnlyInputErrors([&] { table.NumericColumn(c); });
    }
  });
  return 0;
}
