// The MATLAB-file table reader on arbitrary bytes (seeds: small v5 files, plain and compressed).

#include "columnar_file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  repmon::fuzz::ReadColumnarFile(data, size, "mat");
  return 0;
}
