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

void WriteTextAtomically(const std::filesystem::path& path,
                         const std::vector<std::string_view>& pieces,
                         const std::atomic<bool>* stop) {
  if (path.empty()) {
    for (std::string_view piece : pieces) std::cout << piece;
    std::cout << std::flush;
    if (!std::cout) throw IoError("writing to standard output failed");
    return;
  }
  const ErrorPlace place = ErrorPlace::File(path.string());
  std::string temporary = path.string() + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0)
    throw IoError("cannot create a temporary file beside it (" + SystemReason() + ")", place);
  WriteOutcome outcome = WriteOutcome::kDone;
  for (std::string_view piece : pieces) {
    outcome = WriteAll(fd, piece, stop);
    if (outcome != WriteOutcome::kDone) break;
  }
  if (outcome == WriteOutcome::kDone && ::fsync(fd) != 0) outcome = WriteOutcome::kFailed;
  const std::string reason = outcome == WriteOutcome::kFailed ? SystemReason() : "";
  // mkstemp creates 0600; results are as readable as any file the user writes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::close(fd) != 0 && outcome == WriteOutcome::kDone) {
    ::unlink(temporary.c_str());
    throw IoError("writing failed (" + SystemReason() + ")", place);
  }
  if (outcome != WriteOutcome::kDone) ::unlink(temporary.c_str());
  if (outcome == WriteOutcome::kStopped) throw Interrupted("interrupted while writing", place);
  if (outcome == WriteOutcome::kFailed) throw IoError("writing failed (" + reason + ")", place);
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string why = SystemReason();
    ::unlink(temporary.c_str());
    throw IoError("cannot move the finished file into place (" + why + ")", place);
  }
}

}  // namespace repmon::experiments
