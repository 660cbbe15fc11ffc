// A MATLAB file's variable as a table, through matio (v5, and v7.3 by its HDF5 support): a
// numeric matrix, or a scalar struct whose fields are the columns.

#include "repmon/error.hpp"
#include "repmon/experiments/isolated_read.hpp"
#include "mat_layout.hpp"
#include "repmon/experiments/table_input.hpp"
#include "table_columns.hpp"

#ifdef REPMON_HAVE_MATIO
#include <matio.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#endif

namespace repmon::experiments {

#ifndef REPMON_HAVE_MATIO

bool HaveMatio() {
  return false;
}

CsvTable ReadMatTable(const std::filesystem::path& file, const std::string&,
                      const CsvReadOptions&) {
  throw InputError(
      "is a MATLAB file, and this repmon was built without matio (libmatio-dev; README)",
      ErrorPlace::File(file.string()));
}

#else

bool HaveMatio() {
  return true;
}

namespace {

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

/// matio keeps global state (its log function); and its HDF5 side is not thread-safe.
std::mutex& LibraryMutex() {
  static std::mutex mutex;
  return mutex;
}

void Silent(int, char*) {}

std::uint64_t ElementCount(const matvar_t& var) {
  std::uint64_t count = 1;
  for (int d = 0; d < var.rank; ++d) count *= var.dims[d];
  return count;
}

template <typename T>
void Convert(const matvar_t& var, std::uint64_t first, std::uint64_t count, TableColumn& column) {
  const auto* data = static_cast<const T*>(var.data);
  constexpr bool kInteger = std::is_integral_v<T>;
  for (std::uint64_t i = first; i < first + count; ++i) {
    if constexpr (kInteger && std::is_signed_v<T>) {
      column.AppendInteger(data[i]);
    } else if constexpr (kInteger) {
      column.AppendUnsigned(data[i]);
    } else {
      column.numbers.push_back(static_cast<double>(data[i]));
    }
  }
}

/// Elements first ... first + count - 1 of a numeric or logical variable, as numbers.
void AppendNumbers(const matvar_t& var, std::uint64_t first, std::uint64_t count,
                   TableColumn& column, const ErrorPlace& place) {
  if (var.isComplex) throw InputError("is complex; a column holds real numbers", place);
  if (var.data == nullptr && count > 0) throw InputError("has no data (a corrupt file?)", place);
  switch (var.class_type) {
    case MAT_C_DOUBLE:
      return Convert<double>(var, first, count, column);
    case MAT_C_SINGLE:
      return Convert<float>(var, first, count, column);
    case MAT_C_INT8:
      return Convert<std::int8_t>(var, first, count, column);
    case MAT_C_UINT8:
      return Convert<std::uint8_t>(var, first, count, column);
    case MAT_C_INT16:
      return Convert<std::int16_t>(var, first, count, column);
    case MAT_C_UINT16:
      return Convert<std::uint16_t>(var, first, count, column);
    case MAT_C_INT32:
      return Convert<std::int32_t>(var, first, count, column);
    case MAT_C_UINT32:
      return Convert<std::uint32_t>(var, first, count, column);
    case MAT_C_INT64:
      return Convert<std::int64_t>(var, first, count, column);
    case MAT_C_UINT64:
      return Convert<std::uint64_t>(var, first, count, column);
    default:
      throw InputError(
          "is not numeric (a column is a numeric or logical vector, or a cell array of strings)",
          place);
  }
}

/// Whether matio's data size for the variable is that of its class (checked before reading its
/// data as that class's type).
bool SizedAsClass(const matvar_t& var) {
  switch (var.class_type) {
    case MAT_C_DOUBLE:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return var.data_size == 8;
    case MAT_C_SINGLE:
    case MAT_C_INT32:
    case MAT_C_UINT32:
      return var.data_size == 4;
    case MAT_C_INT16:
    case MAT_C_UINT16:
      return var.data_size == 2;
    case MAT_C_INT8:
    case MAT_C_UINT8:
      return var.data_size == 1;
    default:
      return true;
  }
}

/// A char row vector's text (bytes, or UTF-16 code units of the BMP).
std::string CharText(const matvar_t& var, const ErrorPlace& place) {
  std::string text;
  const std::uint64_t count = ElementCount(var);
  if (var.data == nullptr || count == 0) return text;
  if (var.data_size == 1) return std::string(static_cast<const char*>(var.data), count);
  if (var.data_size != 2) throw InputError("holds characters of an unknown width", place);
  const auto* units = static_cast<const std::uint16_t*>(var.data);
  for (std::uint64_t i = 0; i < count; ++i) {
    if (!AppendUtf8(units[i], text))
      throw InputError("holds a character outside the basic plane", place);
  }
  return text;
}

/// The rows of an n x w char matrix as n strings, without MATLAB's padding spaces.
std::vector<std::string> CharMatrixRows(const matvar_t& var, const ErrorPlace& place) {
  const std::size_t rows = var.dims[0], width = var.dims[1];
  if (var.data == nullptr && rows * width > 0)
    throw InputError("has no data (a corrupt file?)", place);
  if (var.data_size != 1 && var.data_size != 2)
    throw InputError("holds characters of an unknown width", place);
  std::vector<std::string> texts(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < width; ++k) {  // column-major
      const std::size_t at = r + k * rows;
      const char32_t unit = var.data_size == 1 ? static_cast<const unsigned char*>(var.data)[at]
                                               : static_cast<const std::uint16_t*>(var.data)[at];
      if (!AppendUtf8(unit, texts[r]))
        throw InputError("holds a character outside the basic plane", place);
    }
    while (!texts[r].empty() && (texts[r].back() == ' ' || texts[r].back() == '\0'))
      texts[r].pop_back();
  }
  return texts;
}

/// A vector variable as one column: numbers; text from a cell array of char vectors, or from a
/// char matrix (a row per string, as MATLAB's char() makes it).
TableColumn VectorColumn(matvar_t& var, std::string name, const ErrorPlace& place) {
  const std::uint64_t count = ElementCount(var);
  TableColumn column;
  column.name = std::move(name);
  if (var.class_type == MAT_C_CHAR && var.rank == 2) {
    column.numeric = false;
    column.texts = CharMatrixRows(var, place);
    return column;
  }
  if (var.rank != 2 || (var.dims[0] != 1 && var.dims[1] != 1 && count > 0)) {
    throw InputError("is not a vector (a struct's fields are the columns, each a vector)", place);
  }
  if (var.class_type == MAT_C_CELL) {
    column.numeric = false;
    for (std::uint64_t i = 0; i < count; ++i) {
      const matvar_t* cell = Mat_VarGetCell(&var, static_cast<int>(i));
      if (cell == nullptr || cell->class_type != MAT_C_CHAR) {
        throw InputError("is a cell array whose cells are not all strings", place);
      }
      column.texts.push_back(CharText(*cell, place));
    }
    return column;
  }
  if (!SizedAsClass(var))
    throw InputError("has data of the wrong size for its class (a corrupt file?)", place);
  AppendNumbers(var, 0, count, column, place);
  return column;
}

/// A matrix as columns name_1 ... name_k (a vector as one column `name`).
std::vector<TableColumn> MatrixColumns(matvar_t& var, const ErrorPlace& place) {
  if (var.rank != 2)
    throw InputError("has " + std::to_string(var.rank) +
                         " dimensions; a table is a matrix or a struct of vectors",
                     place);
  if (var.class_type == MAT_C_CHAR || var.class_type == MAT_C_CELL) {
    throw InputError(
        "is not numeric (a table is a numeric matrix, or a struct whose fields are the columns)",
        place);
  }
  if (var.dims[0] == 1 || var.dims[1] == 1) return {VectorColumn(var, var.name, place)};
  if (!SizedAsClass(var))
    throw InputError("has data of the wrong size for its class (a corrupt file?)", place);
  if (var.dims[1] > kMaxTableColumns)
    throw InputError(
        "has more than " + std::to_string(kMaxTableColumns) + " columns (docs/limits.md)", place);
  std::vector<TableColumn> columns;
  for (std::size_t k = 0; k < var.dims[1]; ++k) {
    TableColumn column;
    column.name = std::string(var.name) + "_" + std::to_string(k + 1);
    AppendNumbers(var, k * var.dims[0], var.dims[0], column, place);  // column-major
    columns.push_back(std::move(column));
  }
  return columns;
}

std::vector<TableColumn> StructColumns(matvar_t& var, const CsvReadOptions& options,
                                       const std::string& source) {
  const ErrorPlace place = ErrorPlace::Pointer(source, var.name);
  if (ElementCount(var) != 1) {
    throw InputError("is a struct array; a table is a scalar struct whose fields are vectors",
                     place);
  }
  const unsigned fields = Mat_VarGetNumberOfFields(&var);
  char* const* field_names = Mat_VarGetStructFieldnames(&var);
  std::vector<std::string> names;
  for (unsigned k = 0; k < fields && field_names != nullptr; ++k)
    names.emplace_back(field_names[k]);
  std::vector<TableColumn> columns;
  for (const std::size_t k : ChosenColumns(names, options, source + ":" + var.name)) {
    matvar_t* field = Mat_VarGetStructFieldByIndex(&var, k, 0);
    const ErrorPlace field_place =
        ErrorPlace::Pointer(source, std::string(var.name) + "." + names[k]);
    if (field == nullptr) throw InputError("cannot read the field (a corrupt file?)", field_place);
    columns.push_back(VectorColumn(*field, names[k], field_place));
  }
  return columns;
}

/// The names of the file's variables, from their headers.
std::vector<std::string> VariableNames(mat_t* mat) {
  std::vector<std::string> names;
  while (MatVar info{Mat_VarReadNextInfo(mat)}) {
    if (info->name != nullptr) names.emplace_back(info->name);
    if (names.size() > kMaxTableColumns) break;
  }
  Mat_Rewind(mat);
  return names;
}

/// The columns, read in this process (ReadMatTable runs this in a child).
std::vector<TableColumn> MatColumns(const std::filesystem::path& file, const std::string& wanted,
                                    const CsvReadOptions& options) {
  const std::lock_guard<std::mutex> lock(LibraryMutex());
  Mat_LogInitFunc("repmon", Silent);
  const std::string source = file.string();
  CheckMatLayout(source);  // before matio allocates what the headers declare
  const MatFile mat{Mat_Open(source.c_str(), MAT_ACC_RDONLY)};
  if (mat == nullptr)
    throw InputError("cannot open the MATLAB file (a corrupt or cut-off file?)",
                     ErrorPlace::File(source));
  std::string name = wanted;
  if (name.empty()) {
    const std::vector<std::string> names = VariableNames(mat.get());
    if (names.empty())
      throw InputError("holds no variable that matio can read (an empty or corrupt file?)",
                       ErrorPlace::File(source));
    if (names.size() != 1) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError("holds " + std::to_string(names.size()) + " variables (" + EchoText(list) +
                           "); name one as " + source + ":<variable>",
                       ErrorPlace::File(source));
    }
    name = names.front();
  }
  const ErrorPlace place = ErrorPlace::Pointer(source, name);
  const MatVar info{Mat_VarReadInfo(mat.get(), name.c_str())};
  if (info == nullptr) throw InputError("the file has no variable of this name", place);
  CheckTableValues(std::max<std::uint64_t>(Mat_VarGetSize(info.get()) / 8, ElementCount(*info)),
                   source);
  const MatVar var{Mat_VarRead(mat.get(), name.c_str())};
  if (var == nullptr) throw InputError("cannot read the variable (a corrupt file?)", place);
  std::vector<TableColumn> columns;
  if (var->class_type == MAT_C_STRUCT) {
    columns = StructColumns(*var, options, source);
  } else {
    std::vector<TableColumn> all = MatrixColumns(*var, place);
    std::vector<std::string> names;
    for (const TableColumn& column : all) names.push_back(column.name);
    for (const std::size_t k : ChosenColumns(names, options, source + ":" + name))
      columns.push_back(std::move(all[k]));
  }
  return columns;
}

}  // namespace

CsvTable ReadMatTable(const std::filesystem::path& file, const std::string& wanted,
                      const CsvReadOptions& options) {
  std::vector<TableColumn> columns =
      ReadIsolated(file.string(), "matio", [&] { return MatColumns(file, wanted, options); });
  return TableFromColumns(file.string() + (wanted.empty() ? "" : ":" + wanted), std::move(columns),
                          options);
}

#endif

}  // namespace repmon::experiments
