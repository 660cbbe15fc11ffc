#include "figures.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

extern char** environ;

namespace repmon::app {
namespace {

std::filesystem::path ScriptsFolder() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  return self.parent_path().parent_path() / "share" / "repmon" / "scripts";
}

/// Runs argv[0] with `argv`, waits, returns its exit status (-1 when it could not start).
int Spawn(const std::vector<std::string>& argv) {
  std::vector<char*> pointers;
  for (const std::string& a : argv) pointers.push_back(const_cast<char*>(a.c_str()));
  pointers.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, pointers[0], nullptr, nullptr, pointers.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

void DrawFigures(const std::filesystem::path& folder, experiments::FigureKind kind) {
  const char* script_name = kind == experiments::FigureKind::kStudy   ? "plot_study.py"
                            : kind == experiments::FigureKind::kSweep ? "plot_sweep.py"
                                                                      : "plot_weights.py";
  const std::filesystem::path script = ScriptsFolder() / script_name;
  const char* chosen = std::getenv("REPMON_PYTHON");
  const std::string python = chosen != nullptr ? chosen : "/usr/bin/python3";
  if (!std::filesystem::exists(script)) {
    std::cerr << "repmon: figures skipped: no " << script.string() << "; the results are complete"
              << std::endl;
    return;
  }
  if (::access(python.c_str(), X_OK) != 0) {
    std::cerr << "repmon: figures skipped: no Python at " << python
              << " (set REPMON_PYTHON); the results are complete" << std::endl;
    return;
  }
  if (Spawn({python, "-c", "import matplotlib"}) != 0) {
    std::cerr << "repmon: figures skipped: " << python
              << " has no matplotlib (Debian: python3-matplotlib); the results are complete"
              << std::endl;
    return;
  }
  if (Spawn({python, script.string(), folder.string()}) != 0) {
    std::cerr << "repmon: figures failed (" << script.string() << "); the results are complete"
              << std::endl;
  }
}

}  // namespace repmon::app
