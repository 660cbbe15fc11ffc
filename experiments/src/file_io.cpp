#include "repmon/experiments/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/huge_pages.hpp"

namespace repmon::experiments {
namespace {

std::string SystemReason() {
  return std::strerror(errno);
}

bool SameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

/// Large pieces are written in blocks of this size, so that a stop request is seen between them
/// (a few milliseconds of disk time each).
constexpr std::size_t kWriteBlockBytes = std::size_t{8} << 20;

enum class WriteOutcome { kDone, kFailed, kStopped };

/// Writes all of `content` to `fd`, block by block, looking at `stop` (if given) before each.
/// kFailed leaves errno set.
WriteOutcome WriteAll(int fd, std::string_view content, const std::atomic<bool>* stop) {
  std::size_t written = 0;
  while (written < content.size()) {
    if (stop != nullptr && stop->load()) return WriteOutcome::kStopped;
    const std::size_t block = std::min(content.size() - written, kWriteBlockBytes);
    const ssize_t n = ::write(fd, content.data() + written, block);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return WriteOutcome::kFailed;
    written += static_cast<std::size_t>(n);
  }
  return WriteOutcome::kDone;
}

}  // namespace

void CheckInputFile(const std::filesystem::path& path, std::uintmax_t limit) {
  const ErrorPlace place = ErrorPlace::File(path.string());
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw InputError("cannot open the file (" + SystemReason() + ")", place);
  }
  if (S_ISDIR(info.st_mode)) throw InputError("is a folder, not a file", place);
  if (!S_ISREG(info.st_mode)) {
    throw InputError("is not a regular file (a device, a fifo or a socket)", place);
  }
  if (static_cast<std::uintmax_t>(info.st_size) > limit) {
    throw InputError("the file has " + std::to_string(info.st_size) + " bytes, more than the " +
                         std::to_string(limit) + " repmon reads (docs/limits.md)",
                     place);
  }
}

std::string ReadInputFile(const std::filesystem::path& path, std::uintmax_t limit) {
  CheckInputFile(path, limit);
  const ErrorPlace place = ErrorPlace::File(path.string());
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError("cannot open the file (" + SystemReason() + ")", place);
  // Read to the end, not to st_size: files of /proc and /sys say 0 bytes and have more, and
  // some (/proc/self/mem) cannot be read at all. The limit holds for what is read.
  std::string text;
  // A regular file's size, when it is within the limit, sizes the text once (no regrowth, and
  // huge pages for a large one); the read still goes to the end.
  struct stat status {};
  if (::fstat(fd, &status) == 0 && S_ISREG(status.st_mode) && status.st_size > 0 &&
      static_cast<std::uintmax_t>(status.st_size) <= limit) {
    text.reserve(static_cast<std::size_t>(status.st_size));
    AdviseHugePages(text.data(), text.capacity());
  }
  char chunk[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const std::string reason = SystemReason();
      ::close(fd);
      throw InputError("cannot read the file (" + reason + ")", place);
    }
    if (got == 0) break;
    text.append(chunk, static_cast<std::size_t>(got));
    if (text.size() > limit) {
      ::close(fd);
      throw InputError("the file has more than the " + std::to_string(limit) +
                           " bytes repmon reads (docs/limits.md)",
                       place);
    }
  }
  ::close(fd);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}

void CheckOutputFile(const std::filesystem::path& output,
                     const std::vector<std::filesystem::path>& inputs) {
  if (output.empty()) return;
  const ErrorPlace place = ErrorPlace::File(output.string());
  struct stat target {};
  if (::lstat(output.c_str(), &target) == 0) {
    if (S_ISDIR(target.st_mode)) throw InputError("is a folder; name a file to write", place);
    if (S_ISLNK(target.st_mode)) {
      throw InputError("is a symbolic link; name the file itself (repmon replaces files whole)",
                       place);
    }
    if (!S_ISREG(target.st_mode)) {
      throw InputError("is not a regular file (a device or a fifo); repmon writes files only",
                       place);
    }
    for (const auto& input : inputs) {
      struct stat source {};
      if (::stat(input.c_str(), &source) == 0 && SameFile(source, target)) {
        throw InputError("is also an input of this command; write the output elsewhere", place);
      }
    }
  }
  const std::filesystem::path folder =
      output.has_parent_path() ? output.parent_path() : std::filesystem::path(".");
  struct stat folder_info {};
  if (::stat(folder.c_str(), &folder_info) != 0 || !S_ISDIR(folder_info.st_mode)) {
    throw InputError("its folder " + folder.string() + " does not exist", place);
  }
}

void WriteTextAtomically(const std::filesystem::path& path, const std::string& content) {
  WriteTextAtomically(path, std::vector<std::string_view>{content});
}

StagedFile::StagedFile(const std::filesystem::path& path)
    : path_(path), temporary_(path.string() + ".tmp-XXXXXX") {
  fd_ = ::mkstemp(temporary_.data());
  if (fd_ < 0) {
    throw IoError("cannot create a temporary file beside it (" + SystemReason() + ")",
                  ErrorPlace::File(path_.string()));
  }
}

StagedFile::~StagedFile() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
}

void StagedFile::Append(std::string_view content, const std::atomic<bool>* stop) {
  const WriteOutcome outcome = WriteAll(fd_, content, stop);
  if (outcome == WriteOutcome::kStopped) {
    throw Interrupted("interrupted while writing", ErrorPlace::File(path_.string()));
  }
  if (outcome == WriteOutcome::kFailed) {
    throw IoError("writing failed (" + SystemReason() + ")", ErrorPlace::File(path_.string()));
  }
  appended_ += content.size();
}

void StagedFile::StartWriteback() {
#ifdef __linux__
  // Only a hint: a failure here shows again, and is reported, at Commit's fsync.
  ::sync_file_range(fd_, static_cast<off_t>(handed_to_disk_),
                    static_cast<off_t>(appended_ - handed_to_disk_), SYNC_FILE_RANGE_WRITE);
  handed_to_disk_ = appended_;
#endif
}

void StagedFile::Commit() {
  const ErrorPlace place = ErrorPlace::File(path_.string());
  if (::fsync(fd_) != 0) throw IoError("writing failed (" + SystemReason() + ")", place);
  // mkstemp creates 0600; results are as readable as any file the user writes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string why = SystemReason();
    ::unlink(temporary_.c_str());
    throw IoError("writing failed (" + why + ")", place);
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string why = SystemReason();
    ::unlink(temporary_.c_str());
    throw IoError("cannot move the finished file into place (" + why + ")", place);
  }
}

void WriteTextAtomically(const std::filesystem::path& path,
                         const std::vector<std::string_view>& pieces,
                         const std::atomic<bool>* stop) {
  if (path.empty()) {
    for (std::string_view piece : pieces) std::cout << piece;
    std::cout << std::flush;
    if (!std::cout) throw IoError("writing to standard output failed");
    return;
  }
  StagedFile file(path);
  for (std::string_view piece : pieces) file.Append(piece, stop);
  file.Commit();
}

}  // namespace repmon::experiments
