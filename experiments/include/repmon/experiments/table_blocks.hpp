#pragma once
// A log handed out a block of rows at a time, so that a command that works through it in order
// (`repmon monitor`) holds a block, not the file. CSV (plain or compressed) and npy folders are
// read block by block; HDF5 and MAT files are read whole and handed out as one block.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// Rows of a log read at a time by default: at the 4 columns of about 10 bytes, some
/// 3 MB of text and offsets.
inline constexpr std::size_t kDefaultBlockRows = std::size_t{1} << 16;
/// The most rows a block may be asked for: 2^32, what a table's row index holds.
inline constexpr std::size_t kMaxBlockRows = std::size_t{1} << 32;

/// How much of a log has been handed out, in the unit its reader counts.
struct ReadProgress {
  std::uint64_t done = 0, total = 0;
  bool bytes = true;  ///< of the file (CSV, compressed or not), else rows (npy, a whole table)
};

class TableBlocks {
 public:
  virtual ~TableBlocks() = default;
  /// The next rows, at most `max_rows`; a table without rows once every row is handed out.
  /// Each block's rows keep their lines (CSV) or rows (columnar files) for messages.
  virtual CsvTable Next(std::size_t max_rows) = 0;
  /// The header and, for CSV, the delimiter as used: a table without rows.
  virtual const CsvTable& Layout() const = 0;
  /// What has been read so far, for a progress line.
  virtual ReadProgress Progress() const = 0;
  /// Whether memory follows the block (CSV, npy) rather than the whole file (HDF5, MAT).
  virtual bool ReadsInBlocks() const = 0;
};

/// The table at `location` (as ReadTable takes it) opened for reading in blocks; the same
/// InputErrors as ReadTable, the first block's when it is read.
std::unique_ptr<TableBlocks> OpenTableBlocks(const std::string& location,
                                             const CsvReadOptions& options);

/// A CSV file, plain or compressed (by content), opened for reading in blocks; ReadCsv is its
/// one block of every row.
std::unique_ptr<TableBlocks> OpenCsvBlocks(const std::filesystem::path& path,
                                           const CsvReadOptions& options);

/// A folder of .npy columns (as ReadNpyFolder reads it) opened for reading in blocks: each
/// column's header is read and checked at once, its values a block at a time.
std::unique_ptr<TableBlocks> OpenNpyFolderBlocks(const std::filesystem::path& folder,
                                                 const CsvReadOptions& options);

}  // namespace repmon::experiments
