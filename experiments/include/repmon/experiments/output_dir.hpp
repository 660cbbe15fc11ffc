#pragma once
// An output folder that appears whole or not at all: results are written into a temporary
// sibling, renamed into place by Commit(); without Commit() the destructor removes it.

#include <filesystem>

namespace repmon::experiments {

class StagedOutputDir {
 public:
  /// Fails with InputError when `destination` exists already (nothing is overwritten).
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
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace repmon::experiments
