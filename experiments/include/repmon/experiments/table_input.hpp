#pragma once
// A log in any of the forms repmon reads, as one table for the commands: CSV (plain, gzip or
// zstd, by content), an HDF5 group of 1-D datasets, a MATLAB file, or a folder of .npy columns.
// The format is told by the file's first bytes, never by its name; a binary file of a kind
// repmon does not read is named as such.

#include <filesystem>
#include <string>
#include <string_view>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

enum class TableFormat { kCsv, kHdf5, kMat, kNpyFolder };

/// Where a table is: a file or folder, and inside it a group (HDF5, `file.h5:/group`) or a
/// variable (MAT, `file.mat:name`). `text` is split at its last ':' only when the whole of it is
/// not a file and the part before the ':' is.
struct TableLocation {
  std::filesystem::path path;
  std::string inside;  ///< empty: the file's root group, or its only variable
};
TableLocation ParseTableLocation(const std::string& text);

/// By content: a folder is npy columns; HDF5's signature (at 0 or a power-of-two offset from 512,
/// where a MAT 7.3 file has it) is HDF5 or, after MATLAB's text header, MAT; "MATLAB 5.0" is
/// MAT; anything else is CSV (compressed or not). InputError, naming the kind, for Parquet,
/// a zip (xlsx, docx, ...), SQLite, PDF, and for other data with NUL bytes in its first block.
TableFormat TableFormatOf(const std::filesystem::path& path);

/// The decoded columns a table may hold in memory: 4 GiB at 8 bytes a value (the CSV limit,
/// kMaxCsvFileBytes, applied to what a columnar file decodes to), checked from the sizes the file
/// announces before any column is read.
inline constexpr std::uintmax_t kMaxTableValues = kMaxCsvFileBytes / 8;
/// Columns a columnar table may have (a folder's .npy files, a group's datasets, a struct's
/// fields, a matrix's columns).
inline constexpr std::size_t kMaxTableColumns = 100000;
/// Deepest nesting of arrays (cells and structs inside each other) in a MAT file: beyond it the
/// file is refused before matio reads it (its layout check walks the nesting recursively).
inline constexpr int kMaxMatNesting = 32;

/// The table at `location` (see ParseTableLocation) in whichever format it is.
CsvTable ReadTable(const std::string& location, const CsvReadOptions& options);

/// A folder of one-dimensional .npy arrays, one column each, named by their file names (without
/// .npy) in name order; other files are ignored. Numbers of any NumPy integer, float or bool
/// type, text of types U and S.
CsvTable ReadNpyFolder(const std::filesystem::path& folder, const CsvReadOptions& options);
/// One .npy array given as its bytes; `source` names it in messages.
TableColumn ParseNpyColumn(std::string_view bytes, std::string name, const std::string& source);

/// The 1-D datasets of `group` ("/" when empty) in an HDF5 file, one column each, in creation
/// order when the group tracks it, otherwise in name order; other members are ignored. Numbers
/// of any integer or float type, fixed- or variable-length strings.
CsvTable ReadHdf5Table(const std::filesystem::path& file, const std::string& group,
                       const CsvReadOptions& options);

/// A MATLAB v5 or v7.3 file's variable `name` (the only variable when empty): a numeric or
/// logical matrix (a vector is one column named after it, an n x k matrix k columns named
/// name_1 ... name_k), or a struct of equal-length vectors (a column per field, text fields as
/// cell arrays of strings).
CsvTable ReadMatTable(const std::filesystem::path& file, const std::string& name,
                      const CsvReadOptions& options);

/// Whether repmon was built with the HDF5 and matio libraries (README: dependencies).
bool HaveHdf5();
bool HaveMatio();

}  // namespace repmon::experiments
