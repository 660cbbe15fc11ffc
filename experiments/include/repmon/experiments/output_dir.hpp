#pragma once
// An output folder that appears whole or not at all: results are written into a temporary
// sibling, renamed into place by Commit(); without Commit() the destructor removes it. While it
// lives, a lock on the destination's name keeps a second repmon run from writing the same folder.

#include <filesystem>

namespace repmon::experiments {

/// `--out` as given, without trailing slashes ("runs/a/" names the folder "runs/a"); InputError
/// when it is empty.
std::filesystem::path OutputFolderPath(const std::filesystem::path& out);

/// Holds an exclusive lock on ".<name>.lock" beside `destination` (removed again at
/// destruction); InputError when another process holds it.
class OutputLock {
 public:
  explicit OutputLock(const std::filesystem::path& destination);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// Renames the folder `from` to `to`, failing (InputError) rather than replacing anything at `to`.
void RenameFolderNoReplace(const std::filesystem::path& from, const std::filesystem::path& to);

class StagedOutputDir {
 public:
  /// Fails with InputError when `destination` exists already (nothing is overwritten) or another
  /// repmon run is writing it.
  explicit StagedOutputDir(std::filesystem::path destination);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  std::filesystem::path operator/(const std::string& name) const { return staging_ / name; }
  void Commit();

 private:
  std::filesystem::path destination_;
  OutputLock lock_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace repmon::experiments
