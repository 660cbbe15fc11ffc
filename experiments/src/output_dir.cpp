#include "repmon/experiments/output_dir.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "repmon/error.hpp"

namespace repmon::experiments {
namespace {

std::filesystem::path ParentOf(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

/// ".<name><suffix>" beside `destination`. (Built by appending: GCC 12 warns falsely,
/// -Wrestrict, on the chained operator+.)
std::filesystem::path Sibling(const std::filesystem::path& destination, const std::string& suffix) {
  std::string name = ".";
  name.append(destination.filename().string()).append(suffix);
  return ParentOf(destination) / name;
}

}  // namespace

std::filesystem::path OutputFolderPath(const std::filesystem::path& out) {
  if (out.empty()) throw InputError("an output folder is required", ErrorPlace::Parameter("--out"));
  std::string text = out.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

OutputLock::OutputLock(const std::filesystem::path& destination)
    : path_(Sibling(destination, ".lock")) {
  std::error_code ignored;
  std::filesystem::create_directories(ParentOf(destination), ignored);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw InputError("cannot create a lock beside it (" + std::string(std::strerror(errno)) + ")",
                     ErrorPlace::File(destination.string()));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("another repmon run is writing this folder",
                     ErrorPlace::File(destination.string()));
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

void RenameFolderNoReplace(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return;
  if (errno == EEXIST || errno == ENOTEMPTY) {
    throw InputError("appeared while repmon was writing it; the results stay in " + from.string(),
                     ErrorPlace::File(to.string()));
  }
  throw IoError("cannot move " + from.string() + " into place (" + std::strerror(errno) + ")",
                ErrorPlace::File(to.string()));
}

StagedOutputDir::StagedOutputDir(std::filesystem::path destination)
    : destination_(OutputFolderPath(destination)), lock_(destination_) {
  if (std::filesystem::exists(destination_)) {
    throw InputError("exists already; remove it or choose another --out",
                     ErrorPlace::File(destination_.string()));
  }
  staging_ = Sibling(destination_, ".partial-" + std::to_string(::getpid()));
  std::error_code error;
  std::filesystem::remove_all(staging_, error);
  if (!std::filesystem::create_directory(staging_, error)) {
    throw IoError("cannot create the folder (" + error.message() + ")",
                  ErrorPlace::File(staging_.string()));
  }
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove_all(staging_, ignored);
}

void StagedOutputDir::Commit() {
  RenameFolderNoReplace(staging_, destination_);
  committed_ = true;
}

}  // namespace repmon::experiments
