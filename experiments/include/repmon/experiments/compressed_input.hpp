#pragma once
// Compressed logs read as they are: a gzip file (recognised by its first bytes, whatever its
// name) is inflated while it is parsed, never whole in memory, and refused past a limit on what
// it inflates to.

#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <streambuf>
#include <string>
#include <vector>

namespace repmon::experiments {

/// Whether `path` starts with the gzip magic bytes 1f 8b.
bool IsGzipFile(const std::filesystem::path& path);

/// A stream buffer over a gzip file's inflated bytes. A read error, a corrupt or truncated
/// stream, or more than `limit` inflated bytes end the stream early; ThrowIfFailed then throws
/// the InputError naming the file, which the reader must call once it is done (a parse error
/// that such an early end caused is the buffer's error, not the parser's).
class GzipInputBuffer final : public std::streambuf {
 public:
  GzipInputBuffer(const std::filesystem::path& path, std::uintmax_t limit);
  ~GzipInputBuffer() override;
  GzipInputBuffer(const GzipInputBuffer&) = delete;
  GzipInputBuffer& operator=(const GzipInputBuffer&) = delete;

  void ThrowIfFailed() const;

 protected:
  int_type underflow() override;

 private:
  gzFile file_ = nullptr;
  std::string source_;
  std::vector<char> buffer_;
  std::uintmax_t inflated_ = 0;
  std::uintmax_t limit_ = 0;
  std::string error_;
};

}  // namespace repmon::experiments
