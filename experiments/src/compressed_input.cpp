#include "repmon/experiments/compressed_input.hpp"

#include <fstream>

#include "repmon/error.hpp"

namespace repmon::experiments {

namespace {
constexpr std::size_t kInflateChunk = 1 << 16;
}  // namespace

bool IsGzipFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  return in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

GzipInputBuffer::GzipInputBuffer(const std::filesystem::path& path, std::uintmax_t limit)
    : source_(path.string()), buffer_(kInflateChunk), limit_(limit) {
  file_ = gzopen(source_.c_str(), "rb");
  if (file_ == nullptr) throw InputError("cannot open the file", ErrorPlace::File(source_));
  gzbuffer(file_, kInflateChunk);
  setg(buffer_.data(), buffer_.data(), buffer_.data());
}

GzipInputBuffer::~GzipInputBuffer() {
  gzclose(file_);
}

GzipInputBuffer::int_type GzipInputBuffer::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  if (!error_.empty()) return traits_type::eof();
  const int got = gzread(file_, buffer_.data(), static_cast<unsigned>(buffer_.size()));
  if (got < 0) {
    int code = 0;
    const char* why = gzerror(file_, &code);
    error_ =
        std::string("not a readable gzip stream (") + (why != nullptr ? why : "zlib error") + ")";
    return traits_type::eof();
  }
  if (got == 0) {
    // zlib returns the data before a cut-off member, then 0 with Z_BUF_ERROR pending.
    int code = 0;
    gzerror(file_, &code);
    if (code == Z_BUF_ERROR) error_ = "the gzip stream is cut off (a truncated file?)";
    return traits_type::eof();
  }
  inflated_ += static_cast<std::uintmax_t>(got);
  if (inflated_ > limit_) {
    error_ = "inflates to more than " + std::to_string(limit_) +
             " bytes, the most a CSV may hold (kMaxCsvFileBytes)";
    return traits_type::eof();
  }
  setg(buffer_.data(), buffer_.data(), buffer_.data() + got);
  return traits_type::to_int_type(*gptr());
}

void GzipInputBuffer::ThrowIfFailed() const {
  if (!error_.empty()) throw InputError(error_, ErrorPlace::File(source_));
}

}  // namespace repmon::experiments
