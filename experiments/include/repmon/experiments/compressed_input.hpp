#pragma once
// Compressed logs read as they are: a gzip or zstd file (recognised by its first bytes, whatever
// its name) is decompressed while it is parsed, never whole in memory, and refused past a limit
// on what it decompresses to.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

namespace repmon::experiments {

enum class Compression { kNone, kGzip, kZstd };

/// By the file's magic bytes: gzip 1f 8b, zstd 28 b5 2f fd; anything else kNone.
Compression CompressionOf(const std::filesystem::path& path);

/// A compressed file's decoder: decompressed bytes a chunk at a time.
class Decoder {
 public:
  virtual ~Decoder() = default;
  /// Up to `capacity` more decompressed bytes into `data`: their count, 0 at the end, or -1 with
  /// `error` set (a read error, a corrupt or cut-off stream).
  virtual long Fill(char* data, std::size_t capacity, std::string& error) = 0;
  /// Compressed bytes taken from the file so far.
  virtual std::uintmax_t FileBytesRead() const = 0;
};

/// A stream buffer over a compressed file's decompressed bytes, decoded a few chunks ahead on a
/// thread of its own, so that decompressing and parsing share the machine's cores (the bytes
/// are the same either way). An error, or more than `limit` decompressed bytes, end the stream
/// early; ThrowIfFailed then throws the InputError naming the file, which the reader must call
/// once it is done (a parse error that such an early end caused is the buffer's error, not the
/// parser's).
class DecompressingBuffer : public std::streambuf {
 public:
  DecompressingBuffer(std::unique_ptr<Decoder> decoder, std::string source, std::uintmax_t limit);
  ~DecompressingBuffer() override;  // stops the decoding thread
  DecompressingBuffer(const DecompressingBuffer&) = delete;
  DecompressingBuffer& operator=(const DecompressingBuffer&) = delete;

  void ThrowIfFailed() const;
  /// Compressed bytes taken from the file so far (for a progress line).
  std::uintmax_t FileBytesRead() const { return file_bytes_read_.load(); }

 protected:
  int_type underflow() override;

 private:
  /// The decoding thread: chunks into `ready_`, at most kChunksAhead waiting.
  void Decode();

  std::unique_ptr<Decoder> decoder_;
  std::string source_;
  std::uintmax_t limit_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<char>> ready_;   ///< decoded, not yet read
  std::vector<char> current_;             ///< the chunk being read
  std::vector<std::vector<char>> spare_;  ///< chunks read, for the decoder to fill again
  bool ended_ = false;                    ///< the decoder is done (at the end, or failed)
  bool stop_ = false;                     ///< the reader is gone
  std::string error_;
  std::atomic<std::uintmax_t> file_bytes_read_{0};
  std::thread thread_;
};

/// Which library inflates gzip: the fastest the build has (ISA-L where found), or zlib, which
/// every build has (so that the tests check both give the same bytes and refusals).
enum class GzipInflater { kFastest, kZlib };

/// The buffer for `path` compressed as `compression` (not kNone); InputError when it cannot be
/// opened.
std::unique_ptr<DecompressingBuffer> OpenDecompressing(
    const std::filesystem::path& path, Compression compression, std::uintmax_t limit,
    GzipInflater inflater = GzipInflater::kFastest);

}  // namespace repmon::experiments
