// The table at a location, in whichever format the file is (by content), and what the columnar
// readers share.

#include "repmon/experiments/table_input.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <fstream>

#include "repmon/error.hpp"
#include "repmon/experiments/file_io.hpp"
#include "table_columns.hpp"

namespace repmon::experiments {
namespace {

bool IsFile(const std::filesystem::path& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

/// The first `count` bytes of `path` (fewer when it is shorter).
std::string FirstBytes(const std::filesystem::path& path, std::size_t count) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return bytes;
}

const std::string_view kHdf5Signature("\x89HDF\r\n\x1a\n", 8);

/// Whether HDF5's signature is at 0 or at 512, 1024, 2048 ... within `head` (a user block).
bool HasHdf5Signature(const std::string& head) {
  for (std::size_t at = 0; at + kHdf5Signature.size() <= head.size(); at = at == 0 ? 512 : 2 * at) {
    if (head.compare(at, kHdf5Signature.size(), kHdf5Signature) == 0) return true;
  }
  return false;
}

/// The kind of a binary file repmon does not read, by its signature, or "" for none known.
std::string ForeignKind(const std::string& head) {
  struct Signature {
    std::string_view bytes;
    const char* kind;
  };
  static const std::array<Signature, 8> kSignatures{{
      {std::string_view("PAR1", 4), "a Parquet file"},
      {std::string_view("PK\x03\x04", 4), "a zip archive (xlsx, docx and ods files are zips)"},
      {std::string_view("SQLite format 3\0", 16), "an SQLite database"},
      {std::string_view("%PDF", 4), "a PDF document"},
      {std::string_view("\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1", 8), "an OLE file (an old xls)"},
      {std::string_view("ARROW1", 6), "an Arrow file"},
      {std::string_view("\x28\xB5\x2F\xFD", 4), ""},  // zstd: CSV, read by ReadCsv
      {std::string_view("BZh", 3), "a bzip2 file (gzip and zstd are read)"},
  }};
  for (const Signature& signature : kSignatures) {
    if (head.compare(0, signature.bytes.size(), signature.bytes) == 0) return signature.kind;
  }
  if (head.compare(0, 6,
                   std::string_view("\xFD"
                                    "7zXZ\0",
                                    6)) == 0)
    return "an xz file (gzip and zstd are read)";
  return "";
}

}  // namespace

TableLocation ParseTableLocation(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon != std::string::npos && colon > 0 && !IsFile(text) && IsFile(text.substr(0, colon))) {
    return {text.substr(0, colon), text.substr(colon + 1)};
  }
  return {text, {}};
}

TableFormat TableFormatOf(const std::filesystem::path& path) {
  const ErrorPlace place = ErrorPlace::File(path.string());
  if (std::filesystem::is_directory(path)) return TableFormat::kNpyFolder;
  const std::string head = FirstBytes(path, 4096 + 8);
  if (head.rfind("MATLAB 5.0 MAT-file", 0) == 0 || head.rfind("MATLAB 7.3 MAT-file", 0) == 0) {
    return TableFormat::kMat;
  }
  if (HasHdf5Signature(head)) return TableFormat::kHdf5;
  if (const std::string kind = ForeignKind(head); !kind.empty()) {
    throw InputError("is " + kind +
                         ", which repmon does not read (it reads CSV, gzip or zstd CSV, HDF5, MAT "
                         "and a folder of .npy columns)",
                     place);
  }
  const bool compressed = head.rfind("\x1f\x8b", 0) == 0 || head.rfind("\x28\xB5\x2F\xFD", 0) == 0;
  if (!compressed && head.find('\0') != std::string::npos) {
    throw InputError(
        "is a binary file of a kind repmon does not read (it reads CSV, gzip or zstd CSV, HDF5, "
        "MAT and a folder of .npy columns)",
        place);
  }
  return TableFormat::kCsv;
}

CsvTable ReadTable(const std::string& location, const CsvReadOptions& options) {
  const TableLocation where = ParseTableLocation(location);
  if (!std::filesystem::is_directory(where.path)) CheckInputFile(where.path, kMaxCsvFileBytes);
  const TableFormat format = TableFormatOf(where.path);
  if (!where.inside.empty() && format != TableFormat::kHdf5 && format != TableFormat::kMat) {
    throw InputError("names a part ':" + EchoText(where.inside) +
                         "' of a file that has none (only HDF5 and MAT files do)",
                     ErrorPlace::File(where.path.string()));
  }
  switch (format) {
    case TableFormat::kNpyFolder:
      return ReadNpyFolder(where.path, options);
    case TableFormat::kHdf5:
      return ReadHdf5Table(where.path, where.inside, options);
    case TableFormat::kMat:
      return ReadMatTable(where.path, where.inside, options);
    case TableFormat::kCsv:
      break;
  }
  return ReadCsv(where.path, options);
}

std::vector<std::size_t> ChosenColumns(const std::vector<std::string>& names,
                                       const CsvReadOptions& options, const std::string& source) {
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (options.columns.empty() || std::find(options.columns.begin(), options.columns.end(),
                                             names[k]) != options.columns.end()) {
      chosen.push_back(k);
    }
  }
  for (const std::string& wanted : options.columns) {
    if (std::find(names.begin(), names.end(), wanted) == names.end()) {
      ThrowNoColumn(source, wanted, names);
    }
  }
  return chosen;
}

std::uint64_t CheckColumnLengths(
    const std::vector<std::pair<std::string_view, std::uint64_t>>& columns,
    const std::string& source) {
  const ErrorPlace place = ErrorPlace::File(source);
  const std::uint64_t rows = columns.front().second;
  if (rows == 0) throw InputError("the table has no rows", place);
  for (const auto& [name, length] : columns) {
    if (length == rows) continue;
    throw InputError("column '" + EchoText(name) + "' has " + std::to_string(length) +
                         " rows, column '" + EchoText(columns.front().first) + "' " +
                         std::to_string(rows) + " (the columns of a table must have equal lengths)",
                     place);
  }
  return rows;
}

void CheckTableValues(std::uintmax_t values, const std::string& source) {
  if (values > kMaxTableValues) {
    throw InputError("the columns to read hold " + std::to_string(values) +
                         " values, more than the " + std::to_string(kMaxTableValues) +
                         " repmon reads (docs/limits.md)",
                     ErrorPlace::File(source));
  }
}

}  // namespace repmon::experiments
