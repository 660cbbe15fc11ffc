// The HDF5 table reader on arbitrary bytes (seeds: small tables written by h5py).

#include "columnar_file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  repmon::fuzz::ReadColumnarFile(data, size, "hdf5");
  return 0;
}
