#pragma once
// The HDF5 and MAT fuzz targets: the input is the file (their libraries read from a path), and
// the table read from it is read column by column as the data commands do.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/table_input.hpp"

namespace repmon::fuzz {

inline void ReadColumnarFile(const std::uint8_t* data, std::size_t size, const char* kind) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("repmon_" + std::string(kind) + "_fuzz_" + std::to_string(::getpid()) + ".bin");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ExpectOnlyInputErrors([&] {
    const experiments::CsvTable table = experiments::ReadTable(file.string(), {});
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      table.TextColumn(c);
      ExpectOnlyInputErrors([&] { table.NumericColumn(c); });
    }
  });
}

}  // namespace repmon::fuzz
