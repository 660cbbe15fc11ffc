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

/// A started program (no shell), its output captured to temporary files.
class StartedProcess {
 public:
  StartedProcess(const std::string& program, const std::vector<std::string>& args);
  ~StartedProcess();  ///< kills the process when it was not waited for
  StartedProcess(const StartedProcess&) = delete;
  StartedProcess& operator=(const StartedProcess&) = delete;
  void Signal(int signal) const;
  /// What the program has written to its standard error so far.
  std::string ErrSoFar() const;
  /// Waits for the end; the exit code is 128 + the signal for a killed process.
  ProcessResult Wait();

 private:
  int pid_ = -1;
  bool waited_ = false;
  std::filesystem::path out_path_, err_path_;
};

/// Runs `program` with `args` (no shell), waits, and returns its exit code and output.
ProcessResult RunProcess(const std::string& program, const std::vector<std::string>& args);

/// Runs the repmon program built with the tests.
ProcessResult RunRepmon(const std::vector<std::string>& args);
/// The same with every file the program writes limited to `bytes` (RLIMIT_FSIZE): a write past
/// it fails with EFBIG, as on a full disk, at a point the test can choose by file size.
ProcessResult RunRepmonWithFileSizeLimit(const std::vector<std::string>& args, unsigned long bytes);
/// The path of that program.
std::string RepmonProgram();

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
