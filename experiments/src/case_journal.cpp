#include "repmon/experiments/case_journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "repmon/error.hpp"

namespace repmon::experiments {

std::string JournalChecksum(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  static const char* kDigits = "0123456789abcdef";
  std::string hex(16, '0');
  for (int i = 15; i >= 0; --i, hash >>= 4) hex[static_cast<std::size_t>(i)] = kDigits[hash & 0xF];
  return hex;
}

CaseJournal::CaseJournal(std::filesystem::path path)
    : path_(std::move(path)), last_sync_(std::chrono::steady_clock::now()) {
  std::string content;
  {
    std::ifstream in(path_, std::ios::binary);
    if (in) {
      std::stringstream buffer;
      buffer << in.rdbuf();
      content = buffer.str();
    }
  }
  std::size_t good_end = 0;  // end of the last valid record
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos < content.size()) {
    ++line_number;
    const std::size_t newline = content.find('\n', pos);
    const bool complete = newline != std::string::npos;
    const std::string line = content.substr(pos, complete ? newline - pos : std::string::npos);
    const std::size_t tab = line.rfind('\t');
    const bool valid = complete && tab != std::string::npos &&
                       line.substr(tab + 1) == JournalChecksum(line.substr(0, tab));
    const std::size_t next = complete ? newline + 1 : content.size();
    if (!valid) {
      if (next < content.size()) {
        throw InputError(
            "damaged record in the middle of the journal; remove the folder to start over",
            ErrorPlace{path_.string(), static_cast<long>(line_number), 0, {}, {}});
      }
      discarded_bytes_ = content.size() - pos;
      break;
    }
    records_.push_back(line.substr(0, tab));
    good_end = next;
    pos = next;
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw IoError("cannot open (" + std::string(std::strerror(errno)) + ")",
                  ErrorPlace::File(path_.string()));
  }
  if (discarded_bytes_ > 0 && ::ftruncate(fd_, static_cast<off_t>(good_end)) != 0) {
    throw IoError("cannot cut off the torn last record (" + std::string(std::strerror(errno)) + ")",
                  ErrorPlace::File(path_.string()));
  }
}

CaseJournal::~CaseJournal() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
  }
}

void CaseJournal::Append(const std::string& payload) {
  if (payload.find_first_of("\n\t") != std::string::npos) {
    throw InternalError("CaseJournal: a record may not hold a newline or a tab");
  }
  const std::string line = payload + "\t" + JournalChecksum(payload) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw IoError("write failed (" + std::string(std::strerror(errno)) + ")",
                    ErrorPlace::File(path_.string()));
    }
    written += static_cast<std::size_t>(n);
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sync_ > std::chrono::seconds(1)) {
    ::fdatasync(fd_);
    last_sync_ = now;
  }
}

}  // namespace repmon::experiments
