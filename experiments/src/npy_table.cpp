// A folder of .npy columns (NumPy's format 1.0 to 3.0: a magic string, a Python dict literal
// describing the array, then its bytes), as `repmon simulate --format npy` writes it.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "repmon/error.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/huge_pages.hpp"
#include "repmon/experiments/table_blocks.hpp"
#include "repmon/experiments/table_input.hpp"
#include "table_columns.hpp"

namespace repmon::experiments {
namespace {

struct NpyHeader {
  char byte_order = '<';  ///< '<', '>', '|' (not applicable) or '=' (native, little here)
  char kind = 'f';        ///< f, i, u, b, U or S
  std::size_t item_size = 8;
  std::uint64_t count = 0;
  std::size_t data_offset = 0;
};

/// The quoted value after `'key':` in the header dict, or the unquoted text up to ',' or '}'.
std::string_view DictValue(std::string_view dict, std::string_view key, const ErrorPlace& place) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(key).
  std::string quoted(1, '\'');
  quoted.append(key).append(1, '\'');
  std::size_t at = dict.find(quoted);
  if (at == std::string_view::npos) throw InputError("the .npy header has no " + quoted, place);
  at = dict.find(':', at + quoted.size());
  if (at == std::string_view::npos) throw InputError("the .npy header is malformed", place);
  ++at;
  while (at < dict.size() && dict[at] == ' ') ++at;
  if (at < dict.size() && (dict[at] == '\'' || dict[at] == '"')) {
    const std::size_t end = dict.find(dict[at], at + 1);
    if (end == std::string_view::npos) throw InputError("the .npy header is malformed", place);
    return dict.substr(at + 1, end - at - 1);
  }
  if (at < dict.size() && dict[at] == '(') {
    const std::size_t end = dict.find(')', at);
    if (end == std::string_view::npos) throw InputError("the .npy header is malformed", place);
    return dict.substr(at + 1, end - at - 1);
  }
  const std::size_t end = dict.find_first_of(",}", at);
  return dict.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at);
}

/// The element count of a shape "(n,)", "(n, 1)" or "(1, n)"; a column is one-dimensional.
std::uint64_t CountOfShape(std::string_view shape, const ErrorPlace& place) {
  std::vector<std::uint64_t> sizes;
  std::size_t at = 0;
  while (at < shape.size()) {
    while (at < shape.size() && (shape[at] == ' ' || shape[at] == ',')) ++at;
    if (at == shape.size()) break;
    std::uint64_t size = 0;
    const auto [end, ec] = std::from_chars(shape.data() + at, shape.data() + shape.size(), size);
    if (ec != std::errc())
      throw InputError("the .npy shape '(" + EchoText(shape) + ")' is not a list of sizes", place);
    sizes.push_back(size);
    at = static_cast<std::size_t>(end - shape.data());
  }
  const auto ones = std::count(sizes.begin(), sizes.end(), std::uint64_t{1});
  if (sizes.size() == 1) return sizes[0];
  if (sizes.size() == 2 && ones >= 1) return sizes[0] * sizes[1];
  throw InputError("the array has shape (" + EchoText(shape) + "); a column is one-dimensional",
                   place);
}

/// Where the array's data begins (the magic string, the version, the header's length in 2 bytes
/// for format 1 and 4 after it, then the header), or 0 when `bytes` is too short to say.
std::size_t DataOffset(std::string_view bytes) {
  if (bytes.size() < 8) return 0;
  const std::size_t length_bytes = static_cast<unsigned char>(bytes[6]) == 1 ? 2 : 4;
  if (bytes.size() < 8 + length_bytes) return 0;
  std::size_t length = 0;
  for (std::size_t k = 0; k < length_bytes; ++k) {
    length |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
  }
  return 8 + length_bytes + length;
}

NpyHeader ParseHeader(std::string_view bytes, const ErrorPlace& place) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view("\x93NUMPY", 6)) {
    throw InputError("is not a .npy file (no \\x93NUMPY signature)", place);
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  if (major < 1 || major > 3)
    throw InputError("is a .npy file of format " + std::to_string(major) +
                         ", which repmon does not read (1 to 3)",
                     place);
  NpyHeader header;
  header.data_offset = DataOffset(bytes);
  if (header.data_offset == 0 || header.data_offset > bytes.size())
    throw InputError("the .npy header is cut off", place);
  const std::size_t dict_begins = major == 1 ? 10 : 12;
  const std::string_view dict = bytes.substr(dict_begins, header.data_offset - dict_begins);
  // fortran_order does not matter: a column is one-dimensional (a row or column matrix at most).
  const std::string_view descr = DictValue(dict, "descr", place);
  std::size_t size = 0;
  if (descr.size() < 3 ||
      std::from_chars(descr.data() + 2, descr.data() + descr.size(), size).ec != std::errc() ||
      std::string_view("<>|=").find(descr[0]) == std::string_view::npos ||
      std::string_view("fiubUS").find(descr[1]) == std::string_view::npos || size == 0 ||
      size > 4096) {
    throw InputError(
        "the array's type '" + EchoText(descr) +
            "' is not one repmon reads (numbers of types f, i, u, b; text of types U and S)",
        place);
  }
  header.byte_order = descr[0];
  header.kind = descr[1];
  header.item_size = descr[1] == 'U' ? 4 * size : size;  // U<n>: n UTF-32 code points
  const bool sized = header.kind == 'f' ? size == 2 || size == 4 || size == 8
                     : header.kind == 'i' || header.kind == 'u'
                         ? size == 1 || size == 2 || size == 4 || size == 8
                     : header.kind == 'b' ? size == 1
                                          : true;
  if (!sized || (header.kind == 'f' && size == 2)) {
    throw InputError("the array's type '" + EchoText(descr) + "' is not one repmon reads", place);
  }
  header.count = CountOfShape(DictValue(dict, "shape", place), place);
  return header;
}

/// Element i's bytes in the machine's order.
std::uint64_t RawElement(const char* data, std::size_t size, bool big_endian) {
  std::uint64_t value = 0;
  for (std::size_t k = 0; k < size; ++k) {
    const auto byte = static_cast<unsigned char>(data[big_endian ? size - 1 - k : k]);
    value |= static_cast<std::uint64_t>(byte) << (8 * k);
  }
  return value;
}

/// The first `count` elements at `data`.
void DecodeNumbers(const NpyHeader& header, const char* data, std::uint64_t count,
                   TableColumn& column) {
  const bool big = header.byte_order == '>';
  const std::size_t size = header.item_size;
  ReserveLarge(column.numbers, column.numbers.size() + count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t raw = RawElement(data + i * size, size, big);
    if (header.kind == 'f') {
      column.numbers.push_back(
          size == 8 ? std::bit_cast<double>(raw)
                    : static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw))));
    } else if (header.kind == 'i') {
      const unsigned shift = static_cast<unsigned>(64 - 8 * size);
      column.AppendInteger(static_cast<std::int64_t>(raw << shift) >> shift);  // sign-extended
    } else {
      column.AppendUnsigned(raw);
    }
  }
}

/// UTF-32 code points (type U) or bytes (type S) to UTF-8, without NumPy's trailing NULs.
void DecodeTexts(const NpyHeader& header, const char* data, std::uint64_t count,
                 TableColumn& column, const ErrorPlace& place) {
  column.numeric = false;
  column.texts.resize(count);
  const bool big = header.byte_order == '>';
  const std::size_t points = header.kind == 'U' ? header.item_size / 4 : 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    const char* item = data + i * header.item_size;
    std::string& text = column.texts[i];
    if (header.kind == 'S') {
      text.assign(item, strnlen(item, header.item_size));
      continue;
    }
    for (std::size_t k = 0; k < points; ++k) {
      const auto point = static_cast<char32_t>(RawElement(item + 4 * k, 4, big));
      if (point == 0) break;
      if (!AppendUtf8(point, text))
        throw InputError("text element " + std::to_string(i + 1) + " holds an invalid code point",
                         place);
    }
  }
}

}  // namespace

TableColumn ParseNpyColumn(std::string_view bytes, std::string name, const std::string& source) {
  const ErrorPlace place = ErrorPlace::File(source);
  const NpyHeader header = ParseHeader(bytes, place);
  TableColumn column;
  column.name = std::move(name);
  if (header.count > kMaxTableValues) {
    throw InputError("the array announces " + std::to_string(header.count) +
                         " elements, more than the " + std::to_string(kMaxTableValues) +
                         " a column may have (docs/limits.md)",
                     place);
  }
  if ((bytes.size() - header.data_offset) / header.item_size < header.count) {
    throw InputError("the file is cut off: its header announces " + std::to_string(header.count) +
                         " elements, it holds " +
                         std::to_string((bytes.size() - header.data_offset) / header.item_size),
                     place);
  }
  column.numeric = header.kind != 'U' && header.kind != 'S';
  const char* data = bytes.data() + header.data_offset;
  if (column.numeric) {
    DecodeNumbers(header, data, header.count, column);
  } else {
    DecodeTexts(header, data, header.count, column, place);
  }
  return column;
}

namespace {

/// The folder's .npy files in name order.
std::vector<std::filesystem::path> NpyFiles(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".npy" && entry.is_regular_file())
      files.push_back(entry.path());
    if (files.size() > kMaxTableColumns) {
      throw InputError("the folder has more than " + std::to_string(kMaxTableColumns) +
                           " .npy files (docs/limits.md)",
                       ErrorPlace::File(folder.string()));
    }
  }
  if (error)
    throw InputError("cannot list the folder (" + error.message() + ")",
                     ErrorPlace::File(folder.string()));
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(
        "is a folder without .npy files (a log folder holds one <column>.npy per column)",
        ErrorPlace::File(folder.string()));
  return files;
}

/// The files of the columns `options` asks for, and their names.
std::pair<std::vector<std::filesystem::path>, std::vector<std::string>> ChosenNpyFiles(
    const std::filesystem::path& folder, const CsvReadOptions& options) {
  const std::vector<std::filesystem::path> files = NpyFiles(folder);
  std::vector<std::string> names;
  for (const auto& file : files) names.push_back(file.stem().string());
  std::pair<std::vector<std::filesystem::path>, std::vector<std::string>> chosen;
  for (const std::size_t k : ChosenColumns(names, options, folder.string())) {
    chosen.first.push_back(files[k]);
    chosen.second.push_back(names[k]);
  }
  return chosen;
}

/// One column's file of a folder read in blocks: its header, checked against the file's size.
struct NpyColumnFile {
  std::string name;
  std::string source;
  NpyHeader header;
  std::ifstream in;
};

NpyColumnFile OpenNpyColumn(const std::filesystem::path& path, std::string name) {
  NpyColumnFile column{std::move(name), path.string(), {}, std::ifstream(path, std::ios::binary)};
  const ErrorPlace place = ErrorPlace::File(column.source);
  if (!column.in) throw InputError("cannot open the file", place);
  const std::uintmax_t size = std::filesystem::file_size(path);
  // The header's length is in its first 12 bytes; then the header itself (ParseHeader says
  // what is wrong with a file too short for either).
  std::string prefix(static_cast<std::size_t>(std::min<std::uintmax_t>(size, 12)), '\0');
  column.in.read(prefix.data(), static_cast<std::streamsize>(prefix.size()));
  const std::size_t offset = DataOffset(prefix);
  std::string bytes(offset == 0 ? prefix.size()
                                : static_cast<std::size_t>(std::min<std::uintmax_t>(size, offset)),
                    '\0');
  column.in.seekg(0);
  column.in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!column.in) throw InputError("cannot read the file", place);
  column.header = ParseHeader(bytes, place);
  const std::uint64_t held = (size - column.header.data_offset) / column.header.item_size;
  if (held < column.header.count) {
    throw InputError("the file is cut off: its header announces " +
                         std::to_string(column.header.count) + " elements, it holds " +
                         std::to_string(held),
                     place);
  }
  return column;
}

class NpyFolderBlocks final : public TableBlocks {
 public:
  NpyFolderBlocks(const std::filesystem::path& folder, const CsvReadOptions& options)
      : source_(folder.string()), options_(options) {
    const auto [files, names] = ChosenNpyFiles(folder, options);
    std::uintmax_t values = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
      columns_.push_back(OpenNpyColumn(files[k], names[k]));
      values += columns_.back().header.count;
      CheckTableValues(values, source_);
    }
    std::vector<std::pair<std::string_view, std::uint64_t>> lengths;
    for (const NpyColumnFile& column : columns_)
      lengths.emplace_back(column.name, column.header.count);
    rows_ = CheckColumnLengths(lengths, source_);
    layout_ = TableFromColumns(source_, Read(1), options_).SelectRows({});
  }

  CsvTable Next(std::size_t max_rows) override {
    const std::uint64_t count = std::min<std::uint64_t>(max_rows, rows_ - next_);
    if (count == 0) return layout_;
    CsvTable block = TableFromColumns(source_, Read(count), options_, next_ + 1);
    next_ += count;
    return block;
  }
  const CsvTable& Layout() const override { return layout_; }
  ReadProgress Progress() const override { return {next_, rows_, false}; }
  bool ReadsInBlocks() const override { return true; }

 private:
  /// The next `count` values of each column (from row `next_`).
  std::vector<TableColumn> Read(std::uint64_t count) {
    std::vector<TableColumn> block;
    std::string bytes;
    for (NpyColumnFile& file : columns_) {
      const NpyHeader& header = file.header;
      bytes.resize(static_cast<std::size_t>(count * header.item_size));
      file.in.seekg(static_cast<std::streamoff>(header.data_offset + next_ * header.item_size));
      file.in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!file.in) throw InputError("cannot read the file", ErrorPlace::File(file.source));
      TableColumn column;
      column.name = file.name;
      column.numeric = header.kind != 'U' && header.kind != 'S';
      if (column.numeric) {
        DecodeNumbers(header, bytes.data(), count, column);
      } else {
        DecodeTexts(header, bytes.data(), count, column, ErrorPlace::File(file.source));
      }
      block.push_back(std::move(column));
    }
    return block;
  }

  std::string source_;
  CsvReadOptions options_;
  std::vector<NpyColumnFile> columns_;
  CsvTable layout_;
  std::uint64_t rows_ = 0, next_ = 0;
};

}  // namespace

CsvTable ReadNpyFolder(const std::filesystem::path& folder, const CsvReadOptions& options) {
  const auto [files, names] = ChosenNpyFiles(folder, options);
  std::vector<TableColumn> columns;
  std::uintmax_t values = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string bytes = ReadInputFile(files[k], kMaxCsvFileBytes);
    columns.push_back(ParseNpyColumn(bytes, names[k], files[k].string()));
    values += columns.back().size();
    CheckTableValues(values, folder.string());
  }
  return TableFromColumns(folder.string(), std::move(columns), options);
}

std::unique_ptr<TableBlocks> OpenNpyFolderBlocks(const std::filesystem::path& folder,
                                                 const CsvReadOptions& options) {
  return std::make_unique<NpyFolderBlocks>(folder, options);
}

}  // namespace repmon::experiments
