#pragma once
// What the columnar readers (npy, HDF5, MAT) share: which columns to read, the limit on what
// they decode.

#include <cstdint>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// Indices into `names` (a file's columns, in its order) of the columns `options` asks for, all
/// of them when it asks for none; InputError listing `names` when one asked for is not there.
std::vector<std::size_t> ChosenColumns(const std::vector<std::string>& names,
                                       const CsvReadOptions& options, const std::string& source);

/// InputError unless `values` (decoded so far, or announced) is within kMaxTableValues.
void CheckTableValues(std::uintmax_t values, const std::string& source);

}  // namespace repmon::experiments
