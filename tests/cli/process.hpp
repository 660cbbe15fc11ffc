#pragma once
// Runs the repmon program as a user would and captures what it prints.

#include <filesystem>
#include <string>
#include <vector>

namespace repmon::testing {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `program` with `args` (no shell), waits, and returns its exit code and output.
ProcessResult RunProcess(const std::string& program, const std::vector<std::string>& args);

/// Runs the repmon program built with the tests.
ProcessResult RunRepmon(const std::vector<std::string>& args);

/// A fresh empty folder under the system's temporary folder, removed at destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  /// Writes `content` to the file `name` in this folder and returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

std::string ReadFile(const std::filesystem::path& path);

/// Number of lines in `text` (a last line without newline counts).
int CountLines(const std::string& text);

}  // namespace repmon::testing
