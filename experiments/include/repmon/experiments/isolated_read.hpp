#pragma once
// Reading a file through a large C library (HDF5, matio) in a child process. Fuzzing found that
// on corrupt files these libraries leak (libhdf5 1.10.8) and allocate what a header announces
// before checking it against the file (matio 1.5.23: malloc of 4 GiB from a 400-byte file); a
// crash or an abort inside them would end the command without its one-line error. In a child,
// under an address-space limit, such a failure ends the child only: the command answers with an
// InputError naming the file, and its memory is what the columns take.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// Address space a reading child may add to what it inherits: twice the decoded-columns limit
/// (the columns and the library's copy of them) and 1 GiB for the library itself.
inline constexpr unsigned long long kMaxIsolatedReadBytes = 2ull * kMaxCsvFileBytes + (1ull << 30);

/// Where a reading child sends its columns: whole, or a numeric column in pieces as the library
/// reads it, so that neither process holds the column twice and the parent takes it in while the
/// child reads on.
class ColumnPipe {
 public:
  /// A streamed column's elements, 8 bytes each: doubles, or integers the parent converts
  /// (keeping the exact text of any beyond 2^53, as TableColumn::AppendInteger does).
  enum class Elements : std::uint8_t { kDoubles, kSigned, kUnsigned };

  virtual ~ColumnPipe() = default;
  virtual void Column(const TableColumn& column) = 0;
  /// Starts a numeric column of `count` elements, sent by Numbers in order.
  virtual void BeginNumbers(const std::string& name, Elements elements, std::uint64_t count) = 0;
  virtual void Numbers(const void* elements, std::size_t count) = 0;
};

/// The columns `read` sends, computed in a child process, with the errors and limits of
/// ReadIsolated below.
std::vector<TableColumn> ReadIsolatedStreamed(const std::string& source, const std::string& library,
                                              const std::function<void(ColumnPipe&)>& read);

/// The columns `read` returns, computed in a child process; an InputError it throws is rethrown
/// here with its place. When the child dies (a signal, an exit without an answer) or answers
/// more than the limits allow: InputError naming `source` and `library`. `read` must not rely
/// on threads of this process (only the calling thread exists in the child).
std::vector<TableColumn> ReadIsolated(const std::string& source, const std::string& library,
                                      const std::function<std::vector<TableColumn>()>& read);

}  // namespace repmon::experiments
