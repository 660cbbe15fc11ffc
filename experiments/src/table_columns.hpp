#pragma once
// What the columnar readers (npy, HDF5, MAT) share: which columns to read, the limit on what
// they decode.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// Indices into `names` (a file's columns, in its order) of the columns `options` asks for, all
/// of them when it asks for none; InputError listing `names` when one asked for is not there.
std::vector<std::size_t> ChosenColumns(const std::vector<std::string>& names,
                                       const CsvReadOptions& options, const std::string& source);

/// The row count of a table whose columns (name, length) these are: InputError naming `source`
/// when it has no rows or the lengths differ.
std::uint64_t CheckColumnLengths(
    const std::vector<std::pair<std::string_view, std::uint64_t>>& columns,
    const std::string& source);

/// InputError unless `values` (decoded so far, or announced) is within kMaxTableValues.
void CheckTableValues(std::uintmax_t values, const std::string& source);

}  // namespace repmon::experiments
