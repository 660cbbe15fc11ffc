#include "repmon/experiments/compressed_input.hpp"

#include <zlib.h>
#include <zstd.h>

#ifdef REPMON_HAVE_ISAL
#include <isa-l/igzip_lib.h>
#endif

#include <cstring>
#include <fstream>

#include "repmon/error.hpp"

namespace repmon::experiments {

namespace {

constexpr std::size_t kChunk = 1 << 16;
/// Decoded chunks that may wait for the reader: 256 KiB.
constexpr std::size_t kChunksAhead = 4;

/// gzip (and concatenated gzip members) by zlib's gzread.
class GzipDecoder final : public Decoder {
 public:
  explicit GzipDecoder(const std::filesystem::path& path) : file_(gzopen(path.c_str(), "rb")) {
    if (file_ == nullptr) throw InputError("cannot open the file", ErrorPlace::File(path.string()));
    gzbuffer(file_, kChunk);
  }
  ~GzipDecoder() override { gzclose(file_); }
  std::uintmax_t FileBytesRead() const override {
    const z_off_t offset = gzoffset(file_);
    return offset < 0 ? 0 : static_cast<std::uintmax_t>(offset);
  }

  long Fill(char* data, std::size_t capacity, std::string& error) override {
    const int got = gzread(file_, data, static_cast<unsigned>(capacity));
    int code = 0;
    const char* why = gzerror(file_, &code);
    if (got < 0) {
      error = std::string("not a readable gzip stream (") + (why != nullptr ? why : "zlib") + ")";
      return -1;
    }
    // zlib returns the data before a cut-off member, then 0 with Z_BUF_ERROR pending.
    if (got == 0 && code == Z_BUF_ERROR) {
      error = "the gzip stream is cut off (a truncated file?)";
      return -1;
    }
    return got;
  }

 private:
  gzFile file_;
};

#ifdef REPMON_HAVE_ISAL
/// gzip (and concatenated gzip members) by ISA-L's inflate, which reads as zlib's gzread does:
/// each member's header and CRC checked, bytes after the last member that are not another one
/// ignored.
class IsalGzipDecoder final : public Decoder {
 public:
  explicit IsalGzipDecoder(const std::filesystem::path& path)
      : in_(path, std::ios::binary), state_(std::make_unique<inflate_state>()), input_(kChunk) {
    if (!in_) throw InputError("cannot open the file", ErrorPlace::File(path.string()));
    StartMember();
  }
  std::uintmax_t FileBytesRead() const override { return file_bytes_read_; }

  long Fill(char* data, std::size_t capacity, std::string& error) override {
    state_->next_out = reinterpret_cast<std::uint8_t*>(data);
    state_->avail_out = static_cast<std::uint32_t>(capacity);
    while (state_->avail_out == capacity) {
      if (state_->block_state == ISAL_BLOCK_FINISH && !NextMember()) break;
      if (state_->avail_in == 0 && !ReadMore()) {
        if (in_.bad()) {
          error = "the gzip file cannot be read";
          return -1;
        }
        error = "the gzip stream is cut off (a truncated file?)";
        return -1;
      }
      if (const int code = isal_inflate(state_.get()); code < 0) {
        error = "not a readable gzip stream (" + Reason(code) + ")";
        return -1;
      }
    }
    return static_cast<long>(capacity - state_->avail_out);
  }

 private:
  static std::string Reason(int code) {
    switch (code) {
      case ISAL_INVALID_WRAPPER:
        return "invalid header";
      case ISAL_UNSUPPORTED_METHOD:
        return "unknown compression method";
      case ISAL_INCORRECT_CHECKSUM:
        return "incorrect data check";
      default:
        return "invalid compressed data";
    }
  }

  /// A new member from the input where it stands, into the output where it stands (the init
  /// clears both).
  void StartMember() {
    const inflate_state where = *state_;
    isal_inflate_init(state_.get());
    state_->crc_flag = ISAL_GZIP;
    state_->next_in = where.next_in;
    state_->avail_in = where.avail_in;
    state_->next_out = where.next_out;
    state_->avail_out = where.avail_out;
  }

  /// After a member: another one when the next bytes are gzip's magic, else the end.
  bool NextMember() {
    // Whole bytes the inflater read ahead into its bit buffer past the member's trailer would be
    // the next member's, still in input_ (nothing was read since the member ended): hand them
    // back. ISA-L 2.30 leaves none there (CompressedInput.ConcatenatedGzipMembersReadAsOneText
    // passes without this); a version that did would need it.
    const auto ahead = static_cast<std::uint32_t>(state_->read_in_length / 8);
    state_->next_in -= ahead;
    state_->avail_in += ahead;
    state_->read_in = 0;
    state_->read_in_length = 0;
    while (state_->avail_in < 2 && ReadMore()) {
    }
    if (state_->avail_in < 2 || state_->next_in[0] != 0x1f || state_->next_in[1] != 0x8b) {
      return false;
    }
    StartMember();
    return true;
  }

  /// Appends what the file has to the bytes not yet inflated; false at its end.
  bool ReadMore() {
    const std::size_t kept = state_->avail_in;
    if (kept > 0 && state_->next_in != input_.data()) {
      std::memmove(input_.data(), state_->next_in, kept);
    }
    in_.read(reinterpret_cast<char*>(input_.data() + kept),
             static_cast<std::streamsize>(input_.size() - kept));
    const auto got = static_cast<std::size_t>(in_.gcount());
    file_bytes_read_ += got;
    state_->next_in = input_.data();
    state_->avail_in = static_cast<std::uint32_t>(kept + got);
    return got > 0;
  }

  std::ifstream in_;
  std::unique_ptr<inflate_state> state_;  // about 80 KB
  std::vector<std::uint8_t> input_;
  std::uintmax_t file_bytes_read_ = 0;
};
#endif

/// zstd frames (one or several) by ZSTD_decompressStream.
class ZstdDecoder final : public Decoder {
 public:
  explicit ZstdDecoder(const std::filesystem::path& path)
      : in_(path, std::ios::binary), context_(ZSTD_createDCtx()), input_(ZSTD_DStreamInSize()) {
    if (!in_) throw InputError("cannot open the file", ErrorPlace::File(path.string()));
    if (context_ == nullptr) throw std::bad_alloc();
  }
  ~ZstdDecoder() override { ZSTD_freeDCtx(context_); }
  std::uintmax_t FileBytesRead() const override { return file_bytes_read_; }

  long Fill(char* data, std::size_t capacity, std::string& error) override {
    ZSTD_outBuffer out{data, capacity, 0};
    while (out.pos == 0) {
      bool at_end = false;
      if (position_ == available_) {
        in_.read(input_.data(), static_cast<std::streamsize>(input_.size()));
        available_ = static_cast<std::size_t>(in_.gcount());
        file_bytes_read_ += available_;
        position_ = 0;
        if (available_ == 0) {
          if (in_.bad()) {
            error = "the zstd file cannot be read";
            return -1;
          }
          if (pending_ == 0) return 0;  // every frame complete and flushed
          at_end = true;                // the decoder may still hold output: flush it
        }
      }
      ZSTD_inBuffer in{input_.data(), available_, position_};
      pending_ = ZSTD_decompressStream(context_, &out, &in);
      position_ = in.pos;
      if (ZSTD_isError(pending_) != 0) {
        error = std::string("not a readable zstd stream (") + ZSTD_getErrorName(pending_) + ")";
        return -1;
      }
      if (at_end && out.pos == 0) {
        error = "the zstd stream is cut off (a truncated file?)";
        return -1;
      }
    }
    return static_cast<long>(out.pos);
  }

 private:
  std::ifstream in_;
  ZSTD_DCtx* context_;
  std::vector<char> input_;
  std::size_t available_ = 0, position_ = 0;
  std::size_t pending_ = 0;  ///< ZSTD_decompressStream's last hint: 0 when a frame is complete
  std::uintmax_t file_bytes_read_ = 0;
};

}  // namespace

Compression CompressionOf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(magic), 4);
  const auto got = in.gcount();
  if (got >= 2 && magic[0] == 0x1f && magic[1] == 0x8b) return Compression::kGzip;
  if (got == 4 && magic[0] == 0x28 && magic[1] == 0xb5 && magic[2] == 0x2f && magic[3] == 0xfd) {
    return Compression::kZstd;
  }
  return Compression::kNone;
}

DecompressingBuffer::DecompressingBuffer(std::unique_ptr<Decoder> decoder, std::string source,
                                         std::uintmax_t limit)
    : decoder_(std::move(decoder)), source_(std::move(source)), limit_(limit) {
  setg(nullptr, nullptr, nullptr);
  thread_ = std::thread([this] { Decode(); });
}

DecompressingBuffer::~DecompressingBuffer() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void DecompressingBuffer::Decode() {
  std::uintmax_t produced = 0;
  std::string error;
  while (true) {
    std::vector<char> chunk;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || ready_.size() < kChunksAhead; });
      if (stop_) return;
      if (!spare_.empty()) {  // a chunk the reader is done with: no new allocation to clear
        chunk = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    chunk.resize(kChunk);
    long got = -1;
    try {
      got = decoder_->Fill(chunk.data(), chunk.size(), error);
    } catch (const std::exception& e) {  // a thread of its own: said by the reader
      error = e.what();
    }
    file_bytes_read_.store(decoder_->FileBytesRead());
    produced += got > 0 ? static_cast<std::uintmax_t>(got) : 0;
    if (got > 0 && produced > limit_) {
      error = "decompresses to more than " + std::to_string(limit_) +
              " bytes, the most a CSV may hold (kMaxCsvFileBytes)";
    }
    const std::lock_guard lock(mutex_);
    if (got <= 0 || !error.empty()) {
      error_ = error;
      ended_ = true;
      changed_.notify_all();
      return;
    }
    chunk.resize(static_cast<std::size_t>(got));
    ready_.push_back(std::move(chunk));
    changed_.notify_all();
  }
}

DecompressingBuffer::int_type DecompressingBuffer::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ended_ || !ready_.empty(); });
  if (ready_.empty()) return traits_type::eof();
  if (!current_.empty()) spare_.push_back(std::move(current_));
  current_ = std::move(ready_.front());
  ready_.pop_front();
  lock.unlock();
  changed_.notify_all();
  setg(current_.data(), current_.data(), current_.data() + current_.size());
  return traits_type::to_int_type(*gptr());
}

void DecompressingBuffer::ThrowIfFailed() const {
  const std::lock_guard lock(mutex_);
  if (!error_.empty()) throw InputError(error_, ErrorPlace::File(source_));
}

std::unique_ptr<DecompressingBuffer> OpenDecompressing(const std::filesystem::path& path,
                                                       Compression compression,
                                                       std::uintmax_t limit,
                                                       GzipInflater inflater) {
  std::unique_ptr<Decoder> decoder;
  if (compression == Compression::kZstd) {
    decoder = std::make_unique<ZstdDecoder>(path);
#ifdef REPMON_HAVE_ISAL
  } else if (inflater == GzipInflater::kFastest) {
    decoder = std::make_unique<IsalGzipDecoder>(path);
#endif
  } else {
    (void)inflater;  // zlib: asked for, or the only one the build has
    decoder = std::make_unique<GzipDecoder>(path);
  }
  return std::make_unique<DecompressingBuffer>(std::move(decoder), path.string(), limit);
}

}  // namespace repmon::experiments
