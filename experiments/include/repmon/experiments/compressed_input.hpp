#pragma once
// Compressed logs read as they are: a gzip or zstd file (recognised by its first bytes, whatever
// its name) is decompressed while it is parsed, never whole in memory, and refused past a limit
// on what it decompresses to.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <streambuf>
#include <string>
#include <vector>

namespace repmon::experiments {

enum class Compression { kNone, kGzip, kZstd };

/// By the file's magic bytes: gzip 1f 8b, zstd 28 b5 2f fd; anything else kNone.
Compression CompressionOf(const std::filesystem::path& path);

/// A stream buffer over a compressed file's decompressed bytes. A read error, a corrupt or
/// cut-off stream, or more than `limit` decompressed bytes end the stream early; ThrowIfFailed
/// then throws the InputError naming the file, which the reader must call once it is done (a
/// parse error that such an early end caused is the buffer's error, not the parser's).
class DecompressingBuffer : public std::streambuf {
 public:
  DecompressingBuffer(std::string source, std::uintmax_t limit);
  DecompressingBuffer(const DecompressingBuffer&) = delete;
  DecompressingBuffer& operator=(const DecompressingBuffer&) = delete;

  void ThrowIfFailed() const;
  /// Compressed bytes taken from the file so far (for a progress line).
  virtual std::uintmax_t FileBytesRead() const = 0;

 protected:
  /// Up to `capacity` more decompressed bytes into `data`: their count, 0 at the end, or -1 with
  /// error_ set.
  virtual long Fill(char* data, std::size_t capacity) = 0;
  int_type underflow() override;
  std::string error_;

 private:
  std::string source_;
  std::vector<char> buffer_;
  std::uintmax_t produced_ = 0;
  std::uintmax_t limit_ = 0;
};

/// The buffer for `path` compressed as `compression` (not kNone); InputError when it cannot be
/// opened.
std::unique_ptr<DecompressingBuffer> OpenDecompressing(const std::filesystem::path& path,
                                                       Compression compression,
                                                       std::uintmax_t limit);

}  // namespace repmon::experiments
