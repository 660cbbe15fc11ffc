#include "repmon/experiments/table_blocks.hpp"

#include <algorithm>
#include <fstream>
#include <istream>
#include <optional>

#include "repmon/error.hpp"
#include "repmon/experiments/compressed_input.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/table_input.hpp"

namespace repmon::experiments {
namespace {

/// A CSV file, plain or compressed, read through one CsvBlockReader.
class CsvFileBlocks final : public TableBlocks {
 public:
  CsvFileBlocks(const std::filesystem::path& path, const CsvReadOptions& options)
      : file_bytes_(std::filesystem::file_size(path)) {
    if (const Compression compression = CompressionOf(path); compression != Compression::kNone) {
      decompressed_ = OpenDecompressing(path, compression, kMaxCsvFileBytes);
      in_ = std::make_unique<std::istream>(decompressed_.get());
    } else {
      auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
      if (!*file) throw InputError("cannot open the file", ErrorPlace::File(path.string()));
      plain_ = file.get();
      in_ = std::move(file);
    }
    Guarded([&] { reader_.emplace(*in_, path.string(), options); });
  }

  CsvTable Next(std::size_t max_rows) override {
    CsvTable block;
    Guarded([&] { block = reader_->Next(max_rows); });
    if (reader_->AtEnd() && decompressed_) decompressed_->ThrowIfFailed();
    return block;
  }
  const CsvTable& Layout() const override { return reader_->Layout(); }
  ReadProgress Progress() const override {
    if (reader_->AtEnd()) return {file_bytes_, file_bytes_, true};
    const std::uintmax_t done = decompressed_
                                    ? decompressed_->FileBytesRead()
                                    : static_cast<std::uintmax_t>(std::max<std::streamoff>(
                                          0, static_cast<std::streamoff>(plain_->tellg())));
    return {std::min(done, file_bytes_), file_bytes_, true};
  }
  bool ReadsInBlocks() const override { return true; }

 private:
  /// A compressed stream that ended early explains a parse's error better than the parse.
  template <typename Read>
  void Guarded(Read&& read) {
    try {
      read();
    } catch (const InputError&) {
      if (decompressed_) decompressed_->ThrowIfFailed();
      throw;
    }
  }

  std::uintmax_t file_bytes_;
  std::unique_ptr<DecompressingBuffer> decompressed_;
  std::ifstream* plain_ = nullptr;  ///< in_ when the file is not compressed
  std::unique_ptr<std::istream> in_;
  std::optional<CsvBlockReader> reader_;
};

/// A table read whole (HDF5, MAT), handed out as its first block.
class WholeTableBlocks final : public TableBlocks {
 public:
  explicit WholeTableBlocks(CsvTable table)
      : layout_(table.SelectRows({})), table_(std::move(table)) {}

  CsvTable Next(std::size_t /*max_rows: the table is in memory already*/) override {
    if (handed_out_) return layout_;
    handed_out_ = true;
    return std::move(table_);
  }
  const CsvTable& Layout() const override { return layout_; }
  ReadProgress Progress() const override { return {handed_out_, 1, false}; }
  bool ReadsInBlocks() const override { return false; }

 private:
  CsvTable layout_, table_;
  bool handed_out_ = false;
};

}  // namespace

std::unique_ptr<TableBlocks> OpenCsvBlocks(const std::filesystem::path& path,
                                           const CsvReadOptions& options) {
  return std::make_unique<CsvFileBlocks>(path, options);
}

std::unique_ptr<TableBlocks> OpenTableBlocks(const std::string& location,
                                             const CsvReadOptions& options) {
  const TableLocation where = ParseTableLocation(location);
  if (!std::filesystem::is_directory(where.path)) CheckInputFile(where.path, kMaxCsvFileBytes);
  switch (TableFormatOf(where.path)) {
    case TableFormat::kCsv:
      if (where.inside.empty()) return OpenCsvBlocks(where.path, options);
      break;
    case TableFormat::kNpyFolder:
      if (where.inside.empty()) return OpenNpyFolderBlocks(where.path, options);
      break;
    case TableFormat::kHdf5:
    case TableFormat::kMat:
      break;
  }
  return std::make_unique<WholeTableBlocks>(ReadTable(location, options));  // its checks and errors
}

}  // namespace repmon::experiments
